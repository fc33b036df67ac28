"""Reading and writing results: atomic, byte-reproducible NetCDF and CSV, and script logs.

Every writer here goes through :func:`atomic_path`: the data are written to a temporary file in
the destination's directory and moved over the destination with :func:`os.replace`, so an
interrupted job leaves either the old file or none, never a half-written one.

NetCDF output is byte-reproducible: two writes of the same Dataset give identical files.  The
netCDF-C library turns off HDF5's object time stamps and its ``_NCProperties`` attribute holds
only library versions, so nothing time- or path-dependent is embedded (checked by
``tests/unit/test_io.py``).
"""

from __future__ import annotations

import contextlib
import errno
import glob
import json
import logging
import os
import re
import signal
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any, TypeVar

import pandas as pd
import xarray as xr

from . import __version__
from .cf import cf_dataset

NETCDF_ENGINE = "netcdf4"

#: a write that fails while its file system has less free space than this is reported as a
#: full disk (the NetCDF library says only "HDF error")
LOW_SPACE_BYTES = 1 << 20


class CorruptResultError(OSError):
    """An intermediate result that exists but cannot be read (truncated, corrupt)."""


def _free_bytes(directory: Path) -> int | None:
    try:
        st = os.statvfs(directory)
    except OSError:
        return None
    blocks = st.f_bfree if os.geteuid() == 0 else st.f_bavail  # root may use reserved blocks
    return blocks * st.f_frsize


def _disk_full_error(dest: Path, err: BaseException) -> OSError | None:
    """ENOSPC naming ``dest`` if the write of ``dest`` failed (``err``) on a full disk."""
    if isinstance(err, OSError) and err.errno == errno.ENOSPC:
        return None  # says so already
    free = _free_bytes(dest.parent)
    if free is None or free >= LOW_SPACE_BYTES:
        return None
    return OSError(errno.ENOSPC, f"No space left on device: writing {dest} failed with "
                   f"{free} bytes free on its file system ({type(err).__name__}: "
                   f"{str(err)[:200]}); free some space and rerun", str(dest))


#: environment variable naming the run that started a job (viscoimpact.pipeline.RUN_ENV)
RUN_ENV = "VISCOIMPACT_RUN"


def _start_time(pid: int) -> str | None:
    """The start time of process ``pid`` (clock ticks since boot, /proc/<pid>/stat field 22),
    None if there is no such process (or no /proc)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return stat.rsplit(")", 1)[1].split()[19]


def run_identity(pid: int) -> str:
    """``host:pid:start-time`` of process ``pid``: names a run even after its pid is reused."""
    import socket

    return f"{socket.gethostname()}:{pid}:{_start_time(pid)}"


class OrphanedJobError(RuntimeError):
    """A job whose run has ended (killed) must not move its output into place."""


def check_run_alive(dest: Path | None = None) -> None:
    """Raise OrphanedJobError if this process is a job of a run (``RUN_ENV`` set by the
    Snakefile) that is no longer alive on this host.  A run killed with SIGKILL leaves its
    jobs running; a later run may already have written newer results, which the orphan's
    stale output must not overwrite.  Jobs on another host (a cluster) are not checked."""
    import socket

    run = os.environ.get(RUN_ENV)
    if not run:
        return
    host, _, rest = run.partition(":")
    pid_text, _, start = rest.partition(":")
    if host != socket.gethostname() or not pid_text.isdigit():
        return
    if _start_time(int(pid_text)) != start:
        what = f" {dest}" if dest is not None else ""
        raise OrphanedJobError(
            f"the snakemake run that started this job (pid {pid_text}) has ended: not moving"
            f"{what} into place (a job of a killed run must not overwrite newer results)")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _tmp_owner(pid: int | None = None) -> str:
    """The owner tag of this process's temporary files: ``<host hash>-<pid>-<start time>``,
    so a later run can tell whether the writer of a temporary file is still alive."""
    import hashlib
    import socket

    pid = os.getpid() if pid is None else pid
    host = hashlib.sha256(socket.gethostname().encode()).hexdigest()[:8]
    return f"{host}-{pid}-{_start_time(pid)}"


_TMP_OWNER = re.compile(r"vi-([0-9a-f]{8})-([0-9]+)-([0-9]+|None)")


def _remove_dead_writers_tmp(dest: Path) -> None:
    """Remove the temporary files of ``dest`` whose writer process has ended (killed with
    SIGKILL: no cleanup ran), and only those: a temporary file of a live writer (another run,
    an orphaned job, a second ``viscoimpact invert`` into the same folder) is left alone.
    Those of another host (a shared file system) are kept; those without an owner tag (left
    by a version before the tags) are removed."""
    host = _tmp_owner().split("-", 1)[0]
    for stale in dest.parent.glob(f".{glob.escape(dest.name)}.*.tmp"):
        rest = stale.name[len(dest.name) + 2:]
        m = _TMP_OWNER.search(rest)
        if m is not None and m.start() != 0:
            continue  # the temporary file of another destination (dest.name + ".csv", ...)
        if m is not None and (m.group(1) != host or _start_time(int(m.group(2))) == m.group(3)):
            continue  # another host's, or its writer is alive
        with contextlib.suppress(FileNotFoundError):
            stale.unlink()


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, suffix: str = "") -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success move it onto ``path`` atomically.

    The parent directory is created if missing.  On any exception the temporary file is
    removed and ``path`` is left untouched.  ``suffix`` is appended to the temporary name
    (some writers pick the format from the extension).  The temporary name is unique and
    carries its writer's identity (host, pid, process start time): temporary files of
    ``path`` whose writer has died (SIGKILL) are removed first, those of a live writer never,
    so two processes may write the same path at once (the last ``os.replace`` wins; neither
    fails).  In a job of the workflow, the output is moved into place only while the run that
    started the job is alive (:func:`check_run_alive`) and while every file the job read
    through the guarded reader still has the bytes it read
    (:func:`viscoimpact.files.check_inputs_unchanged`).
    """
    dest = Path(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    _remove_dead_writers_tmp(dest)
    fd, tmp_name = tempfile.mkstemp(
        dir=dest.parent, prefix=f".{dest.name}.vi-{_tmp_owner()}.", suffix=suffix + ".tmp"
    )
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        # mkstemp makes the file 0600; give it the permissions a plain open() would have
        os.chmod(tmp, 0o666 & ~_umask())
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        check_run_alive(dest)
        if os.environ.get(RUN_ENV):
            from .files import check_inputs_unchanged

            check_inputs_unchanged()
        os.replace(tmp, dest)
    except BaseException as err:
        full = _disk_full_error(dest, err) if isinstance(err, Exception) else None
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        if full is not None:
            raise full from err
        raise


def write_netcdf(
    ds: xr.Dataset, path: str | os.PathLike, config: Mapping[str, Any] | None = None
) -> Path:
    """Write ``ds`` to NetCDF-4 at ``path`` atomically and reproducibly; return the path.

    Adds the global attributes ``package_version`` (:data:`viscoimpact.__version__`) and, if
    ``config`` is given, ``config``: the settings as a JSON string with sorted keys; follows
    the CF conventions (:mod:`viscoimpact.cf`).  ``ds`` itself is not modified.
    """
    out = ds.copy(deep=False)
    attrs = dict(ds.attrs)
    attrs["package_version"] = __version__
    if config is not None:
        attrs["config"] = json.dumps(config, sort_keys=True, allow_nan=False)
    out.attrs = attrs
    out, encoding = cf_dataset(out)  # CF-1.x: Conventions, units, no fill on coordinates
    dest = Path(path)
    with atomic_path(dest, suffix=".nc") as tmp:
        out.to_netcdf(tmp, mode="w", engine=NETCDF_ENGINE, format="NETCDF4", encoding=encoding)
    return dest


def read_netcdf(path: str | os.PathLike) -> xr.Dataset:
    """Read a NetCDF file fully into memory (the file is closed on return).

    A file that exists but cannot be read (truncated, overwritten, corrupt) raises
    :class:`CorruptResultError` naming it and saying how to rebuild it; a missing file raises
    FileNotFoundError as usual."""
    p = Path(path)
    try:
        with xr.open_dataset(p, engine=NETCDF_ENGINE) as ds:
            return ds.load()
    except FileNotFoundError:
        raise
    except (OSError, ValueError, RuntimeError, KeyError, IndexError) as err:
        if not p.is_file():
            raise
        raise CorruptResultError(
            errno.EIO,
            f"{p} is not a readable NetCDF file (truncated or corrupt: {str(err)[:200]}); "
            f"rebuild it: `snakemake --forcerun {p}` (or delete it and rerun snakemake)",
            str(p),
        ) from err


def write_csv(df: pd.DataFrame, path: str | os.PathLike) -> Path:
    """Write ``df`` as CSV (no index, ``\\n`` line ends) at ``path`` atomically; return the path."""
    dest = Path(path)
    with atomic_path(dest, suffix=".csv") as tmp:
        df.to_csv(tmp, index=False, lineterminator="\n")
    return dest


def _terminated(signum, frame):
    raise SystemExit(f"terminated by signal {signum} ({signal.Signals(signum).name})")


def _raise_on_sigterm():
    """Make SIGTERM raise SystemExit; return the previous handler (None outside the main
    thread, where Python cannot install one)."""
    try:
        return signal.signal(signal.SIGTERM, _terminated)
    except ValueError:
        return None


@contextlib.contextmanager
def script_log(path: str | os.PathLike, name: str = "viscoimpact") -> Iterator[logging.Logger]:
    """Send logging, warnings, stdout and stderr of a workflow script to the log file ``path``.

    Yields the logger ``name``; records at INFO and above from it and its children are kept,
    from other libraries only warnings and errors.
    An exception is written to the log with its traceback and re-raised, so the job fails and
    Snakemake shows it too.  SIGTERM (Snakemake's or the shell's) is turned into
    :class:`SystemExit` inside the block, so an interrupted writer still removes its temporary
    file (see :func:`atomic_path`) and the log says why the job stopped.
    """
    from .files import forget_reads

    forget_reads()  # the job's inputs, checked before each output moves in, are read from here
    dest = Path(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    with open(dest, "w", encoding="utf-8") as fh:
        handler = logging.StreamHandler(fh)
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
        root = logging.getLogger()
        ours = logging.getLogger(name)
        old_levels = root.level, ours.level
        root.addHandler(handler)
        # INFO from our loggers, only warnings from third-party ones (fontTools is chatty)
        root.setLevel(logging.WARNING)
        ours.setLevel(logging.INFO)
        logging.captureWarnings(True)
        old_term = _raise_on_sigterm()
        try:
            with contextlib.redirect_stdout(fh), contextlib.redirect_stderr(fh):
                try:
                    yield ours
                except BaseException:
                    fh.write(traceback.format_exc())
                    fh.flush()
                    raise
        finally:
            if old_term is not None:
                signal.signal(signal.SIGTERM, old_term)
            logging.captureWarnings(False)
            root.removeHandler(handler)
            root.setLevel(old_levels[0])
            ours.setLevel(old_levels[1])
            sys.stdout.flush()


def write_text(text: str, path: str | os.PathLike) -> Path:
    """Write ``text`` (UTF-8, ``\\n`` line ends) at ``path`` atomically; return the path."""
    dest = Path(path)
    with atomic_path(dest, suffix=dest.suffix) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="\n")
    return dest


T = TypeVar("T")


def _duration(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 60:
        return f"{seconds:.1f} s"
    minutes, sec = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{sec:02d}" if hours else f"{minutes}:{sec:02d}"


def progress(
    iterable: Iterable[T],
    log: logging.Logger | Callable[[str], Any],
    every: int | None = None,
    total: int | None = None,
    desc: str = "progress",
    interval: float = 60.0,
) -> Iterator[T]:
    """Yield the items of ``iterable`` and write progress lines to a rule's log as they go.

    A line ``desc: i/total (p %), elapsed ..., about ... left`` is written after every ``every``
    items (by default about 20 lines over the whole run), after the last one, and whenever
    ``interval`` seconds passed since the previous line, so that a long job's log shows how far
    it got.  ``log`` is the logger of :func:`script_log` (lines at INFO) or any callable taking
    a string.  ``total`` defaults to ``len(iterable)`` where it has one.  The time left is
    estimated from the items' own rate: the seconds a solver spends compiling on its first use
    (:func:`viscoimpact._numba_cache.compile_seconds`) are shown, ``elapsed ... (... compiling)``,
    and left out of the estimate.
    """
    if total is None and hasattr(iterable, "__len__"):
        total = len(iterable)  # type: ignore[arg-type]
    if every is None:
        every = max(1, -(-total // 20)) if total else 100
    if every < 1:
        raise ValueError(f"every must be >= 1; got {every}")
    write = log.info if isinstance(log, logging.Logger) else log
    return _progress(iter(iterable), write, every, total, desc, interval)


def _progress(items, write, every, total, desc, interval):
    from ._numba_cache import compile_seconds

    t0 = last = time.monotonic()
    c0 = compile_seconds()

    def line(i: int) -> str:
        elapsed = time.monotonic() - t0
        if not total:
            return f"{desc}: {i} done, elapsed {_duration(elapsed)}"
        # the rate of the items themselves: a solver compiling on first use (once a process,
        # seconds) is not a cost of the items still to come
        compiling = compile_seconds() - c0
        left = max(elapsed - compiling, 0.0) / i * max(total - i, 0)
        spent = f" ({_duration(compiling)} compiling)" if compiling >= 0.1 else ""
        return (f"{desc}: {i}/{total} ({100 * i / total:.0f} %), elapsed {_duration(elapsed)}"
                f"{spent}, about {_duration(left)} left")

    i, logged = 0, True
    for i, item in enumerate(items, start=1):
        yield item
        logged = i % every == 0 or i == total or time.monotonic() - last >= interval
        if logged:
            last = time.monotonic()
            write(line(i))
    if not logged:  # the iterable ended between two lines (or before its announced total)
        write(line(i))
