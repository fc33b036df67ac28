"""Sensitivities of the full hereditary model (issue 23): dK/dG_k and dt_i/dG_k for every Prony
weight and for g_inf, by forward differences of the fast solver
(:mod:`viscoimpact.hereditary_fast`) in one compiled loop (the scales and l_k shared by the
modes + 2 solves of each impact): ~1e-3 relative at rtol 1e-6 against central differences at
rtol 1e-11 and of the Radau reference.  A tangent propagated with the solution would cost
~2-3 solves instead of modes + 2; not done (the stage-2 history terms make it long).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from . import _numba_cache
from .hereditary import Prony
from .hereditary_kernels import _A, _C, _E, _LB, _LC, _OK, _P, _check_common, _status_error
from .hereditary_stages import _solve_many, _solve_one
from .scales import scales as _scales

_numba_cache.listen()  # a notice on stderr when these kernels compile

#: forward-difference step of the sensitivities, in units of G_inf (weights) or relative (G_inf)
SENS_STEP = 1e-3


@njit(cache=True, error_model="numpy")
def _solve_sens(g, lk_unit, t0, tol, eps, C, A, E, LC, LB, P, out):
    """Impact i (l_k = lk_unit / t0[i]) with the weights g and with g_p + eps for every mode
    p: out[i, 0] the base solution, out[i, 1 + p] the one with mode p raised (one loop, the
    scales and l_k shared by all the n + 1 solves)."""
    n = g.size
    row = np.zeros(8)
    gp = g.copy()
    for i in range(t0.size):
        lk = lk_unit / t0[i]
        _solve_one(g, lk, tol, C, A, E, LC, LB, P, row)
        out[i, 0, :] = row
        for p in range(n):
            gp[p] = g[p] + eps
            _solve_one(gp, lk, tol, C, A, E, LC, LB, P, row)
            gp[p] = g[p]
            out[i, 1 + p, :] = row


@dataclass(frozen=True)
class HereditarySensitivity:
    """K, t_i (s) of many impacts and their derivatives with respect to every Prony weight
    ``G_k`` (``dK_dG`` 1/Pa, ``dt_dG`` s/Pa, shape (impacts, modes)) and to ``g_inf``
    (``dK_dginf`` 1/Pa, ``dt_dginf`` s/Pa, shape (impacts,)); ``step``: the difference step."""

    K: np.ndarray
    t_i: np.ndarray
    dK_dG: np.ndarray
    dt_dG: np.ndarray
    dK_dginf: np.ndarray
    dt_dginf: np.ndarray
    step: float


def hereditary_sensitivities(prony: Prony, M, R, U0, nu: float, rtol: float = 1e-6,
                             step: float = SENS_STEP) -> HereditarySensitivity:
    """Sensitivities of K and t_i of the full hereditary model to every Prony weight.

    Forward differences of :func:`solve_hereditary_fast` in one compiled loop: each weight
    ``G_k`` is raised by ``step * g_inf`` (Pa; weights may be 0, so the step is absolute) and
    ``g_inf`` by the factor ``1 + step``.  ``M`` (kg), ``R`` (m), ``U0`` (m/s): 1-d arrays (or
    scalars) broadcast together.  The error is O(step) from the curvature plus O(solver
    error / step): ~1e-3 relative at the defaults (rtol 1e-6: ~3e-8 in K and t_i).
    Costs ``modes + 2`` solves per impact.
    """
    g_inf, G, lam = _check_common(prony, nu, rtol)
    if not (isinstance(step, (int, float)) and 1e-8 <= step <= 0.1):
        raise ValueError(f"step must lie in [1e-8, 0.1]; got {step!r}")
    arrs = []
    for name, v in (("M", M), ("R", R), ("U0", U0)):
        a = np.atleast_1d(np.asarray(v, dtype=float))
        if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a) & (a > 0)):
            raise ValueError(f"{name} must be a 1-d array (or scalar), finite and > 0; "
                             f"got {v!r}")
        arrs.append(a)
    Mb, Rb, Ub = np.broadcast_arrays(*arrs)
    sc = _scales(g_inf, Rb, Ub, nu, M=Mb)
    t0 = np.ascontiguousarray(np.asarray(sc.t0, dtype=float).ravel())
    n = G.size
    out = np.zeros((t0.size, n + 1, 8))
    _solve_sens(G / g_inf, lam, t0, float(rtol), float(step), _C, _A, _E, _LC, _LB, _P, out)
    bad = out[:, :, 7] != _OK
    if np.any(bad):
        i = int(np.argmax(np.any(bad, axis=1)))
        raise _status_error(int(out[i][bad[i]][0, 7]), f"impact {i}")
    K = out[:, :, 3] ** 2
    t = out[:, :, 2] * t0[:, None]
    dG = step * g_inf
    # g_inf raised: new scales, every g_k = G_k / g_inf lowered
    g2 = g_inf * (1.0 + step)
    sc2 = _scales(g2, Rb, Ub, nu, M=Mb)
    t02 = np.ascontiguousarray(np.asarray(sc2.t0, dtype=float).ravel())
    out2 = np.zeros((t0.size, 8))
    _solve_many(G / g2, lam, t02, float(rtol), _C, _A, _E, _LC, _LB, _P, out2)
    if np.any(out2[:, 7] != _OK):
        i = int(np.argmax(out2[:, 7] != _OK))
        raise _status_error(int(out2[i, 7]), f"impact {i} (g_inf raised)")
    K2, tt2 = out2[:, 3] ** 2, out2[:, 2] * t02
    return HereditarySensitivity(
        K=K[:, 0], t_i=t[:, 0], dK_dG=(K[:, 1:] - K[:, :1]) / dG,
        dt_dG=(t[:, 1:] - t[:, :1]) / dG, dK_dginf=(K2 - K[:, 0]) / (g2 - g_inf),
        dt_dginf=(tt2 - t[:, 0]) / (g2 - g_inf), step=float(step))
