"""Issue 25, the rows about runs, end to end: real Snakemake runs and real ``viscoimpact
invert`` processes.  A CSV rewritten while the restitution job reads it, two inversions into one
folder at once, a project folder named ``x{name}``, and ``models.laws_*`` rerunning only the
contact-law rules.  Each failed on main at 292ded5."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from conftest import SMALL, copy_workflow, proc_output, run_snakemake, write_config

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[2]
SRC = REPO / "src"

#: a sitecustomize for the job's Python: the file named by VISCOIMPACT_TEST_REWRITE is
#: rewritten after the restitution job has read it and before it writes its result (what a
#: user saving the CSV in a spreadsheet at the wrong moment does), deterministically
_SITECUSTOMIZE = '''
import os
_target = os.environ.get("VISCOIMPACT_TEST_REWRITE")
if _target:
    import viscoimpact.measurements.identify as _identify
    _orig = _identify.restitution_dataset

    def restitution_dataset(*args, **kwargs):
        with open(_target, "a") as fh:
            fh.write("# saved again by the user while the job ran\\n")
        return _orig(*args, **kwargs)

    _identify.restitution_dataset = restitution_dataset
'''


def test_a_csv_rewritten_while_the_restitution_job_reads_it_fails_the_job(tmp_path):
    csv = tmp_path / "e_only.csv"
    shutil.copy(SRC / "viscoimpact" / "data" / "examples" / "br_restitution_only.csv", csv)
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(_SITECUSTOMIZE)
    snakefile = copy_workflow(tmp_path / "wf")
    cfg = write_config(tmp_path / "c.yaml", {"measurements": [
        {"name": "e_only", "file": str(csv), "poisson_ratio": 0.5}]})
    work = tmp_path / "work"
    target = "results/measurements/e_only/restitution_fit.nc"
    env = {**os.environ, "VISCOIMPACT_TEST_REWRITE": str(csv),
           "PYTHONPATH": os.pathsep.join([str(hook), os.environ.get("PYTHONPATH", "")])}
    proc = run_snakemake(snakefile, work, "--cores", "1", target, configfile=cfg, env=env,
                         timeout=900)
    assert proc.returncode != 0, proc_output(proc)
    log = (work / "logs" / "measurements_restitution" / "e_only.log").read_text()
    assert "changed while this job read it" in log, log[-3000:]
    assert not (work / target).exists()
    # the next run (the user done editing) computes it: not "Nothing to be done"
    dry = run_snakemake(snakefile, work, "-n", target, configfile=cfg)
    assert dry.returncode == 0, proc_output(dry)
    assert "rule measurements_restitution:" in dry.stdout + dry.stderr


def test_two_inversions_into_one_folder_at_once_both_finish(tmp_path):
    out = tmp_path / "same"
    cmd = [sys.executable, "-m", "viscoimpact", "invert", "viscoimpact:examples/br_synthetic.csv",
           "--poisson", "0.5", "--out", str(out), "--bootstrap", "0", "--model", "approx7"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              cwd=tmp_path) for _ in range(2)]
    res = [p.communicate(timeout=900) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], res
    names = sorted(p.name for p in out.iterdir())
    assert names == ["spectrum.nc", "spectrum.pdf", "spectrum.png", "spectrum_numbers.rst"]
    from viscoimpact.io import read_netcdf

    assert read_netcdf(out / "spectrum.nc").attrs["n_impacts"] > 0


@pytest.fixture(scope="module")
def braced(tmp_path_factory):
    """The workflow cloned inside a folder named ``x{name}``, run to results/models/
    kv_vs_paper.nc from the clone (its own working directory)."""
    root = tmp_path_factory.mktemp("braces") / "x{name}"
    snakefile = copy_workflow(root / "clone")
    cfg = write_config(root / "small.yaml", SMALL)
    clone = snakefile.parent
    proc = run_snakemake(snakefile, clone, "--cores", "1", "results/models/kv_vs_paper.nc",
                         configfile=cfg, timeout=900)
    assert proc.returncode == 0, proc_output(proc)
    return {"snakefile": snakefile, "clone": clone, "root": root}


def test_a_clone_inside_a_folder_with_braces_runs(braced):
    assert (braced["clone"] / "results" / "models" / "kv_vs_paper.nc").is_file()
    # and the whole DAG builds (every rule's inputs, scripts and logs)
    cfg = write_config(braced["root"] / "all.yaml", SMALL)
    dry = run_snakemake(braced["snakefile"], braced["clone"], "-n", configfile=cfg)
    assert dry.returncode == 0, proc_output(dry)
    assert "WildcardError" not in dry.stderr


@pytest.mark.parametrize(("change", "reruns"), [
    ({"laws_n_speeds": 7, "laws_tolerances": [0.02]}, False),
    ({"thresholds": [0.02]}, True),
])
def test_models_compute_reruns_only_for_its_own_keys(braced, change, reruns):
    cfg = yaml.safe_load(yaml.safe_dump(SMALL))
    cfg["models"] = {**cfg.get("models", {}), **change}
    path = write_config(braced["root"] / "changed.yaml", cfg)
    dry = run_snakemake(braced["snakefile"], braced["clone"], "-n",
                        "results/models/kv_vs_paper.nc", configfile=path)
    assert dry.returncode == 0, proc_output(dry)
    out = dry.stdout + dry.stderr
    assert ("rule models_compute:" in out) is reruns, out[-2000:]
