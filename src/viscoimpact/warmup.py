"""Compile every solver once (``viscoimpact compile``, run by ``make venv``), so that the first
call of a new process is fast and silent.

numba compiles a kernel on its first call and caches the machine code (:mod:`viscoimpact.
_numba_cache` says where); the impact solver also stores a native object of its kernel
(:mod:`viscoimpact.model.native`).  :func:`compile_all` makes each of them exist, by one small
call of each solver; where the cache already holds a kernel this only loads it.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np


def _impact_native() -> str:
    from .model import native

    kern = native.kernel()
    st = native.status()
    return f"{st['reason']}" if kern is not None else f"not available: {st['reason']}"


def _impact_numba() -> str:
    from numba import get_num_threads

    from .model import MAX_STEPS, ORDER, trajectory
    from .model.kernels import _solve_batch

    g1, g2 = np.ones(2), np.array([0.1, 1.0])
    out = [np.empty(2) for _ in range(4)]
    _solve_batch(g1, g2, 1e-15, ORDER, MAX_STEPS, *out, np.zeros(2, np.int64),
                 np.zeros(2, np.int64), get_num_threads())
    trajectory(1.0, 0.1, nodes=2)
    return "the lanes (numba's fallback of the native kernel) and trajectory"


def _kelvin_voigt() -> str:
    from .kelvin_voigt import solve_kelvin_voigt

    solve_kelvin_voigt(1.0, 0.1)
    return "both ends (force, contact)"


def _hereditary() -> str:
    from .hereditary import Prony
    from .hereditary_fast import solve_hereditary_fast, solve_hereditary_fast_batch

    prony = Prony(1e6, [1e6], [1e-3])
    solve_hereditary_fast(prony, 0.03, 0.01, 0.3, 0.5)
    solve_hereditary_fast_batch(prony, [0.03], [0.01], [0.3], 0.5)
    return "one impact and the batch"


def _sensitivities() -> str:
    from .hereditary import Prony
    from .hereditary_sens import hereditary_sensitivities

    hereditary_sensitivities(Prony(1e6, [1e6], [1e-3]), [0.03], [0.01], [0.3], 0.5)
    return "the tangent of one impact"


def _universal() -> str:
    from .universal import k_of_s

    k_of_s(0.1)
    return "the interpolant"


#: what :func:`compile_all` builds, in order: name -> a small call of it
STEPS: dict[str, Callable[[], str]] = {
    "impact solver, native kernel": _impact_native,
    "impact solver, numba kernels": _impact_numba,
    "Kelvin-Voigt solver": _kelvin_voigt,
    "full hereditary solver": _hereditary,
    "hereditary sensitivities": _sensitivities,
    "universal curve": _universal,
}


def compile_all(report: Callable[[str], object] = print) -> dict[str, float]:
    """Compile (or load from the cache) every solver of the package; ``report`` gets one line
    per solver with its time.  Returns the seconds per solver."""
    times = {}
    for name, step in STEPS.items():
        t0 = time.perf_counter()
        what = step()
        times[name] = time.perf_counter() - t0
        report(f"{name}: {times[name]:.1f} s ({what})")
    return times
