"""The guarded reader of every file a user names, and the checks of the folders a run writes.

One reader, :func:`read_guarded`, for every input file a config or a command names (the
measurement CSVs, ``materials.data_file``, ``materials.ed_table``,
``replication.paper_numbers``, ...): a regular file only (a FIFO, a device such as
``/dev/zero``, a directory or a kernel pseudo-file such as ``/proc/self/environ`` is called
what it is and not read), at most a bounded size, read once.  Errors name the file, never
quote more than :data:`EXCERPT` characters of it (:func:`excerpt`), and a file that is not of
the expected format is not echoed at all.

:func:`shipped_path` resolves ``viscoimpact:NAME`` inside the package's data folder only
(``viscoimpact:../../../etc/passwd`` is refused without reading it); :func:`check_output_dir`
refuses an output folder that is empty, ``/`` or a system folder.  No heavy imports: the
command line's option types and the Snakefile use this module at start.
"""

from __future__ import annotations

import hashlib
import os
import stat
from pathlib import Path

#: the longest excerpt of a file's content that an error message quotes
EXCERPT = 40

#: default size limit of a file read by :func:`read_guarded` (a config's data files are a few
#: KB; the measurement reader passes its own, larger limit)
MAX_BYTES = 4 * 2**20

#: prefix of a data-file setting naming a file shipped in the package's data folder
SHIPPED = "viscoimpact:"

_FILE_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
               (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
               (stat.S_ISSOCK, "a socket"))
#: kernel pseudo-file systems: regular-looking files there (/proc/self/environ) are not data
PSEUDO_FS = ("/proc", "/sys", "/dev")

#: folders an output folder must not be nor lie inside (system folders)
SYSTEM_TREES = ("/proc", "/sys", "/dev", "/etc", "/usr", "/bin", "/sbin", "/lib", "/lib32",
                "/lib64", "/libx32", "/boot", "/run")
#: folders an output folder must not be (writing straight into them), though below them is fine
SYSTEM_ROOTS = ("/", "/home", "/var", "/opt", "/srv", "/mnt", "/media", "/root")


class GuardedFileError(ValueError):
    """A file named by the user that is missing, not a regular file, too large or not
    readable; the message names the file (and never quotes its content)."""


def excerpt(text: str, limit: int = EXCERPT) -> str:
    """``repr`` of ``text`` cut to about ``limit`` characters: what an error may quote of a
    file (a file's content, say /proc/self/environ, must not be echoed into logs)."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} chars)"


def _inside(real: str, trees: tuple[str, ...]) -> str | None:
    return next((d for d in trees if real == d or real.startswith(d.rstrip("/") + "/")), None)


def file_kind(path: str | os.PathLike) -> str | None:
    """None for a regular file outside the kernel's pseudo-file systems, else what it is
    (``'no such file'``, ``'a FIFO (named pipe)'``, ``'a kernel pseudo-file (/proc/...)'``)."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return "no such file"
    except OSError as err:
        return f"cannot read it: {err.strerror}"
    if not stat.S_ISREG(st.st_mode):
        kind = next((k for test, k in _FILE_KINDS if test(st.st_mode)), "not a regular file")
        return f"{kind}, not a regular file"
    real = os.path.realpath(path)
    if _inside(real, PSEUDO_FS):
        return f"a kernel pseudo-file ({real}), not a data file"
    return None


def read_guarded(path: str | os.PathLike, what: str = "data file",
                 max_bytes: int = MAX_BYTES,
                 error: type[Exception] = GuardedFileError) -> bytes:
    """The bytes of the file ``path`` after checking that it is a regular file (not a
    directory, FIFO, device or kernel pseudo-file) of at most ``max_bytes``; ``error`` (a
    ValueError subclass taking one message) naming the file and ``what`` it should be
    otherwise.  Reads at most ``max_bytes + 1`` bytes, so a file growing meanwhile is caught."""
    p = Path(path)
    kind = file_kind(p)
    if kind is not None:
        hint = f": give a {what}" if "regular" in kind else ""
        raise error(f"{p}: {kind}{hint}")
    size = os.stat(p).st_size
    if size > max_bytes:
        raise error(f"{p}: {size} bytes, above the limit of {max_bytes} bytes for a {what}")
    try:
        with open(p, "rb") as fh:
            data = fh.read(max_bytes + 1)
    except OSError as err:
        raise error(f"{p}: cannot read it: {err.strerror}") from None
    if len(data) > max_bytes:
        raise error(f"{p}: above the limit of {max_bytes} bytes for a {what}")
    _READS[str(p)] = hashlib.sha256(data).hexdigest()
    return data


#: SHA-256 of the bytes of every file :func:`read_guarded` read in this process, by path:
#: what :func:`check_inputs_unchanged` compares the files with before an output moves in
_READS: dict[str, str] = {}


def forget_reads() -> None:
    """Start a new record of the files read (:func:`viscoimpact.io.script_log` does, at the
    start of each job's script)."""
    _READS.clear()


class InputChangedError(OSError):
    """A file that was rewritten while a job read it: its output would count as up to date."""


def check_inputs_unchanged() -> None:
    """Raise InputChangedError if a file read by :func:`read_guarded` in this process no
    longer has the bytes that were read (rewritten, or removed, meanwhile).  Called by
    :func:`viscoimpact.io.atomic_path` in every job of the workflow after the output is
    written and before it moves into place, so that a result computed from a file rewritten
    during the job is never left as up to date (the rewrite may be older than the output)."""
    for path, digest in list(_READS.items()):
        h = hashlib.sha256()
        try:
            with open(path, "rb") as fh:
                for block in iter(lambda fh=fh: fh.read(1 << 20), b""):
                    h.update(block)
        except OSError:
            now = "it is gone"
        else:
            if h.hexdigest() == digest:
                continue
            now = f"SHA-256 {h.hexdigest()[:12]}... now"
        raise InputChangedError(
            f"{path} changed while this job read it (SHA-256 {digest[:12]}... read, {now}): "
            "the result is not moved into place; rerun")


def read_guarded_text(path: str | os.PathLike, what: str = "data file",
                      max_bytes: int = MAX_BYTES,
                      error: type[Exception] = GuardedFileError) -> str:
    """:func:`read_guarded`, decoded as UTF-8; a file that is not UTF-8 text is named, with
    the position of its first bad byte and nothing of its content."""
    data = read_guarded(path, what, max_bytes, error)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise error(f"{path}:{line}: not UTF-8 text (byte {err.start}): not a {what}") from None


def shipped_path(data_dir: str | os.PathLike, name: str) -> Path:
    """The file ``name`` (``/``-separated, relative) inside the package's data folder
    ``data_dir``: a ``viscoimpact:NAME`` setting.  A name that leaves the folder (``..``, an
    absolute path, a symbolic link pointing out of it) is refused with GuardedFileError,
    before anything is read."""
    root = Path(data_dir)
    parts = [p for p in str(name).split("/") if p not in ("", ".")]
    if str(name).startswith("/") or ".." in parts or "\\" in str(name):
        raise GuardedFileError(
            f"{SHIPPED}{name}: names a file outside the package's data folder {root}: "
            f"{SHIPPED}NAME takes the name of a shipped file (no '..', no absolute path)")
    full = root.joinpath(*parts)
    real_root = os.path.realpath(root)
    real = os.path.realpath(full)
    if real != real_root and not real.startswith(real_root.rstrip("/") + "/"):
        raise GuardedFileError(
            f"{SHIPPED}{name}: resolves outside the package's data folder {root} (a symbolic "
            "link?): not a shipped data file")
    return full


def check_output_dir(path: str | os.PathLike) -> Path:
    """``path`` as a Path if a run may write its results there; ValueError otherwise: empty,
    ``/``, a system folder (:data:`SYSTEM_TREES`: /etc, /usr, /proc, ... and below; or one of
    :data:`SYSTEM_ROOTS` itself), or an existing path that is not a directory."""
    text = os.fspath(path)
    if not str(text).strip():
        raise ValueError("is empty: give the folder to write the results into (. for the "
                         "working directory)")
    p = Path(text)
    real = os.path.realpath(p)
    tree = _inside(real, SYSTEM_TREES)
    if tree is not None or real in SYSTEM_ROOTS:
        what = (f"is inside the system folder {tree}" if tree and real != tree
                else "is a system folder")
        raise ValueError(f"{str(p)!r} {what}: results are not written there; give a folder "
                         "of your own")
    if p.exists() and not p.is_dir():
        raise ValueError(f"not a directory: {str(p)!r}")
    return p


def load_yaml_guarded(path: str | os.PathLike, what: str = "YAML file",
                      max_bytes: int = MAX_BYTES,
                      error: type[Exception] = GuardedFileError):
    """A YAML data file (plain values, ``yaml.safe_load``) read by :func:`read_guarded_text`;
    a file that is not YAML is named with the line and column of the problem and YAML's
    one-line reason, never with a snippet of the file (``str`` of a YAML error quotes it)."""
    import yaml

    text = read_guarded_text(path, what, max_bytes, error)
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None) or getattr(err, "context_mark", None)
        where = f":{mark.line + 1}:{mark.column + 1}" if mark is not None else ""
        reason = getattr(err, "problem", None) or type(err).__name__
        if isinstance(err, yaml.reader.ReaderError):
            where, reason = f" (byte {err.position})", "a character YAML does not allow"
        raise error(f"{path}{where}: not valid YAML ({excerpt(str(reason), 60)}): not a "
                    f"{what}") from None
