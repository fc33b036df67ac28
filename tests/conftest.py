"""Shared test helpers: running the Snakemake workflow in temporary directories, one shared run
of the pipeline on a small config, and the hypothesis profiles."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, settings

REPO = Path(__file__).resolve().parents[1]
#: what a workflow needs beside its Snakefile; src/ only so that its modules' mtimes count
WORKFLOW_PARTS = ("Snakefile", "config", "workflow", "src", "profiles")

#: small test configs (files, merged over config/config.yaml)
CONFIGS = Path(__file__).resolve().parent / "configs"
#: the settings of the shared pipeline run (tests/configs/small.yaml)
SMALL = yaml.safe_load((CONFIGS / "small.yaml").read_text())

# hypothesis: a fixed, derandomized profile on CI (CI=true), so a CI run is reproducible;
# locally a random one that keeps its example database
settings.register_profile("ci", derandomize=True, database=None, deadline=None,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, print_blob=True)
settings.load_profile("ci" if os.environ.get("CI", "").lower() in ("1", "true", "yes") else "dev")


def copy_workflow(dest: Path) -> Path:
    """Copy the workflow (Snakefile, config/, workflow/, src/ with its data/, profiles/) to
    ``dest``; return its Snakefile.

    The scripts still import the installed viscoimpact; the copy of src/ only stands in for
    the rules' declared source inputs, so a test may touch them without touching the repo.
    """
    dest.mkdir(parents=True, exist_ok=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
    for part in WORKFLOW_PARTS:
        src = REPO / part
        if src.is_dir():
            shutil.copytree(src, dest / part, ignore=ignore)
        else:
            shutil.copy2(src, dest / part)
    return dest / "Snakefile"


def write_config(path: Path, cfg: dict) -> Path:
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def snakemake_argv(snakefile: Path, workdir: Path, *args: str,
                   configfile: Path | None = None) -> list[str]:
    """Snakemake's arguments (without the program) for a run of ``snakefile`` in ``workdir``."""
    argv = ["-s", str(snakefile), "--directory", str(workdir)]
    if configfile is not None:
        argv += ["--configfile", str(configfile)]
    return argv + list(args)


def run_snakemake(
    snakefile: Path, workdir: Path, *args: str, configfile: Path | None = None, timeout=300,
    env: dict | None = None,
) -> subprocess.CompletedProcess:
    """Run the venv's snakemake on ``snakefile`` in ``workdir``; output captured as text.

    The process runs in ``workdir`` (created), so the workflow profile is found beside the
    Snakefile as it is for ``make results``, not through the directory pytest runs in.
    """
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "snakemake",
           *snakemake_argv(snakefile, workdir, *args, configfile=configfile)]
    return subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL,
        cwd=workdir, env=env,
    )


def run_snakemake_many(runs: list[dict], parallel: int = 2,
                       timeout=300) -> list[subprocess.CompletedProcess]:
    """Several short snakemake runs with one Snakemake import (tests/snakebatch.py forks per run).

    Each run is a dict with ``snakefile``, ``workdir``, ``args`` (tuple) and optionally
    ``configfile``; returns a CompletedProcess per run, in order, as :func:`run_snakemake`.
    """
    jobs = []
    for i, r in enumerate(runs):
        work = Path(r["workdir"])
        work.mkdir(parents=True, exist_ok=True)
        log = work.parent / f".{work.name}.batch{i}"
        jobs.append({
            "argv": snakemake_argv(r["snakefile"], work, *r.get("args", ()),
                                   configfile=r.get("configfile")),
            "cwd": str(work), "stdout": f"{log}.out", "stderr": f"{log}.err",
        })
    proc = subprocess.run(
        [sys.executable, str(Path(__file__).with_name("snakebatch.py"))],
        input=json.dumps({"parallel": parallel, "jobs": jobs}), capture_output=True, text=True,
        timeout=timeout,
    )
    assert proc.returncode == 0, proc.stderr
    codes = json.loads(proc.stdout)
    out = []
    for job, code in zip(jobs, codes, strict=True):
        stdout, stderr = (Path(job[k]).read_text() for k in ("stdout", "stderr"))
        for k in ("stdout", "stderr"):
            Path(job[k]).unlink()
        out.append(subprocess.CompletedProcess(job["argv"], code, stdout, stderr))
    return out


def proc_output(proc: subprocess.CompletedProcess) -> str:
    """A run's stdout and stderr, labelled, for assertion messages."""
    return f"--- stdout\n{proc.stdout}\n--- stderr\n{proc.stderr}"


def result_files(work: Path, top: str = "results") -> list[str]:
    """Every file under ``work/top`` (hidden ones too), as sorted paths relative to ``work``."""
    root = work / top
    if not root.exists():
        return []
    return sorted(p.relative_to(work).as_posix() for p in root.rglob("*") if p.is_file())


def digests(work: Path, top: str = "results") -> dict[str, str]:
    """sha256 of every file under ``work/top``, by path relative to ``work``."""
    return {p: hashlib.sha256((work / p).read_bytes()).hexdigest()
            for p in result_files(work, top)}


def assert_readable(path: Path) -> None:
    """Open a result file with a reader of its format (a new output format needs one here)."""
    if path.suffix == ".nc":
        from viscoimpact.io import read_netcdf

        ds = read_netcdf(path)
        assert ds.sizes or ds.data_vars, path
    elif path.suffix == ".csv":
        import pandas as pd

        assert len(pd.read_csv(path)) > 0, path
    elif path.suffix == ".png":
        from PIL import Image

        with Image.open(path) as im:
            im.load()
            assert im.size[0] > 0 and im.size[1] > 0, path
    elif path.suffix == ".pdf":
        data = path.read_bytes()
        assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF"), path
    elif path.suffix == ".rst":
        from docutils.core import publish_doctree

        text = path.read_text(encoding="utf-8")
        assert text.strip(), path
        publish_doctree(text, settings_overrides={"halt_level": 2, "report_level": 5})
    elif path.suffix == ".md":
        text = path.read_text(encoding="utf-8")
        assert text.startswith("#") and "|" in text, path
    else:
        raise AssertionError(f"no reader for {path}: add one to conftest.assert_readable")


def snapshot(work: Path, tops=("results", "logs")) -> dict[str, tuple[str, int]]:
    """(sha256, mtime in ns) of every file under the given directories of ``work``."""
    return {p: (h, (work / p).stat().st_mtime_ns)
            for top in tops for p, h in digests(work, top).items()}


#: the shared pipeline run: started in the background as soon as the tests are collected, if
#: any of them needs it, so that it runs while the unit tests do (testpaths: unit first)
_PIPELINE: dict = {}


def _start_pipeline(root: Path) -> None:
    snakefile = copy_workflow(root / "wf")
    cfg = write_config(root / "small.yaml", SMALL)
    work = root / "work"
    work.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "snakemake",
           *snakemake_argv(snakefile, work, "--cores", "2", configfile=cfg)]
    with open(root / "pipeline.out", "w") as out, open(root / "pipeline.err", "w") as err:
        proc = subprocess.Popen(cmd, cwd=work, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
    _PIPELINE.update(root=root, snakefile=snakefile, config=cfg, work=work, proc=proc,
                     t0=time.monotonic())


def pytest_collection_finish(session):
    if session.config.option.collectonly or _PIPELINE:
        return
    if any("pipeline" in getattr(item, "fixturenames", ()) for item in session.items):
        _start_pipeline(session.config._tmp_path_factory.mktemp("pipeline"))


def pytest_sessionfinish(session):
    proc = _PIPELINE.get("proc")
    if proc is not None and proc.poll() is None:  # the session ended before it was needed
        proc.kill()
        proc.wait()


@pytest.fixture(scope="session")
def pipeline(tmp_path_factory):
    """The workflow copied to a temporary directory and run once, to the end, on SMALL.

    Shared by the tests of the pipeline's outputs; a test that changes its files must restore
    them (or work on a copy of ``work``, see :func:`clone_run`).  The run itself was started
    when the tests were collected (:func:`pytest_collection_finish`); this waits for it.
    """
    if not _PIPELINE:
        _start_pipeline(tmp_path_factory.mktemp("pipeline"))
    p = _PIPELINE
    proc = p["proc"]
    try:
        proc.wait(timeout=max(1.0, 1800.0 - (time.monotonic() - p["t0"])))
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    res = subprocess.CompletedProcess(proc.args, proc.returncode,
                                      (p["root"] / "pipeline.out").read_text(),
                                      (p["root"] / "pipeline.err").read_text())
    assert res.returncode == 0, proc_output(res)
    return {"snakefile": p["snakefile"], "config": p["config"], "work": p["work"],
            "digests": digests(p["work"]), "stdout": res.stdout, "stderr": res.stderr}


def clone_run(pipeline: dict, dest: Path) -> Path:
    """A copy of the shared run's working directory (results, logs and Snakemake's metadata,
    with their time stamps) at ``dest``, for tests that change or interrupt it."""
    shutil.copytree(pipeline["work"], dest, symlinks=True)
    return dest


@pytest.fixture(autouse=True, scope="session")
def _solvers_compile_quietly():
    """The one-line notice of a solver compiling on first use (viscoimpact._numba_cache.notice)
    is tested in fresh processes (tests/unit/test_first_call.py); in the test processes it
    would land in the captured stderr of whichever test happens to compile first."""
    from viscoimpact import _numba_cache

    _numba_cache._said.update(part for part, _ in _numba_cache.PARTS.values())
