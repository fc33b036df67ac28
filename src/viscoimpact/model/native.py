"""The SIMD kernel of :func:`~viscoimpact.model.solve_impact` as native code loaded without numba.

Before its first solve a process that imports numba pays ~1.4 s (numba itself, its typing
registries, and scipy.linalg, which numba imports for BLAS), against ~7 ms for 1000 solves.
``kernels._lanes_ws`` allocates nothing, so compiled as a numba ``cfunc`` its machine code
needs no numba runtime.  It is compiled once per machine (by numba, in the first process that
solves), its object code is stored beside numba's cache, and later processes load the object
with llvmlite's MCJIT (~0.1 s, no numba import) and call it through ctypes, which releases the
GIL, so the chunks of a batch run on threads as numba's ``prange`` runs them.

The object is keyed by the sources of the solver, numba's and llvmlite's versions, the Python
build, numba's code-generation settings and the host CPU with its features; a missing, stale
or unreadable object is rebuilt, and where that fails :func:`solve_impact` uses numba's
kernel, which gives the same results bit for bit (the same LLVM code; tests check it).
``VISCOIMPACT_NATIVE=0`` turns this off; :func:`status` says which kernel serves and why.

The cfunc keeps references to numba's runtime (exception reporting, reference counting) on
error paths that a kernel with no allocation and numpy's error model does not take; they are
linked to stubs that do nothing, and a call that leaves any point unfinished (status still -1)
is redone by numba's kernel.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from .. import _numba_cache
from .constants import _CHUNK, _SMALL_BATCH, LANE_FLOATS, LANE_INTS, NL, NL_SMALL

#: settings of numba that change the code it generates (part of the object's key)
_CODEGEN_ENV = ("NUMBA_OPT", "NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "NUMBA_LOOP_VECTORIZE",
                "NUMBA_SLP_VECTORIZE", "NUMBA_ENABLE_AVX", "NUMBA_BOUNDSCHECK", "NUMBA_FASTMATH")
_PREFIX = "solve_impact-"
_PKG = Path(__file__).resolve().parents[1]
_SOURCES = ("model/constants.py", "model/kernels.py", "model/native.py", "simd.py")

_lock = threading.Lock()
_state: dict = {"kernel": None, "reason": "not loaded yet", "path": None, "seconds": None,
                "built": False, "decided": False}
_pool = None


def status() -> dict:
    """Which kernel :func:`solve_impact` uses: ``kernel`` ("native" or "numba"), ``reason``,
    ``path`` of the object, ``seconds`` to load (and build) it, ``built`` (in this process)."""
    out = {k: v for k, v in _state.items() if k != "decided"}
    out["kernel"] = "native" if _state["kernel"] is not None else (
        "numba" if _state["decided"] else None)
    return out


def _numba_version_file() -> bytes:
    from importlib.util import find_spec

    spec = find_spec("numba")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("numba is not installed")
    return (Path(spec.submodule_search_locations[0]) / "_version.py").read_bytes()


def _key(llvm) -> str:
    """Hash of everything the object code depends on."""
    import platform

    import llvmlite

    h = hashlib.sha256()
    for rel in _SOURCES:
        h.update((_PKG / rel).read_bytes())
    h.update(_numba_version_file())
    parts = [llvmlite.__version__, sys.version, platform.machine(), llvm.get_host_cpu_name(),
             llvm.get_host_cpu_features().flatten(),
             *(f"{k}={os.environ.get(k, '')}" for k in _CODEGEN_ENV)]
    h.update("\n".join(parts).encode())
    return h.hexdigest()[:24]


def _stubs(ir_text: str) -> str:
    """Definitions that do nothing for the numba runtime functions the module declares."""
    out = []
    for ret, name, args in re.findall(r"^declare (\S+) @((?:numba|NRT)_\w+)\((.*?)\)",
                                      ir_text, flags=re.M):
        body = {"void": "ret void", "ptr": "ret ptr null", "i32": "ret i32 0",
                "i64": "ret i64 0"}.get(ret)
        if body is None:
            raise RuntimeError(f"no stub for {ret} @{name}")
        out.append(f"define {ret} @{name}({args}) {{\n  {body}\n}}")
    return "\n".join(out)


def _build() -> tuple[str, bytes]:
    """Compile the cfunc with numba (lane count NL or NL_SMALL chosen by its last argument);
    its symbol and object code."""
    import llvmlite.binding as llvm
    from numba import carray, cfunc, literally, njit, types

    from .kernels import _lanes_ws

    f64p, i64p, i64 = types.CPointer(types.float64), types.CPointer(types.int64), types.int64
    sig = types.void(f64p, f64p, i64, types.float64, i64, i64, f64p, f64p, f64p, f64p, i64p,
                     i64p, f64p, f64p, f64p, f64p, f64p, f64p, f64p, f64p, i64p, i64)
    big, small = NL, NL_SMALL

    @njit(error_model="numpy")
    def lanes(g1, g2, m, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, P, U, T,
              A, W, S, V, lf, li, nl):
        literally(nl)
        _lanes_ws(carray(g1, (m,)), carray(g2, (m,)), eps, n, max_steps, carray(tau_m, (m,)),
                  carray(y_m, (m,)), carray(tau_i, (m,)), carray(u_end, (m,)),
                  carray(steps, (m,)), carray(status, (m,)), nl, carray(P, (n + 1, nl)),
                  carray(U, (n + 1, nl)), carray(T, (n + 1, nl)), carray(A, (n + 1, nl)),
                  carray(W, (n + 1, nl)), carray(S, (6, nl)), carray(V, (4, nl)),
                  carray(lf, (LANE_FLOATS * nl,)), carray(li, (LANE_INTS * nl,)),
                  carray(V, (0,)), carray(V, (0,)), carray(V, (0, 6)))  # no trajectory

    def run(g1, g2, m, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, P, U, T,
            A, W, S, V, lf, li, nl):
        # the lane count must be a compile-time literal: one call per count
        if nl == big:
            lanes(g1, g2, m, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, P, U,
                  T, A, W, S, V, lf, li, big)
        else:
            lanes(g1, g2, m, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, P, U,
                  T, A, W, S, V, lf, li, small)

    cf = cfunc(sig, error_model="numpy")(run)
    lib = cf._library
    mod = llvm.parse_assembly(str(lib._final_module))
    stubs = _stubs(str(mod))
    if stubs:
        mod.link_in(llvm.parse_assembly(stubs))
    mod.verify()
    return cf.native_name, lib._codegen._tm.emit_object(mod)


def _write(path: Path, header: dict, obj: bytes) -> None:
    """Header line (JSON, with the object's size and sha256) and object code, written whole
    or not at all."""
    header = {**header, "size": len(obj), "sha256": hashlib.sha256(obj).hexdigest()}
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(json.dumps(header).encode() + b"\n" + obj)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _read(path: Path, key: str) -> tuple[dict, bytes]:
    blob = path.read_bytes()
    head, sep, obj = blob.partition(b"\n")
    header = json.loads(head)
    if not sep or header.get("key") != key or len(obj) != header.get("size"):
        raise ValueError(f"{path}: not the object of this build (stale or truncated)")
    # LLVM does not check an object it loads: a damaged one would crash the process
    if hashlib.sha256(obj).hexdigest() != header.get("sha256"):
        raise ValueError(f"{path}: damaged (checksum)")
    return header, obj


class Kernel:
    """The loaded object: the lane kernel as a ctypes function, and the engine that owns it."""

    def __init__(self, llvm, symbol: str, obj: bytes):
        import ctypes

        target = llvm.Target.from_default_triple()
        tm = target.create_target_machine(cpu=llvm.get_host_cpu_name(),
                                          features=llvm.get_host_cpu_features().flatten(),
                                          codemodel="jitdefault")
        self._engine = llvm.create_mcjit_compiler(llvm.parse_assembly(""), tm)
        self._engine.add_object_file(llvm.ObjectFileRef.from_data(obj))
        self._engine.finalize_object()
        P, i64 = ctypes.c_void_p, ctypes.c_int64
        proto = ctypes.CFUNCTYPE(None, P, P, i64, ctypes.c_double, i64, i64, *[P] * 15, i64)
        addr = self._engine.get_function_address(symbol)
        if not addr:
            raise RuntimeError(f"symbol {symbol} not in the object")
        self.fn = proto(addr)

    def _chunk(self, a, b, g1, g2, eps, n, max_steps, outs, steps, status):
        nl = NL_SMALL if b - a < _SMALL_BATCH else NL
        r = (n + 1) * nl
        fw = np.empty(5 * r + (10 + LANE_FLOATS) * nl)
        li = np.empty(LANE_INTS * nl, np.int64)
        w = fw.ctypes.data
        work = [w + 8 * o for o in (0, r, 2 * r, 3 * r, 4 * r, 5 * r, 5 * r + 6 * nl,
                                    5 * r + 10 * nl)]
        self.fn(g1.ctypes.data + 8 * a, g2.ctypes.data + 8 * a, b - a, eps, n, max_steps,
                *(o.ctypes.data + 8 * a for o in outs), steps.ctypes.data + 8 * a,
                status.ctypes.data + 8 * a, *work, li.ctypes.data, nl)

    def solve(self, g1, g2, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps,
              status) -> bool:
        """As ``kernels._solve_batch``, in the same chunks; False if some point did not finish
        (then the caller solves again with numba)."""
        arrays = (g1, g2, tau_m, y_m, tau_i, u_end, steps, status)
        for x in arrays:
            if not (x.flags.c_contiguous and x.dtype.itemsize == 8 and x.size == g1.size):
                raise ValueError("native kernel: arrays must be contiguous, 8-byte, one size")
        m = g1.size
        threads = _threads()
        chunk = max(_CHUNK, -(-m // threads))
        jobs = [(a, min(m, a + chunk)) for a in range(0, m, chunk)]
        status[:] = -1
        outs = (tau_m, y_m, tau_i, u_end)
        args = (g1, g2, float(eps), int(n), int(max_steps), outs, steps, status)
        if len(jobs) == 1:
            self._chunk(*jobs[0], *args)
        else:
            list(_executor(threads).map(lambda j: self._chunk(*j, *args), jobs))
        return not np.any(status == -1)


def _threads() -> int:
    """numba's thread count where numba is loaded, else what it would choose."""
    nb = sys.modules.get("numba")
    if nb is not None and hasattr(nb, "get_num_threads"):
        return nb.get_num_threads()
    env = os.environ.get("NUMBA_NUM_THREADS")
    if env and env.isdigit() and int(env) > 0:
        return int(env)
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _executor(threads: int):
    global _pool
    if _pool is None or _pool._max_workers != threads:
        from concurrent.futures import ThreadPoolExecutor

        if _pool is not None:
            _pool.shutdown(wait=False)
        _pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="viscoimpact")
    return _pool


def _forget_pool() -> None:  # a forked child has the pool object but not its threads
    global _pool
    _pool = None


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pool)


def _decide() -> None:
    if os.environ.get("VISCOIMPACT_NATIVE", "1").strip() in ("0", "no", "false", "off"):
        _state["reason"] = "turned off by VISCOIMPACT_NATIVE"
        return
    import llvmlite.binding as llvm

    llvm.initialize_native_target()
    llvm.initialize_native_asmprinter()
    key = _key(llvm)
    name = f"{_PREFIX}{key}.bin"
    for d in _numba_cache.native_dirs():
        path = d / name
        if path.is_file():
            try:
                header, obj = _read(path, key)
                _state["kernel"] = Kernel(llvm, header["symbol"], obj)
                _state.update(path=str(path), reason="loaded")
                return
            except Exception as err:  # corrupt or stale: build it again below
                _state["reason"] = f"{path} unusable ({err}); rebuilt"
        else:
            _state["reason"] = "no object yet; built"
    _numba_cache.notice(__name__)
    _numba_cache._Timing.start()
    try:
        symbol, obj = _build()
    finally:
        _numba_cache._Timing.end()
    kern = Kernel(llvm, symbol, obj)
    d = _numba_cache.writable_native_dir()
    if d is not None:
        path = d / name
        _write(path, {"key": key, "symbol": symbol}, obj)
        _state["path"] = str(path)
    else:
        _state["reason"] += " (no writable directory: not stored)"
    _state.update(kernel=kern, built=True)


def kernel() -> Kernel | None:
    """The native kernel, loaded (or built) on first use; None where it cannot serve."""
    if not _state["decided"]:
        with _lock:
            if not _state["decided"]:
                t0 = time.perf_counter()
                try:
                    _decide()
                except Exception as err:
                    _state.update(kernel=None, reason=f"numba's kernel serves: {err!r}")
                _state["seconds"] = time.perf_counter() - t0
                _state["decided"] = True
    return _state["kernel"]
