"""The workflow on a Slurm cluster gives the same results as a local run.

Run by `make test-slurm` (which sets VISCOIMPACT_TEST_SLURM=1), not by `make test`.  A session
fixture brings up a one-node cluster on this machine with .ci/slurm-up.sh (as root; installs
slurm-wlm and munge with apt-get if missing) unless one answers already, and stops what it
started with .ci/slurm-down.sh.  Each sweep of SWEEPS runs once locally and once with
`--workflow-profile profiles/slurm` (its jobs on one numba thread); every job of the Slurm run
must have gone through sbatch and finished there, and every result file must be byte-identical
to the local one (a NetCDF file that differs in bytes only is accepted if its values and
attributes are identical).
"""

from __future__ import annotations

import fnmatch
import os
import re
import shutil
import subprocess

import pytest
import xarray as xr
from conftest import REPO, SMALL, copy_workflow, proc_output, run_snakemake, write_config

from viscoimpact.io import read_netcdf

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        os.environ.get("VISCOIMPACT_TEST_SLURM") != "1",
        reason="the Slurm test starts a one-node Slurm cluster; run it with `make test-slurm`",
    ),
]

PROFILE = REPO / "profiles" / "slurm"

#: name: (snakemake targets, config merged over SMALL, result files not compared (globs),
#: NetCDF variables not compared (wall times)).  The results of each sweep must not depend on
#: where its jobs ran.  "hereditary" scatters the approx7 grids over two balls and two one-mode
#: solids; "bench_stability" runs one job per method on a small grid (methods and settings that
#: stay far from the wall-time limit, so no status depends on the machine's speed).
SWEEPS = {
    "figures": (["all"], {}, [], []),
    "hereditary": (
        ["results/models/approx7_rows.csv"],
        {"hereditary": {"diameters": [0.0064, 0.0254], "one_mode_g1": [0.3, 1.0]}}, [], []),
    "bench_stability": (
        ["results/bench/stability.nc"],
        {"bench": {"work_precision": {"n_s": 2},
                   "stability": {"n_s": 5, "s_min": 1.0e-4, "s_max": 1.0e+4,
                                 "methods": ["rk2_nan", "rk45", "taylor", "interpolant", "eq11"],
                                 "settings": {"rk2": [0.1, 0.01], "rk45": [1.0e-3, 1.0e-6],
                                              "taylor": [1.0e-8, 1.0e-15]}}}},
        [], ["seconds"]),
}


def _merge(base: dict, over: dict) -> dict:
    """``over`` merged into ``base`` recursively (dicts merged, anything else replaced)."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out.get(k, {}), v) if isinstance(v, dict) else v
    return out


def _sinfo_idle() -> bool:
    if shutil.which("sinfo") is None:
        return False
    proc = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True,
                          timeout=30, stdin=subprocess.DEVNULL)
    return proc.returncode == 0 and "idle" in proc.stdout.split()


@pytest.fixture(scope="session")
def slurm_cluster():
    """A Slurm cluster that answers `sinfo`: the one present, or one brought up here."""
    if _sinfo_idle():
        yield "present"
        return
    if shutil.which("sbatch") is None and os.geteuid() != 0:
        pytest.skip("no Slurm here: no sbatch on PATH, and not root to install slurm-wlm")
    up = subprocess.run(["bash", str(REPO / ".ci" / "slurm-up.sh")], capture_output=True,
                        text=True, timeout=900, stdin=subprocess.DEVNULL)
    if up.returncode != 0:
        tail = "\n".join((up.stdout + up.stderr).strip().splitlines()[-15:])
        subprocess.run(["bash", str(REPO / ".ci" / "slurm-down.sh")], capture_output=True)
        pytest.skip(f"cannot start a one-node Slurm cluster (.ci/slurm-up.sh exit "
                    f"{up.returncode}):\n{tail}")
    try:
        yield "started"
    finally:
        subprocess.run(["bash", str(REPO / ".ci" / "slurm-down.sh")], capture_output=True,
                       timeout=120)


def _files(work):
    root = work / "results"
    return sorted(p.relative_to(work).as_posix() for p in root.rglob("*") if p.is_file())


def _submitted(out: str) -> dict[str, list[str]]:
    """Slurm job ids by rule, from Snakemake's 'submitted with SLURM jobid' lines."""
    jobs: dict[str, list[str]] = {}
    for jobid, rule in re.findall(r"submitted with SLURM jobid (\d+) \(log: \S*/rule_(\w+)/",
                                  out):
        jobs.setdefault(rule, []).append(jobid)
    return jobs


def _planned(out: str) -> dict[str, int]:
    """Jobs per rule from the job stats table Snakemake prints before running."""
    planned = {}
    for line in out.split("Job stats:", 1)[1].splitlines()[3:]:
        rule, n = line.split()
        if rule == "total":
            return planned
        planned[rule] = int(n)
    raise AssertionError(f"no job stats table in the output:\n{out}")


@pytest.mark.parametrize("name", sorted(SWEEPS))
def test_slurm_run_equals_local_run(name, slurm_cluster, tmp_path):
    targets, override, ignore, timings = SWEEPS[name]
    snakefile = copy_workflow(tmp_path / "wf")
    cfg = write_config(tmp_path / "config.yaml", _merge(SMALL, override))

    local = tmp_path / "local"
    proc = run_snakemake(snakefile, local, "--cores", "2", *targets, configfile=cfg,
                         timeout=1800)
    assert proc.returncode == 0, proc_output(proc)

    # sbatch passes the environment on: the jobs run the solver on one numba thread (the local
    # run on all cores), so the comparison also covers the number of threads
    slurm = tmp_path / "slurm"
    proc = run_snakemake(snakefile, slurm, "--workflow-profile", str(PROFILE), *targets,
                         configfile=cfg, timeout=3600,
                         env={**os.environ, "NUMBA_NUM_THREADS": "1"})
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, proc_output(proc)

    # every job but the local target rules went through sbatch, and Slurm saw it complete
    planned = {r: n for r, n in _planned(out).items() if r not in ("all", "report_targets")}
    submitted = _submitted(out)
    assert {r: len(ids) for r, ids in submitted.items()} == planned, out
    ids = [i for v in submitted.values() for i in v]
    states = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%i %T", "-j", ",".join(ids)],
                            capture_output=True, text=True, timeout=60).stdout
    assert dict(line.split() for line in states.splitlines()) == dict.fromkeys(ids, "COMPLETED")

    files = [f for f in _files(local) if not any(fnmatch.fnmatch(f, g) for g in ignore)]
    assert files, "the sweep made no result file"
    assert _files(slurm) == _files(local)
    differ = [f for f in files if (local / f).read_bytes() != (slurm / f).read_bytes()]
    for f in differ:
        assert f.endswith(".nc"), f"{f} differs between the local and the Slurm run"
        a, b = (read_netcdf(w / f) for w in (local, slurm))
        xr.testing.assert_identical(a.drop_vars(timings, errors="ignore"),
                                    b.drop_vars(timings, errors="ignore"))
    print(f"{name}: {len(files)} result files, {len(files) - len(differ)} byte-identical, "
          f"{len(differ)} NetCDF identical in values; {len(ids)} Slurm jobs")
