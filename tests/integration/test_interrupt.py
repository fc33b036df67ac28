"""Interrupted runs: the pipeline killed in the middle of a job recovers with the normal command.

Each case starts from a copy of the shared finished run (conftest.pipeline) with one output
deleted, so that exactly its job (and what depends on it) reruns, and holds that job at the
moment it is about to move the finished temporary file of that output into place: a
``sitecustomize`` put on PYTHONPATH for this run only wraps ``os.replace`` (the last step of
viscoimpact.io.atomic_path) to wait there.  The test then kills the run, reruns it with the
plain command (no --rerun-incomplete, no --unlock: the workflow profile and the Snakefile must
handle that), and checks that no temporary file is left in results/, every output is readable,
and the results are byte-identical to the uninterrupted run.  The cases run concurrently
(fixture ``killed_runs``), each on its own copy.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from conftest import (
    assert_readable,
    clone_run,
    digests,
    proc_output,
    result_files,
    run_snakemake,
    snakemake_argv,
)

pytestmark = pytest.mark.slow

STALL = '''
import json, os, time
_spec = json.loads(os.environ["VISCOIMPACT_TEST_STALL"])
_replace = os.replace

def _stalling_replace(src, dst, *args, **kwargs):
    if os.path.realpath(dst) == _spec["target"]:
        open(_spec["mark"], "w").close()
        t0 = time.monotonic()
        while not os.path.exists(_spec["release"]) and time.monotonic() - t0 < 120:
            time.sleep(0.05)
    return _replace(src, dst, *args, **kwargs)

os.replace = _stalling_replace
'''

# (signal, whom, output whose write is interrupted); the outputs are looked up in the finished
# run, so a renamed output fails loudly here
CASES = {
    # the whole process group, no cleanup possible: fig2_compute has written k_beta.nc and
    # is moving asymptote_validity.csv into place; leaves Snakemake's lock and incomplete
    # markers, the written output and the temporary file
    "SIGKILL group, second output of a job": (
        signal.SIGKILL, "group", "results/fig2/asymptote_validity.csv"),
    # what a terminal or CI cancel does: Snakemake stops after its jobs, the job (SIGTERM
    # turned into SystemExit by io.script_log) removes its temporary file
    "SIGTERM group, while plotting": (
        signal.SIGTERM, "group", "results/fig2/fig2_k_beta.pdf"),
    # `kill <snakemake pid>`: Snakemake lets the running job finish and starts no other
    "SIGTERM snakemake only": (signal.SIGTERM, "snakemake", "results/fig2/k_beta.nc"),
}


def _temps(work: Path) -> list[str]:
    return [p for p in result_files(work) if Path(p).name.startswith(".")]


def _group_gone(pgid: int, timeout: float = 30.0) -> bool:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


#: the netCDF-C/HDF5 libraries are not thread-safe: two threads reading NetCDF files at once
#: crash the process (a segmentation fault, seen here); the cases read their results in turn
_READ_LOCK = threading.Lock()


def _assert_all_readable(work: Path) -> None:
    with _READ_LOCK:
        for path in result_files(work):
            assert_readable(work / path)


@pytest.fixture(scope="module")
def killed_runs(pipeline, tmp_path_factory):
    """Every case of CASES run at once, each in a thread of its own (each case is its own
    copy of the finished run, and most of a case's time is spent waiting on its processes):
    case -> the Future of :func:`_kill_and_recover`, whose assertions its test re-raises."""
    with ThreadPoolExecutor(max_workers=len(CASES)) as pool:
        yield {case: pool.submit(_kill_and_recover, pipeline,
                                 tmp_path_factory.mktemp(f"kill{i}"), case)
               for i, case in enumerate(CASES)}


@pytest.mark.parametrize("case", list(CASES))
def test_killed_run_recovers(killed_runs, case):
    killed_runs[case].result(timeout=900)


def _kill_and_recover(pipeline, tmp_path, case):
    """One case: hold the job at the output's move into place, send the signal, check the
    state left behind, rerun with the plain command and check the results."""
    sig, whom, target = CASES[case]
    assert target in pipeline["digests"], f"{target} is no longer an output"
    work = clone_run(pipeline, tmp_path / "work")
    (work / target).unlink()
    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(STALL)
    mark, release = tmp_path / "stalled", tmp_path / "release"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [
        str(site), os.environ.get("PYTHONPATH")])), VISCOIMPACT_TEST_STALL=json.dumps({
            "target": os.path.realpath(work / target), "mark": str(mark),
            "release": str(release)}))
    argv = snakemake_argv(pipeline["snakefile"], work, "--cores", "2",
                          configfile=pipeline["config"])
    proc = subprocess.Popen([sys.executable, "-m", "snakemake", *argv], cwd=work, env=env,
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        t0 = time.monotonic()
        while not mark.exists():
            assert proc.poll() is None, "the run ended before the stall:\n" + proc.stdout.read()
            assert time.monotonic() - t0 < 120, "the job never reached the stall"
            time.sleep(0.05)
        # held mid-job: the output's temporary file is written, not yet moved into place
        assert len(_temps(work)) == 1 and not (work / target).exists(), result_files(work)
        if whom == "group":
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
        release.touch()  # lets a job that survived the signal go on
        out, _ = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode != 0, out
    assert _group_gone(proc.pid), "processes of the killed run survive"

    if sig == signal.SIGKILL:
        # the state the plain rerun has to cope with
        assert any((work / ".snakemake" / "locks").iterdir()), "no stale lock to recover from"
        assert any((work / ".snakemake" / "incomplete").iterdir())
    else:
        # a terminated job cleans up after itself; what is there is complete
        assert _temps(work) == [], result_files(work)
        _assert_all_readable(work)

    rerun = run_snakemake(pipeline["snakefile"], work, "--cores", "2",
                          configfile=pipeline["config"])
    assert rerun.returncode == 0, proc_output(rerun)
    assert "workflow specific profile" in rerun.stderr, rerun.stderr
    assert result_files(work) == sorted(pipeline["digests"]), "temporary or missing files"
    _assert_all_readable(work)
    assert digests(work) == pipeline["digests"]
    if sig == signal.SIGKILL:
        after = run_snakemake(pipeline["snakefile"], work, "-n", configfile=pipeline["config"])
        assert "Nothing to be done" in after.stdout + after.stderr, proc_output(after)
