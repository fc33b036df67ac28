"""Sensitivities of the full hereditary model (issue 23): dK/dG_k and dt_i/dG_k for every Prony
weight and d/dg_inf, of the fast solver (:mod:`viscoimpact.hereditary_fast`), by one of
:data:`SENS_METHODS`:

* ``"tangent"`` (default): forward sensitivities of the discrete solution.  The solve records
  the node values of its steps (:func:`viscoimpact.hereditary_stages._solve_core`); a second
  pass differentiates each converged step's collocation equations with the step sizes frozen
  (as every ODE sensitivity code does), for all the directions at once: the weights g_p and
  ln l (every l_k scaled together, which d/dg_inf needs since t0 depends on g_inf).  Per step:
  the implicit-function solve ``J dz = -dF`` with the step's own Jacobian (one
  factorisation, modes + 1 right-hand sides), the memories' tangents propagated exactly
  (``dX_k <- exp(-h/l_k) dX_k + ...``, O(modes^2) multiply-adds per step, no exponentials),
  the direct kernel terms of each weight and the kernels' ln-l derivatives
  (``dJ_m/d ln l = w (J_m - J_{m+1})``, ``dI_m/d ln l = z I_{m+1}``).  The loading branch
  that stage 2 reads (knot memories, kn_Y, kn_gL, the step polynomials) is differentiated
  at fixed time; the event u = 0 moves tau_m by ``du/f`` (the branch's ends then add nothing
  since u_L(tau_m) = 0), which enters stage 2 as a shift of its time against the branch
  (``-sum_k (mode-k part)/l_k dtau_m`` in Lambda and the force); the inverse map zeta -> tau_1
  is differentiated exactly on the loading polynomials (``dLambda/dzeta = G - 1``,
  ``df/dzeta = -1.5 x - (G - 1) phi_L/u_L``); the detachment zeta = y_m moves tau_i by
  ``(dy_m - dzeta)/zeta'`` and u_end by ``-f`` times that.  Result: the derivatives of the
  solver's output with frozen steps (the events moved to first order along the step
  polynomials, where the solver re-solves its last steps), which match central differences
  of the solver at a tight tolerance to ~1e-8 and those of the model to the solver's error
  (~1e-5 at rtol 1e-6).  Cost: one recording solve plus a pass of ~0.8 solve for 40 weights
  (``prony_inversion_bench``: 1.8 solves, against 44 for the differences).
* ``"difference"``: forward differences of the solver in one compiled loop (the scales and
  l_k shared by the modes + 2 solves of each impact): ~1e-3 relative at rtol 1e-6; kept
  for checking.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from . import _numba_cache
from .hereditary import Prony
from .hereditary_kernels import (
    _A,
    _C,
    _E,
    _LB,
    _LC,
    _OK,
    _P,
    _check_common,
    _check_positive,
    _status_error,
)
from .hereditary_stages import _solve_many, _solve_one
from .hereditary_tangent import _tangent_many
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


# ----------------------------------------------------------------------------- tangent


@dataclass(frozen=True)
class HereditarySensitivity:
    """K, t_i (s) of many impacts and their derivatives with respect to every Prony weight
    ``G_k`` (``dK_dG`` 1/Pa, ``dt_dG`` s/Pa, shape (impacts, modes)) and to ``g_inf``
    (``dK_dginf`` 1/Pa, ``dt_dginf`` s/Pa, shape (impacts,)); ``step``: the difference step
    (0 for the tangent); ``method``: the route (:data:`SENS_METHODS`); ``dK_dlam`` (1/s),
    ``dt_dlam`` (1): with respect to every relaxation time (shape (impacts, modes)), when
    asked for (``times=True``), else None."""

    K: np.ndarray
    t_i: np.ndarray
    dK_dG: np.ndarray
    dt_dG: np.ndarray
    dK_dginf: np.ndarray
    dt_dginf: np.ndarray
    step: float
    method: str = "difference"
    dK_dlam: np.ndarray | None = None
    dt_dlam: np.ndarray | None = None


def _impacts(prony, M, R, U0, nu, rtol):
    g_inf, G, lam = _check_common(prony, nu, rtol)
    arrs = [np.atleast_1d(_check_positive(name, v)) for name, v in (("M", M), ("R", R),
                                                                   ("U0", U0))]
    return g_inf, G, lam, np.broadcast_arrays(*arrs)


def _t0(g_inf, Mb, Rb, Ub, nu):
    sc = _scales(g_inf, Rb, Ub, nu, M=Mb)
    return np.ascontiguousarray(np.asarray(sc.t0, dtype=float).ravel())


def _by_tangent(prony, M, R, U0, nu, rtol, step, times):
    """Exact derivatives of the discrete solution (steps frozen, events moved), one tangent
    pass per impact with all the directions together: the weights and ln l (modes + 1), or
    the weights and every ln l_k (2 modes) with ``times``."""
    g_inf, G, lam, (Mb, Rb, Ub) = _impacts(prony, M, R, U0, nu, rtol)
    t0 = _t0(g_inf, Mb, Rb, Ub, nu)
    n = G.size
    cols = n + np.arange(n) if times else np.full(n, n)
    D = 2 * n if times else n + 1
    out = np.zeros((t0.size, 8))
    dtau = np.zeros((t0.size, D))
    du = np.zeros((t0.size, D))
    _tangent_many(G / g_inf, lam, t0, float(rtol), _C, _A, _E, _LC, _LB, _P, out, dtau, du,
                  cols)
    bad = out[:, 7] != _OK
    if np.any(bad):
        i = int(np.argmax(bad))
        raise _status_error(int(out[i, 7]), f"impact {i}")
    tau, ue = out[:, 2], out[:, 3]
    dK = 2.0 * ue[:, None] * du
    dt = dtau * t0[:, None]
    dK_l, dt_l = dK[:, n:].sum(axis=1), dt[:, n:].sum(axis=1)  # every l_k scaled
    # t0 is a power of g_inf (Eqs. 8-9 scales): d ln t0 / d ln g_inf, exactly
    q = float(np.log(_t0(2.0 * g_inf, Mb[:1], Rb[:1], Ub[:1], nu)[0] / t0[0]) / np.log(2.0))
    # g_inf at fixed G_k: every g_k = G_k / g_inf and every l_k = lam_k / t0 change
    gk = G / g_inf
    dK_dginf = (-(dK[:, :n] @ gk) - q * dK_l) / g_inf
    dt_dginf = (-(dt[:, :n] @ gk) - q * dt_l) / g_inf + q * tau * t0 / g_inf
    return HereditarySensitivity(
        K=ue * ue, t_i=tau * t0, dK_dG=dK[:, :n] / g_inf, dt_dG=dt[:, :n] / g_inf,
        dK_dginf=dK_dginf, dt_dginf=dt_dginf, step=0.0, method="tangent",
        dK_dlam=dK[:, n:] / lam if times else None, dt_dlam=dt[:, n:] / lam if times else None)


def _by_difference(prony, M, R, U0, nu, rtol, step, times):
    """Forward differences of the solver (modes + 2 solves per impact, ~1e-3 relative)."""
    g_inf, G, lam, (Mb, Rb, Ub) = _impacts(prony, M, R, U0, nu, rtol)
    t0 = _t0(g_inf, Mb, Rb, Ub, nu)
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
    t02 = _t0(g2, Mb, Rb, Ub, nu)
    out2 = np.zeros((t0.size, 8))
    _solve_many(G / g2, lam, t02, float(rtol), _C, _A, _E, _LC, _LB, _P, out2)
    if np.any(out2[:, 7] != _OK):
        i = int(np.argmax(out2[:, 7] != _OK))
        raise _status_error(int(out2[i, 7]), f"impact {i} (g_inf raised)")
    K2, tt2 = out2[:, 3] ** 2, out2[:, 2] * t02
    return HereditarySensitivity(
        K=K[:, 0], t_i=t[:, 0], dK_dG=(K[:, 1:] - K[:, :1]) / dG,
        dt_dG=(t[:, 1:] - t[:, :1]) / dG, dK_dginf=(K2 - K[:, 0]) / (g2 - g_inf),
        dt_dginf=(tt2 - t[:, 0]) / (g2 - g_inf), step=float(step), method="difference")


#: the routes of :func:`hereditary_sensitivities`, by ``method=``
SENS_METHODS = {"tangent": _by_tangent, "difference": _by_difference}


def hereditary_sensitivities(prony: Prony, M, R, U0, nu: float, rtol: float = 1e-6,
                             step: float = SENS_STEP, method: str = "tangent",
                             times: bool = False) -> HereditarySensitivity:
    """Sensitivities of K and t_i of the full hereditary model to every Prony weight.

    ``M`` (kg), ``R`` (m), ``U0`` (m/s): 1-d arrays (or scalars) broadcast together; ``rtol``
    the solver's tolerance (:func:`viscoimpact.hereditary_fast.solve_hereditary_fast`).

    ``method="tangent"`` (default): forward sensitivities of the discrete solution, all
    weights and ln l (every l_k scaled together) propagated with it in one pass (module
    docstring); exact derivatives of the solver's output with its steps frozen, i.e. of
    the model to the solver's tolerance; d/dg_inf by the chain rule through the scales
    (g_k = G_k/g_inf, l_k = lam_k/t0, t0 a power of g_inf).  ~2 solves per impact.

    ``method="difference"``: forward differences of the solver in one compiled loop (kept
    for checking): each ``G_k`` raised by ``step * g_inf`` (Pa; weights may be 0, so the step
    is absolute) and ``g_inf`` by the factor ``1 + step``; the error is O(step) from the
    curvature plus O(solver error / step): ~1e-3 relative at the defaults.  ``modes + 2``
    solves per impact.  ``step`` is used by this method only.

    ``times=True`` (tangent only) adds ``dK_dlam``, ``dt_dlam``: the derivatives with respect
    to every relaxation time lam_k (a tangent direction per mode: ~twice the cost).
    """
    if method not in SENS_METHODS:
        raise ValueError(f"method must be one of {sorted(SENS_METHODS)}; got {method!r}")
    if not (isinstance(step, (int, float)) and 1e-8 <= step <= 0.1):
        raise ValueError(f"step must lie in [1e-8, 0.1]; got {step!r}")
    if method != "tangent" and times:
        raise ValueError(f"times=True needs method='tangent'; got method={method!r}")
    return SENS_METHODS[method](prony, M, R, U0, nu, rtol, step, bool(times))
