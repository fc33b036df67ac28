"""A fast solver of the full hereditary impact, Eqs. (1)-(6), for a Prony series.

Same problem and dimensionless variables as the Radau reference
:func:`viscoimpact.hereditary.solve_hereditary_reference` (``G0 = G_inf``, ``g(tau) = 1 + sum_k
g_k exp(-tau/l_k)``, ``du/dtau = -f``, ``dy/dtau = u``, ``x`` the contact radius), but a
different formulation and method, compiled with numba.

Formulation.  Time ``tau`` is the independent variable of both stages.

* Stage 1 (loading, ``x^2 = y``, Eq. 4): ``f = x^3 + sum_k R_k`` with the memory of mode k
  ``R_k = g_k int_0^tau exp(-(tau - tau')/l_k) phi(tau') dtau'``, ``phi = d(x^3)/dtau =
  (3/2) x u`` (Eq. 3).  It ends at ``u = 0`` (``tau_m``, ``y_m = x_m^2``).
* Stage 2 (unloading).  Eq. (5) with the inverse operator (Eq. 6) is Ting's condition
  ``int_{tau_1}^{tau} g(tau - tau') dy(tau') = 0`` (the path from ``tau_1`` to ``tau_m`` is the
  loading branch), i.e. with ``zeta = y_m - x^2 = y_m - y_L(tau_1)``::

      zeta + Lambda(tau, tau_1) + y - y_m + sum_k g_k A_k(tau) = 0,
      A_k = int_{tau_m}^{tau} exp(-(tau - tau')/l_k) u dtau',
      Lambda = sum_k g_k int_{tau_1}^{tau_m} exp(-(tau - tau')/l_k) u_L(tau') dtau',

  and the force (Eq. 3) ``f = x^3 + sum_k g_k exp(-(tau - tau_1)/l_k) Q_k(tau_1)``, ``R_k =
  g_k Q_k``.  Unknowns are ``u``, ``y`` and ``zeta`` (smooth in tau, unlike ``tau_1`` which has
  a square-root singularity at ``tau_m`` when there is viscosity); ``tau_1`` follows from
  ``zeta`` on the loading polynomials.  A fast mode gives ``g_k A_k -> eta_k u``, i.e.
  ``x^2 = y + eta u``: Eq. (9).  Stage 2 ends at ``x = 0`` (``zeta = y_m``); ``K = u^2``.

Method: exponential collocation.  Each step is a Lobatto IIIA collocation step (``NODES``
nodes including both ends, order ``2 NODES - 2``) for ``u`` and ``y``; the memories are *not*
integrated as ODEs: over a step the forcing (``phi`` in stage 1, ``u`` in stage 2) is the
polynomial through its node values, and its convolution with each ``exp(-t/l_k)`` is exact
(integrals ``int_0^1 exp(-w (1 - t)) t^m dt``, by series or recurrence).  The memory at the
nodes is therefore a linear map of the node values of the forcing, whose matrix summed over the
modes (``NODES x NODES``) is formed once per step; the Newton iteration of the collocation
equations then costs nothing per mode, and the modes are touched once per step (stage 1) or
once per Newton iteration (stage 2, the loading history at the current ``tau_1``).
Why: the stiffness of the fast modes (``lambda_k`` down to 1e-10 s against impacts of 1e-3 s)
lives only in these linear memories; integrating them exactly removes it altogether (a fast
mode becomes its viscosity ``eta_k phi`` without any step restriction and without the
boundary layers an implicit solver has to step through at the start of each stage), while
the mechanics left for the collocation is non-stiff.  The loading history that stage 2 needs
at ``tau_1`` is evaluated exactly from the same per-step polynomials and knot memories (no
spline), so both stages use one consistent representation.

Reduction (``reduce=True``, the default): each impact is solved on its series reduced to the
modes it can tell apart (:mod:`viscoimpact.prony_reduce`: the runs of modes much faster and
much slower than the impact replaced by two-point Gauss rules of their moments, to a leading
error ``rtol``); K and t_i stay within ~0.1 rtol of every mode's (37 BR modes -> 13-17:
0.9 -> 0.27 ms an impact at rtol 1e-6, with the kernel changes of issue 23).

Sensitivities to every Prony weight: :func:`hereditary_sensitivities` (the exact tangent of
this solver along its recorded steps, :mod:`viscoimpact.hereditary_sens`).

Steps are controlled by an embedded quadrature (the Lobatto rule without its middle node) on
``u`` and ``y`` in absolute terms (both are O(1)); ``rtol`` is that local tolerance.  Events
(``u = 0``, ``zeta = y_m``) are roots of the step polynomials, refined by re-solving the step
until they fall on its end; one step-size controller serves both stages.

Layout: this module holds the public functions and their checks;
:mod:`viscoimpact.hereditary_kernels` the numba building blocks (tables, convolution
integrals, step polynomials, the step-size controller), :mod:`viscoimpact.hereditary_stages`
the one Newton iteration and the two stages, :mod:`viscoimpact.hereditary_sens` the
sensitivities.  Every name is importable from here as before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .hereditary import HereditaryResult, Prony
from .hereditary_kernels import (  # noqa: F401  (re-exported: the solver's constants and tables)
    _A,
    _B,
    _C,
    _CAPACITY,
    _E,
    _FULL,
    _LB,
    _LC,
    _NEWTON,
    _OK,
    _P,
    _STEPS,
    EVENT_TOL,
    MAX_STEPS,
    NEWTON_MAXITER,
    NEWTON_TOL,
    NODES,
    RTOL_RANGE,
    SKIP,
    _check_common,
    _check_positive,
    _check_prony,
    _status_error,
    _tables,
)
from .hereditary_sens import (  # noqa: F401  (re-exported)
    SENS_STEP,
    HereditarySensitivity,
    _solve_sens,
    hereditary_sensitivities,
)
from .hereditary_stages import _solve_many, _solve_one  # noqa: F401
from .prony_reduce import GAUSS_POINTS, REDUCE_TOL, _reduce, _window, widened, window_holds
from .scales import HERTZ_TAU_I
from .scales import scales as _scales

#: default of the solvers' ``reduce``: the series reduced to the modes the impact can tell
#: apart (:mod:`viscoimpact.prony_reduce`; K and t_i within ~1e-2 rtol of the full series)
REDUCE = True


def solve_hereditary_fast(prony: Prony, M: float, R: float, U0: float, nu: float,
                          rtol: float = 1e-8, reduce: bool = REDUCE) -> HereditaryResult:
    """Full hereditary impact, Eqs. (1)-(6), by exponential collocation (module docstring).

    The problem of :func:`viscoimpact.hereditary.solve_hereditary_reference`: a ball of mass M
    (kg) and radius ``R`` (m) at speed ``U0`` (m/s) on a viscoelastic half-space of Poisson
    ratio ``nu`` and relaxation modulus ``prony`` (Pa, s; an empty series is Hertz's elastic
    impact).  ``rtol``: local error tolerance of a step on the dimensionless u and y (in
    [1e-12, 1e-2]).  ``constraint`` of the result is the largest residual of Eq. (5) (Ting's
    form) at the collocation nodes relative to x_m^2 (held to the Newton tolerance);
    ``steps`` counts the accepted steps of both stages.  ``reduce``: solve on the series
    reduced to the modes this impact can tell apart (:mod:`viscoimpact.prony_reduce`,
    kernel tolerance ``rtol``); False solves on every mode.
    """
    g_inf, G, lam = _check_common(prony, nu, rtol)
    for name, v in (("M", M), ("R", R), ("U0", U0)):
        if not (isinstance(v, float) and 0.0 < v < math.inf):  # the common case, checked fast
            if np.ndim(v) != 0:
                raise ValueError(f"{name} must be a scalar; got {v!r}")
            _check_positive(name, v)
    t0, h0, a0 = _scalar_scales(g_inf, float(M), float(R), float(U0), float(nu))
    out = np.zeros(8)
    if reduce:
        _solve_reduced(G / g_inf, lam / t0, float(rtol), out)
    else:
        _solve_one(G / g_inf, lam / t0, float(rtol), _C, _A, _E, _LC, _LB, _P, out)
    if out[7] != _OK:
        raise _status_error(int(out[7]), "stage 1" if out[2] == 0 else "stage 2")
    return _result(out, t0, h0, a0)


def _solve_reduced(g: np.ndarray, lk: np.ndarray, tol: float, out: np.ndarray,
                   scratch: tuple | None = None) -> None:
    """_solve_one on the series (g, lk) reduced for this impact (:mod:`viscoimpact.
    prony_reduce`): the window from an estimate of tau_i, redone once on the tau_i found
    when it falls outside.  (A Python driver: numba's cache of a compiled caller does not
    follow a change of the kernels it calls.)"""
    n = lk.size
    og, ol, label = scratch or (np.empty(n), np.empty(n), np.empty(n, dtype=np.int64))
    lo, hi = _window(g, lk, HERTZ_TAU_I) if n else (1.0, 1.0)
    for _ in range(2):
        c = _reduce(g, lk, lo, hi, REDUCE_TOL * tol, GAUSS_POINTS, og, ol, label)[0] if n else 0
        _solve_one(og[:c], ol[:c], tol, _C, _A, _E, _LC, _LB, _P, out)
        if c == n or out[7] != _OK or window_holds(lo, hi, out[2]):  # c == n: every mode
            return
        lo, hi = widened(lo, hi, out[2])


def _scalar_scales(g_inf: float, M: float, R: float, U0: float, nu: float):
    """t0, h0, a0 of :func:`viscoimpact.scales.scales` for floats (its formulas, without the
    arrays: the dimensional wrapper of one solve is a few microseconds)."""
    w = (3.0 * M / (4.0 * R**3) * (1.0 - nu) * U0**2 / (2.0 * g_inf)) ** 0.4
    return w * R / U0, w * R, math.sqrt(w) * R


def _result(out, t0, h0, a0) -> HereditaryResult:
    tau_m, y_m, tau_i, ue, ye, cmax, steps = out[:7].tolist()
    return HereditaryResult(
        t_i=tau_i * t0, t_m=tau_m * t0, h_m=y_m * h0, a_m=math.sqrt(y_m) * a0, K=ue * ue,
        u_end=ue, h_end=ye * h0, constraint=cmax / y_m, steps=int(steps), t0=t0, tau_i=tau_i,
    )


@dataclass(frozen=True)
class HereditaryBatch:
    """Many impacts of one Prony series (arrays over the broadcast M, R, U0; SI units except
    the dimensionless ones): the fields of :class:`viscoimpact.hereditary.HereditaryResult`."""

    t_i: np.ndarray
    t_m: np.ndarray
    h_m: np.ndarray
    a_m: np.ndarray
    K: np.ndarray
    u_end: np.ndarray
    h_end: np.ndarray
    constraint: np.ndarray
    steps: np.ndarray
    t0: np.ndarray
    tau_i: np.ndarray


def solve_hereditary_fast_batch(prony: Prony, M, R, U0, nu: float,
                                rtol: float = 1e-8, reduce: bool = REDUCE) -> HereditaryBatch:
    """:func:`solve_hereditary_fast` for arrays ``M`` (kg), ``R`` (m), ``U0`` (m/s) broadcast
    together, one Prony series and ``nu``; one compiled loop (one thread); ``reduce`` as
    there (each impact its own reduced series)."""
    g_inf, G, lam = _check_common(prony, nu, rtol)
    arrs = {}
    for name, v in (("M", M), ("R", R), ("U0", U0)):
        a = np.asarray(v, dtype=float)
        if a.size == 0 or not np.all(np.isfinite(a) & (a > 0)):
            raise ValueError(f"{name} must be finite and > 0; got {v!r}")
        arrs[name] = a
    Mb, Rb, Ub = np.broadcast_arrays(arrs["M"], arrs["R"], arrs["U0"])
    sc = _scales(g_inf, Rb, Ub, nu, M=Mb)
    t0 = np.ascontiguousarray(np.asarray(sc.t0, dtype=float).ravel())
    out = np.zeros((t0.size, 8))
    if reduce:
        g = G / g_inf
        scratch = (np.empty(g.size), np.empty(g.size), np.empty(g.size, dtype=np.int64))
        for i in range(t0.size):
            _solve_reduced(g, lam / t0[i], float(rtol), out[i], scratch)
    else:
        _solve_many(G / g_inf, lam, t0, float(rtol), _C, _A, _E, _LC, _LB, _P, out)
    bad = out[:, 7] != _OK
    if np.any(bad):
        i = int(np.argmax(bad))
        raise _status_error(int(out[i, 7]), f"impact {i}")
    shape = Mb.shape
    h0 = np.asarray(sc.h0, dtype=float).ravel()
    a0 = np.asarray(sc.a0, dtype=float).ravel()
    tau_m, y_m, tau_i, ue, ye, cmax, steps = out[:, :7].T
    return HereditaryBatch(
        t_i=(tau_i * t0).reshape(shape), t_m=(tau_m * t0).reshape(shape),
        h_m=(y_m * h0).reshape(shape), a_m=(np.sqrt(y_m) * a0).reshape(shape),
        K=(ue * ue).reshape(shape), u_end=ue.reshape(shape), h_end=(ye * h0).reshape(shape),
        constraint=(cmax / y_m).reshape(shape), steps=steps.astype(int).reshape(shape),
        t0=t0.reshape(shape), tau_i=tau_i.reshape(shape),
    )

