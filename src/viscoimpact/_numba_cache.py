"""Where numba caches the compiled solvers, decided before numba is imported.

numba caches ``@njit(cache=True)`` functions beside their source (``__pycache__``) or in the
user-wide cache (``$XDG_CACHE_HOME/numba``, ``~/.cache/numba``); when neither is writable (a
read-only installed package and a read-only HOME) its first compile raises ``RuntimeError:
cannot cache function ...: no locator available``.  :func:`configure` then points
``NUMBA_CACHE_DIR`` at a private directory under the temporary directory, with a warning, so
the solvers run (and cache for this machine's later processes).  An explicit
``NUMBA_CACHE_DIR`` is left alone, with a warning saying the cost if it is not writable.
"""

from __future__ import annotations

import os
import sys
import tempfile
import warnings
from pathlib import Path

#: what a process pays to compile the solvers when nothing is cached (measured: issue 25)
COMPILE_COST = "3 s"


def _can_write(directory: Path) -> bool:
    """numba's own test (caching._CacheLocator.ensure_cache_path): create it, write a file."""
    try:
        os.makedirs(directory, exist_ok=True)
        tempfile.TemporaryFile(dir=directory).close()
    except OSError:
        return False
    return True


def _user_cache() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "numba"


def kernel_fingerprint(root: Path | None = None) -> str:
    """sha256 of the sources of every module that defines numba kernels (:data:`PARTS`) and
    of numba's version: what the compiled caches beside the sources were built from."""
    import hashlib

    root = root or Path(__file__).resolve().parent
    h = hashlib.sha256()
    for module in sorted(PARTS):
        path = root.joinpath(*module.split(".")[1:]).with_suffix(".py")
        h.update(module.encode() + b"\0" + (path.read_bytes() if path.exists() else b""))
    try:
        from importlib.metadata import version

        h.update(version("numba").encode())
    except Exception:  # noqa: BLE001 (no metadata: the sources alone)
        pass
    return h.hexdigest()


def drop_stale(root: Path | None = None) -> bool:
    """Delete the package's numba caches beside its sources (``__pycache__/*.nbi, *.nbc``)
    when they were built from other sources than these: numba keys a function's cache on its
    own file only, so a kernel whose callee in another file changed would load stale machine
    code.  The fingerprint (:func:`kernel_fingerprint`) is kept in ``__pycache__/
    kernels.sha256``.  Returns True if caches were dropped."""
    root = root or Path(__file__).resolve().parent
    stamp = root / "__pycache__" / "kernels.sha256"
    now = kernel_fingerprint(root)
    try:
        if stamp.read_text() == now:
            return False
    except OSError:
        pass
    dropped = False
    for folder in (root / "__pycache__", root / "model" / "__pycache__"):
        for f in [*folder.glob("*.nbi"), *folder.glob("*.nbc")]:
            try:
                f.unlink()
                dropped = True
            except OSError:
                pass
    try:
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(now)
    except OSError:
        pass
    return dropped


def configure() -> str | None:
    """Set NUMBA_CACHE_DIR to a writable temporary directory if numba has no writable cache
    location of its own; return the directory set (None if nothing was changed).  Caches
    beside the sources built from other sources are dropped first (:func:`drop_stale`)."""
    given = os.environ.get("NUMBA_CACHE_DIR")
    if not given and _can_write(Path(__file__).resolve().parent / "__pycache__"):
        drop_stale()
    if given:
        if not _can_write(Path(given)):
            warnings.warn(
                f"viscoimpact: NUMBA_CACHE_DIR={given} is not writable: numba cannot cache the "
                f"compiled solvers, so every process compiles them again (about {COMPILE_COST}"
                " instead of 0.2 s to the first result); make it writable or unset it",
                RuntimeWarning, stacklevel=2)
        return None
    if _can_write(Path(__file__).resolve().parent / "__pycache__") or _can_write(_user_cache()):
        return None
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    chosen = Path(tempfile.gettempdir()) / f"viscoimpact-numba-{uid}"
    if not _can_write(chosen):
        try:
            chosen = Path(tempfile.mkdtemp(prefix="viscoimpact-numba-"))
        except OSError:
            warnings.warn("viscoimpact: no writable directory for numba's cache (package, "
                          f"{_user_cache()}, {tempfile.gettempdir()}): set NUMBA_CACHE_DIR",
                          RuntimeWarning, stacklevel=2)
            return None
    os.environ["NUMBA_CACHE_DIR"] = str(chosen)
    if "numba" in sys.modules:  # numba read its config already
        sys.modules["numba"].core.config.CACHE_DIR = str(chosen)
    warnings.warn(
        f"viscoimpact: neither the package directory nor {_user_cache()} is writable: numba "
        f"caches the compiled solvers in {chosen} (set NUMBA_CACHE_DIR to choose)",
        RuntimeWarning, stacklevel=2,
    )
    return str(chosen)


def native_dirs() -> list[Path]:
    """Where :mod:`viscoimpact.model.native` looks for its object code, first choice first:
    beside numba's cache (``$NUMBA_CACHE_DIR/viscoimpact`` when set, else the package's
    ``model/__pycache__``, then ``~/.cache/viscoimpact``)."""
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        return [Path(env) / "viscoimpact"]
    return [Path(__file__).resolve().parent / "model" / "__pycache__",
            _user_cache().parent / "viscoimpact"]


def writable_native_dir() -> Path | None:
    """The first of :func:`native_dirs` that can be written (None if none can)."""
    return next((d for d in native_dirs() if _can_write(d)), None)


# --- the first call speaks (issue 24): a notice when a solver compiles ----------------------

#: what compiles, by the module of the numba function, and its cold-cache compile time in
#: seconds: measured by `viscoimpact compile` on the 2-core development machine while other
#: jobs shared it (1-minute load 10-13), so upper estimates; an idle machine takes 1/3-1/2
PARTS = {
    "viscoimpact.model.native": ("the impact solver's native kernel (Eqs. 8-9)", 15.0),
    "viscoimpact.model.kernels": ("the impact solver's numba kernels (Eqs. 8-9)", 20.0),
    "viscoimpact.simd": ("the impact solver's numba kernels (Eqs. 8-9)", 20.0),
    "viscoimpact.kelvin_voigt": ("the Kelvin-Voigt solver", 20.0),
    "viscoimpact.hereditary_fast": ("the full hereditary solver (Eqs. 1-6)", 50.0),
    "viscoimpact.hereditary_kernels": ("the full hereditary solver (Eqs. 1-6)", 50.0),
    "viscoimpact.hereditary_stages": ("the full hereditary solver (Eqs. 1-6)", 50.0),
    "viscoimpact.hereditary_sens": ("the full hereditary solver (Eqs. 1-6)", 50.0),
    "viscoimpact.hereditary_tangent": ("the full hereditary solver (Eqs. 1-6)", 50.0),
    "viscoimpact.prony_reduce": ("the full hereditary solver (Eqs. 1-6)", 50.0),
}

_said: set[str] = set()
_compile = {"seconds": 0.0, "depth": 0, "t0": 0.0}


def notice(module: str) -> None:
    """Say once per process on stderr (a workflow job's log) that ``module``'s part compiles
    now, with its expected time (nothing while an outer compilation is running: the kernels it
    pulls in are part of it)."""
    part = PARTS.get(module)
    if part is None or _compile["depth"] or part[0] in _said:
        return
    _said.add(part[0])
    sys.stderr.write(f"viscoimpact: compiling {part[0]} for this machine, once: up to "
                     f"~{part[1]:.0f} s (`viscoimpact compile` builds every solver ahead)\n")
    sys.stderr.flush()


def compile_seconds() -> float:
    """Seconds this process has spent compiling solvers so far (numba's compilations of the
    package's kernels and the native object's build): what a progress estimate leaves out."""
    import time

    extra = time.perf_counter() - _compile["t0"] if _compile["depth"] else 0.0
    return _compile["seconds"] + extra


class _Timing:
    """Count the time of an outermost compilation (numba nests them)."""

    @staticmethod
    def start() -> None:
        import time

        if _compile["depth"] == 0:
            _compile["t0"] = time.perf_counter()
        _compile["depth"] += 1

    @staticmethod
    def end() -> None:
        import time

        _compile["depth"] -= 1
        if _compile["depth"] == 0:
            _compile["seconds"] += time.perf_counter() - _compile["t0"]


_listening: list = []


def listen() -> None:
    """Announce (:func:`notice`) and time numba's compilations of the package's kernels: a
    listener on numba's ``numba:compile`` event, which fires on a cache miss only.  Called by
    each module that defines numba kernels, after importing numba; idempotent."""
    if _listening:
        return
    from numba.core import event

    class Listener(event.Listener):
        def on_start(self, ev):
            disp = (ev.data or {}).get("dispatcher")
            notice(getattr(getattr(disp, "py_func", None), "__module__", ""))
            _Timing.start()

        def on_end(self, ev):
            _Timing.end()

    listener = Listener()
    event.register("numba:compile", listener)
    _listening.append(listener)
