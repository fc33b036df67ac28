"""The full hereditary impact problem, Eqs. (1)-(6), for a discrete relaxation spectrum.

The paper replaces the whole spectrum by two numbers at the impact time, approximation (7):
``G(t) ~ eta_i delta(t) + G_i``.  Here the contact problem is solved without it, for a Prony
series ``G(t) = G_inf + sum_k G_k exp(-t/lambda_k)`` (shear relaxation modulus; nu constant).

Dimensionless variables as in Eqs. (8)-(9) with the modulus scale ``G0 = G_inf``: ``x = a/a0``,
``y = h/h0``, ``u = U/U0`` (toward the barrier, negative on rebound), ``tau = t/t0``,
``g = G/G0``, ``l_k = lambda_k/t0``; the equation of motion (1)-(2) is ``du/dtau = -f``,
``dy/dtau = u`` with the force (3)::

    f = int_0^{tau_1} g(tau - tau') d x^3(tau').

Stage 1 (loading, ``tau_1 = tau``, ``y = x^2`` by Eq. 4): with ``Q_k = int_0^tau
exp(-(tau-tau')/l_k) dx^3``, ``f = g_inf x^3 + sum_k g_k Q_k`` and ``dQ_k/dtau = -Q_k/l_k +
(x^3)'``.  It ends at ``u = 0`` (``tau_m``, ``x_m``).

Stage 2 (unloading, Ting 1966 / Graham 1967): ``tau_1(tau) < tau_m`` is the loading time with
the same contact radius, ``x_L(tau_1) = x(tau)``, so the force only involves the loading
history::

    f = g_inf x^3 + sum_k g_k exp(-(tau - tau_1)/l_k) Q_k(tau_1).

Eq. (5) with ``chi = x^2 - y`` reads ``int J d[Phi]`` with ``Phi = int_{tau_1}^tau g dx^2``;
applying the inverse operator (Eq. 6) gives the equivalent ``int_{tau_m}^tau g dchi = Phi``, which
needs no creep function.  Its derivative gives the rate of contact area ``w = d(x^2)/dtau``
explicitly::

    w g(tau - tau_1) = g_inf u + sum_k (g_k/l_k) E_k,
    dE_k/dtau = -E_k/l_k + w exp(-(tau - tau_1)/l_k) - l_k f,     E_k(tau_m) = 0,

where ``E_k = D_k + l_k u`` and ``D_k`` is the difference of the memories of ``chi`` and of
``x^2`` of mode k (written so that fast modes, ``l_k -> 0``, carry no cancellation:
``(g_k/l_k) E_k -> eta_k du/dtau``).  The states integrated are the contributions
``R_k = g_k Q_k`` and ``P_k = (g_k/l_k) E_k`` (all of order one whatever l_k).  For
``G = G_i + eta_i delta`` this is Eq. (9): ``x^2 = y + (g2/g1) (-u)``.  Stage 2 ends at
``x = 0`` (detachment, ``tau_i``); ``K = u^2``.

Solvers.  ``viscoimpact.solve_hereditary`` (:mod:`viscoimpact.hereditary_methods`)
solves this problem with the compiled exponential collocation of
:mod:`viscoimpact.hereditary_fast` by default (``method="fast"``, ~0.3-0.5 ms an impact); the Radau
solver of this module is its independent reference, :func:`solve_hereditary_reference` or
``method="radau"`` (0.5-3 s an impact).

Numerics.  Both stages use the regularised time ``dtau = 2 x dsigma`` (as viscoimpact.model),
which removes the square-root singularities at the start and at detachment, and are integrated
by the stiff Radau IIA method of scipy (fast modes with ``lambda_k << t_i`` are stiff) with an
analytic Jacobian (in stage 2 without the non-stiff dependence on the loading history).  The
loading history is tabulated at the stage-1 steps (at most ``max_step`` apart in sigma) and
interpolated by cubic splines in the angle
``theta = atan2(x, sqrt(x_m^2 - x^2))``, in which ``tau_L`` and ``Q_k`` are smooth at both ends
of the loading branch; ``x_m^2 - x^2`` is accumulated from the loading speed (no cancellation
near ``x_m``).  Stage 2 carries ``q = x_m - x`` for the same reason and starts from its
two-term Taylor expansion a short way after ``tau_m``.  Accuracy (tests/unit/test_hereditary.py):
convergence in step and tolerance (BR spectrum, 37 modes: default settings within 1e-10 of
rtol 1e-11), the limits (elastic spectrum: Hertz to 1e-13; one fast mode: Eqs. (8)-(9) with an
error 0.5 lambda/t0), and an independent brute-force solution of Eqs. (1)-(6) as printed
(tests/reference_hereditary.py): 3e-5 in K, 3e-7 in t_i at lambda ~ t_i/5.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from .laws import Prony, prony_from_spectrum  # noqa: F401 - their home is viscoimpact.laws
from .scales import scales as _scales


@dataclass(frozen=True)
class HereditaryResult:
    """One impact of the full hereditary model (SI units except the dimensionless ones).

    ``t_i`` impact duration, ``t_m`` time of maximal indentation, ``h_m`` maximal indentation,
    ``a_m`` maximal contact radius, ``K`` restitution coefficient (energy ratio), ``u_end``
    rebound velocity / U0 (negative), ``h_end`` indentation at detachment (the surface has not
    recovered), ``constraint`` max |residual| of Eq. (5) relative to x_m^2, ``steps``."""

    t_i: float
    t_m: float
    h_m: float
    a_m: float
    K: float
    u_end: float
    h_end: float
    constraint: float
    steps: int
    t0: float
    tau_i: float


def _stage1(g_inf, g, lk, rtol, max_step):
    """Loading in sigma on (x, u, tau, R_k = g_k Q_k), from x = 0, u = 1 to u = 0."""
    n = lk.size

    def rhs(_s, z):
        x, u = z[0], z[1]
        R = z[3:]
        f = g_inf * x**3 + R.sum()
        out = np.empty_like(z)
        out[0] = u
        out[1] = -2.0 * x * f
        out[2] = 2.0 * x
        out[3:] = -2.0 * x * R / lk + 3.0 * g * x * x * u
        return out

    def jac(_s, z):
        x, u = z[0], z[1]
        R = z[3:]
        f = g_inf * x**3 + R.sum()
        J = np.zeros((n + 3, n + 3))
        J[0, 1] = 1.0
        J[1, 0] = -2.0 * f - 6.0 * g_inf * x**3
        J[1, 3:] = -2.0 * x
        J[2, 0] = 2.0
        J[3:, 0] = -2.0 * R / lk + 6.0 * g * x * u
        J[3:, 1] = 3.0 * g * x * x
        J[np.arange(3, n + 3), np.arange(3, n + 3)] = -2.0 * x / lk
        return J

    def stop(_s, z):
        return z[1]

    stop.terminal = True
    stop.direction = -1
    z0 = np.zeros(n + 3)
    z0[1] = 1.0
    sol = solve_ivp(rhs, (0.0, 1e3), z0, method="Radau", jac=jac, rtol=rtol,
                    atol=rtol * 1e-3, max_step=max_step, events=stop, dense_output=True)
    if sol.status != 1:
        raise RuntimeError(f"hereditary stage 1 did not reach u = 0: {sol.message}")
    return sol


def _loading_table(sol, n_sub=4):
    """Loading branch at the step points: spline of (tau, R_k) in theta = atan2(x, xi),
    xi = sqrt(x_m^2 - x^2), with x_m - x accumulated from the dense output of u backwards
    from sigma_m (Gauss-Legendre, ``n_sub`` points per step)."""
    s_end = sol.t_events[0][0]
    s_knots = np.unique(np.concatenate([sol.t[sol.t < s_end], [s_end]]))
    zk = np.column_stack([sol.sol(s) for s in s_knots[:-1]] + [sol.y_events[0][0]])
    gx, gw = np.polynomial.legendre.leggauss(n_sub)
    dq = np.empty(s_knots.size - 1)
    for j in range(s_knots.size - 1):
        a, b = s_knots[j], s_knots[j + 1]
        mid, half = 0.5 * (a + b), 0.5 * (b - a)
        dq[j] = half * np.sum(gw * sol.sol(mid + half * gx)[1])
    q = np.concatenate([np.cumsum(dq[::-1])[::-1], [0.0]])  # x_m - x at each knot
    x_m = float(zk[0, -1])
    xi = np.sqrt(np.maximum(q * (2.0 * x_m - q), 0.0))
    x = np.clip(zk[0], 0.0, x_m)
    theta = np.arctan2(x, xi)
    keep = np.concatenate([[True], np.diff(theta) > 0])
    table = np.vstack([zk[2], zk[3:]])[:, keep]
    return x_m, float(zk[2, -1]), CubicSpline(theta[keep], table, axis=1)


def _stage2(g_inf, g, lk, x_m, tau_m, f_m, spline, rtol, max_step, delta):
    """Unloading in sigma on (q = x_m - x, u, tau, y, P_k = g_k E_k / l_k) to x = 0."""
    n = lk.size

    def state(z):
        """Radius x, kernel weights e at the instant t_1 of the same radius, G(t - t_1),
        force f and the rate w of the state z."""
        q, u, tau = z[0], z[1], z[2]
        P = z[4:]
        x = x_m - q
        xi = np.sqrt(max(q * (2.0 * x_m - q), 0.0))
        tab = spline(np.arctan2(max(x, 0.0), xi))
        e = np.exp(-max(tau - tab[0], 0.0) / lk)
        gt = g_inf + np.dot(g, e)
        f = g_inf * x**3 + np.dot(e, tab[1:])
        w = (g_inf * u + P.sum()) / gt
        return u, P, x, e, gt, f, w

    def rhs(_s, z):
        u, P, x, e, gt, f, w = state(z)
        out = np.empty_like(z)
        out[0] = -w
        out[1] = -2.0 * x * f
        out[2] = 2.0 * x
        out[3] = 2.0 * x * u
        out[4:] = 2.0 * x * (-P / lk + (g / lk) * w * e - g * f)
        return out

    idx = np.arange(4, n + 4)

    def jac(_s, z):
        """Jacobian without the (non-stiff) dependence of the loading history on q and tau:
        Radau's Newton iteration only needs the stiff couplings right."""
        u, P, x, e, gt, f, w = state(z)
        J = np.zeros((n + 4, n + 4))
        J[0, 1] = -g_inf / gt
        J[0, 4:] = -1.0 / gt
        J[1, 0] = 2.0 * f + 6.0 * g_inf * x**3
        J[2, 0] = -2.0
        J[3, 0] = -2.0 * u
        J[3, 1] = 2.0 * x
        ge = 2.0 * x * (g / lk) * e / gt
        J[4:, 0] = -2.0 * (-P / lk + (g / lk) * w * e - g * f) + 2.0 * x * g * 3.0 * g_inf * x**2
        J[4:, 1] = ge * g_inf
        J[4:, 4:] = ge[:, None]
        J[idx, idx] -= 2.0 * x / lk
        return J

    def detach(_s, z):
        return x_m - z[0]

    detach.terminal = True
    detach.direction = -1
    # two-term start a short way (delta in sigma) after u = 0: u and P_k linear, q quadratic
    a1 = 2.0 * x_m * f_m
    z0 = np.zeros(n + 4)
    z0[0] = 0.5 * a1 * delta**2
    z0[1] = -a1 * delta
    z0[2] = tau_m + 2.0 * x_m * delta
    z0[3] = x_m**2
    z0[4:] = -g * a1 * delta
    sol = solve_ivp(rhs, (delta, 1e3), z0, method="Radau", jac=jac, rtol=rtol,
                    atol=rtol * 1e-3, max_step=max_step, events=detach)
    if sol.status != 1:
        raise RuntimeError(f"hereditary stage 2 did not reach detachment: {sol.message}")
    return sol


def solve_hereditary_reference(prony: Prony, M: float, R: float, U0: float, nu: float,
                               rtol: float = 1e-9, n_steps: int = 400) -> HereditaryResult:
    """Full hereditary impact, Eqs. (1)-(6), by scipy's Radau IIA (module docstring): the
    independent reference of the fast solver (``viscoimpact.solve_hereditary(...,
    method="radau")``).

    A rigid ball (mass ``M`` kg, radius ``R`` m, speed ``U0`` m/s) on a viscoelastic half-space
    with relaxation modulus ``prony`` (Pa, s), Poisson ratio ``nu`` (or the polymer sphere on a
    rigid barrier, paper after Eq. 6).  ``rtol``: Radau tolerance; ``n_steps``: the stage-1
    steps are at most 1/n_steps of the Hertz loading in sigma (the loading history's
    tabulation).  0.5-3 s an impact."""
    for name, v in (("M", M), ("R", R), ("U0", U0)):
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be finite and > 0; got {v!r}")
    if not (0 <= nu < 1):
        raise ValueError(f"nu must lie in [0, 1); got {nu!r}")
    if not (1e-13 <= rtol < 1e-3):
        raise ValueError(f"rtol must lie in [1e-13, 1e-3); got {rtol!r}")
    sc = _scales(prony.g_inf, R, U0, nu, M=M)
    t0 = float(sc.t0)
    g_inf = 1.0
    g = prony.G / prony.g_inf
    lk = prony.lam / t0
    sigma_hertz = (5.0 / 4.0) ** 0.2  # x_m of Hertz at g1 = 1; loading lasts ~ that in sigma
    max_step = sigma_hertz / n_steps
    s1 = _stage1(g_inf, g, lk, rtol, max_step)
    x_m, tau_m, spline = _loading_table(s1)
    zm = s1.y_events[0][0]
    f_m = g_inf * x_m**3 + zm[3:].sum()
    delta = 1e-6 * max_step
    s2 = _stage2(g_inf, g, lk, x_m, tau_m, f_m, spline, rtol, max_step, delta)
    ze = s2.y_events[0][0]
    u_end = float(ze[1])
    tau_i = float(ze[2])
    y_end = float(ze[3])
    # constraint (5): g_inf chi + sum g_k D_k = 0, chi = x^2 - y, g_k D_k = l_k P_k - g_k l_k u
    zs = s2.y
    chi = (x_m - zs[0]) ** 2 - zs[3]
    gD = lk[:, None] * zs[4:] - (g * lk)[:, None] * zs[1]
    resid = np.abs(g_inf * chi + gD.sum(axis=0)) / x_m**2
    return HereditaryResult(
        t_i=tau_i * t0, t_m=tau_m * t0, h_m=x_m**2 * float(sc.h0), a_m=x_m * float(sc.a0),
        K=u_end**2, u_end=u_end, h_end=y_end * float(sc.h0), constraint=float(resid.max()),
        steps=int(s1.t.size + s2.t.size), t0=t0, tau_i=tau_i,
    )
