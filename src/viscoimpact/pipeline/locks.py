"""Recovery after a killed run: the run lock, stale Snakemake locks, the run identity of
jobs, and the isolated patch of Snakemake's lock removal."""

from __future__ import annotations

import fcntl
import os
import shutil
from pathlib import Path

#: held (flock) by every snakemake process running this workflow, for the process's lifetime:
#: shared by each live run, exclusive only for the instant in which a run that found no other
#: alive clears the lock files a dead run left behind
RUN_FLOCK = Path(".snakemake") / "viscoimpact.flock"
_run_flock = None


def clear_stale_locks(workdir: str | Path = ".", wait: float = 30.0) -> bool:
    """Remove Snakemake's directory lock when it is provably stale; return whether it did.

    Snakemake locks a working directory with files under .snakemake/locks/ and deletes them on
    exit, but a run killed with SIGKILL (or a power loss) leaves them behind, and every later
    run stops with LockException until `snakemake --unlock`.  Each run of this workflow holds
    a shared OS lock (flock) on RUN_FLOCK while it lives; the kernel drops it when the process
    dies, however it dies.  Getting it *exclusively* thus proves that no other run of this
    workflow is alive in this directory, so lock files there are left over from dead runs:
    they are removed, and the lock is turned into a shared one.  If another run is alive,
    nothing is touched (whichever run came first) and Snakemake's own lock check applies.
    """
    global _run_flock
    if _run_flock is not None:
        return False
    flock = Path(workdir) / RUN_FLOCK
    flock.parent.mkdir(exist_ok=True)
    fh = open(flock, "a")  # not inherited by the jobs' processes (PEP 446)
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:  # another live run holds it: share it
        import time

        deadline = time.monotonic() + wait
        while True:
            try:
                fcntl.flock(fh, fcntl.LOCK_SH | fcntl.LOCK_NB)
                break
            except OSError:  # a run is clearing stale locks (an instant) or flock unsupported
                if time.monotonic() > deadline:
                    fh.close()
                    return False
                time.sleep(0.05)
        _run_flock = fh
        return False
    _run_flock = fh  # kept open, so the lock lasts as long as this process
    locks = Path(workdir) / ".snakemake" / "locks"
    cleared = False
    if locks.is_dir() and any(locks.iterdir()):
        shutil.rmtree(locks)
        cleared = True
    fcntl.flock(fh, fcntl.LOCK_SH)  # let other runs start beside this one
    return cleared


#: environment variable naming the run (host, pid, process start time) that started a job:
#: viscoimpact.io.atomic_path refuses to move a job's output into place once that run is gone
RUN_ENV = "VISCOIMPACT_RUN"


def mark_run(environ: dict | None = None) -> str:
    """Record this process as the run of its jobs (``RUN_ENV`` in the environment the jobs
    inherit); returns the value.  Called by the Snakefile in the main snakemake process."""
    from ..io import run_identity

    env = os.environ if environ is None else environ
    env[RUN_ENV] = run_identity(os.getpid())
    return env[RUN_ENV]


#: the Snakemake release whose private ``FilePersistence._delete_locks`` the patch below
#: replaces (requirements.lock pins it), and the SHA-256 of that method's source there: the
#: patch applies only when both match (tests/unit/test_reliability.py fails on any other)
SNAKEMAKE_PINNED = "9.27.1"
DELETE_LOCKS_SHA256 = "831014b3c20699d137d11b9d65c801ed611706ec5e9ca0cc2a7bea54a0d5be03"


def _delete_locks_source() -> tuple[str | None, str | None]:
    """(Snakemake's version, SHA-256 of the source of FilePersistence._delete_locks), None
    for what cannot be found."""
    import hashlib
    import inspect

    try:
        import snakemake
        from snakemake.persistence.file import FilePersistence
    except ImportError:
        return None, None
    fn = getattr(FilePersistence, "_delete_locks", None)
    fn = getattr(fn, "_viscoimpact_original", fn)
    try:
        src = inspect.getsource(fn) if fn is not None else None
    except (OSError, TypeError):
        src = None
    digest = hashlib.sha256(src.encode()).hexdigest() if src is not None else None
    return getattr(snakemake, "__version__", None), digest


def protect_other_runs_locks() -> bool:
    """Make Snakemake remove only its own lock files on exit, not the whole locks directory
    with the lock files of other runs beside it (Snakemake 9.27.1:
    ``FilePersistence._delete_locks`` ends with ``shutil.rmtree`` of ``.snakemake/locks``; no
    public setting changes that: docs/reliability.md).  Applies only to the pinned Snakemake
    (:data:`SNAKEMAKE_PINNED`, whose method's source has :data:`DELETE_LOCKS_SHA256`); on any
    other it warns and changes nothing.  Returns whether the patch is in place."""
    try:
        from snakemake.persistence.file import FilePersistence
    except ImportError:  # pragma: no cover - another Snakemake layout: nothing to patch
        return False
    if getattr(FilePersistence._delete_locks, "_viscoimpact", False):
        return True
    version, digest = _delete_locks_source()
    if version != SNAKEMAKE_PINNED or digest != DELETE_LOCKS_SHA256:
        import warnings

        warnings.warn(
            f"Snakemake {version} is not the pinned {SNAKEMAKE_PINNED} (or its lock removal "
            "changed): the patch that keeps other runs' lock files is not applied; two runs "
            "in one directory may lose each other's locks (docs/reliability.md)",
            RuntimeWarning, stacklevel=2)
        return False
    original = FilePersistence._delete_locks

    def _delete_locks(self) -> None:
        for lockfile in self._lockfile.values():
            try:
                os.remove(lockfile)
            except FileNotFoundError:
                pass
        self._lockfile.clear()
        try:
            os.rmdir(self._lockdir)  # only if no other run's lock file is left in it
        except OSError:
            pass

    _delete_locks._viscoimpact = True
    _delete_locks._viscoimpact_original = original
    FilePersistence._delete_locks = _delete_locks
    return True
