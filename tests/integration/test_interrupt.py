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

import contextlib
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

pytestmark = [pytest.mark.slow, pytest.mark.faults]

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

# the same stall one step earlier, at the fsync of the output's temporary file: before the
# job checks that its run is alive (io.atomic_path); the mark holds the job's pid
STALL_BEFORE_CHECK = '''
import json, os, time
_spec = json.loads(os.environ["VISCOIMPACT_TEST_STALL"])
_fsync = os.fsync
_name = os.path.basename(_spec["target"])

def _stalling_fsync(fd):
    path = os.readlink(f"/proc/self/fd/{fd}")
    if (os.path.dirname(path) == os.path.dirname(_spec["target"])
            and os.path.basename(path).startswith("." + _name + ".")):
        with open(_spec["mark"], "w") as fh:
            fh.write(str(os.getpid()))
        t0 = time.monotonic()
        while not os.path.exists(_spec["release"]) and time.monotonic() - t0 < 300:
            time.sleep(0.05)
    return _fsync(fd)

os.fsync = _stalling_fsync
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


def _stall_env(target: Path, tmp_path: Path, stall: str, name: str = ""):
    """The environment of a run whose job stalls at ``target`` (``stall``: STALL or
    STALL_BEFORE_CHECK, put on PYTHONPATH as sitecustomize), with the mark file the job
    writes when held and the release file that lets it go on: (env, mark, release)."""
    tag = f"_{name}" if name else ""
    site = tmp_path / f"site{tag}"
    site.mkdir()
    (site / "sitecustomize.py").write_text(stall)
    mark, release = tmp_path / f"stalled{tag}", tmp_path / f"release{tag}"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [
        str(site), os.environ.get("PYTHONPATH")])), VISCOIMPACT_TEST_STALL=json.dumps({
            "target": os.path.realpath(target), "mark": str(mark), "release": str(release)}))
    return env, mark, release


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
    env, mark, release = _stall_env(work / target, tmp_path, STALL)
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


def test_orphan_of_a_killed_run_does_not_overwrite_a_newer_result(pipeline, tmp_path):
    """Issue 16, row 1, end to end: ``kill -9`` of the snakemake process alone (not its group)
    while fig2_compute is about to move k_beta.nc into place; a rerun with a changed config
    finishes; then the orphaned job goes on.  It must not move its stale k_beta.nc over the
    rerun's (io.check_run_alive), and the rerun's results must stand (``-n``: nothing to do)."""
    import yaml

    target = "results/fig2/k_beta.nc"
    work = clone_run(pipeline, tmp_path / "work")
    (work / target).unlink()
    env, mark, release = _stall_env(work / target, tmp_path, STALL_BEFORE_CHECK)
    argv = snakemake_argv(pipeline["snakefile"], work, "--cores", "2",
                          configfile=pipeline["config"])
    # output to a file: the orphan keeps the killed run's stdout open (a pipe would not end)
    out = (tmp_path / "run.log").open("w")
    proc = subprocess.Popen([sys.executable, "-m", "snakemake", *argv], cwd=work, env=env,
                            stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT,
                            start_new_session=True)
    out.close()
    orphan = None
    try:
        t0 = time.monotonic()
        while not (mark.exists() and mark.read_text()):
            assert proc.poll() is None, ("the run ended before the stall:\n"
                                         + (tmp_path / "run.log").read_text())
            assert time.monotonic() - t0 < 300, "the job never reached the stall"
            time.sleep(0.05)
        orphan = int(mark.read_text())
        proc.send_signal(signal.SIGKILL)  # snakemake alone: its job lives on
        proc.wait(timeout=60)
        os.kill(orphan, 0)  # the orphan is still there, held at the move

        changed = yaml.safe_load(Path(pipeline["config"]).read_text())
        changed["fig2"]["n_beta"] = int(changed["fig2"]["n_beta"]) + 2
        cfg = tmp_path / "changed.yaml"
        cfg.write_text(yaml.safe_dump(changed))
        rerun = run_snakemake(pipeline["snakefile"], work, "--cores", "2", configfile=cfg)
        assert rerun.returncode == 0, proc_output(rerun)
        newer = (work / target).read_bytes()

        release.touch()  # the orphan goes on to its move into place
        t0 = time.monotonic()
        while time.monotonic() - t0 < 120:
            try:
                os.kill(orphan, 0)
            except ProcessLookupError:
                break
            time.sleep(0.05)
        else:
            raise AssertionError("the orphaned job did not end after its release")
        orphan = None
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        if orphan is not None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(orphan, signal.SIGKILL)
    assert (work / target).read_bytes() == newer, "the orphan overwrote the newer result"
    assert _temps(work) == [], result_files(work)
    from viscoimpact.io import read_netcdf

    assert read_netcdf(work / target).sizes["beta"] == changed["fig2"]["n_beta"]
    after = run_snakemake(pipeline["snakefile"], work, "-n", configfile=cfg)
    assert "Nothing to be done" in after.stdout + after.stderr, proc_output(after)


def _held_run(pipeline, work: Path, tmp_path: Path, name: str, target: str):
    """Start snakemake on ``target`` alone, its job held before moving ``target`` into place;
    returns (process, release file) once the job is held."""
    env, mark, release = _stall_env(work / target, tmp_path, STALL, name)
    argv = snakemake_argv(pipeline["snakefile"], work, "--cores", "1", target,
                          configfile=pipeline["config"])
    proc = subprocess.Popen([sys.executable, "-m", "snakemake", *argv], cwd=work, env=env,
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    t0 = time.monotonic()
    while not mark.exists():
        if proc.poll() is not None:
            raise AssertionError(f"run {name} ended before the stall:\n" + proc.stdout.read())
        assert time.monotonic() - t0 < 300, f"the job of run {name} never reached the stall"
        time.sleep(0.05)
    return proc, release


def test_a_runs_exit_keeps_the_locks_of_a_run_beside_it(pipeline, tmp_path):
    """Issue 16, row 2, end to end: run A builds Fig. 2's data, run B (started during A) Fig.
    1's; when A exits, B's lock files must stay, so that run C on B's target, started then, is
    refused (Snakemake's LockException) instead of running B's job a second time."""
    a_target, b_target = "results/fig2/k_beta.nc", "results/fig1/contact_radius.nc"
    work = clone_run(pipeline, tmp_path / "work")
    for t in (a_target, b_target):
        (work / t).unlink()
    procs = []
    try:
        a, release_a = _held_run(pipeline, work, tmp_path, "a", a_target)
        procs.append(a)
        b, release_b = _held_run(pipeline, work, tmp_path, "b", b_target)
        procs.append(b)
        release_a.touch()
        out_a, _ = a.communicate(timeout=300)
        assert a.returncode == 0, out_a
        locks = work / ".snakemake" / "locks"
        assert locks.is_dir() and any(locks.iterdir()), "run A removed run B's lock files"
        c = run_snakemake(pipeline["snakefile"], work, "--cores", "1", b_target,
                          configfile=pipeline["config"])
        assert c.returncode != 0 and "cannot be locked" in c.stdout + c.stderr, proc_output(c)
        release_b.touch()
        out_b, _ = b.communicate(timeout=300)
        assert b.returncode == 0, out_b
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    assert not (work / ".snakemake" / "locks").exists() or not any(
        (work / ".snakemake" / "locks").iterdir())
    assert _temps(work) == [], result_files(work)
    for t in (a_target, b_target):
        assert digests(work)[t] == pipeline["digests"][t]
