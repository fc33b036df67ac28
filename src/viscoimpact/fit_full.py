"""Fit the (T, q, C) law of Eq. (10) to impacts through the full hereditary model.

:func:`fit_eq10_full` takes ball-drop impacts (ball diameter, density, speed, measured K and,
optionally, the impact duration t_i) and the Poisson ratio, and finds the (T, q, C) for which
the full hereditary model, Eqs. (1)-(6) (:func:`viscoimpact.solve_hereditary_fast_batch` on the
Prony series of the law, :class:`viscoimpact.Eq10Law`), reproduces them: least squares in ln K
and ln t_i (scipy ``least_squares``, parameters ln T, q, ln C, q bounded to (0.01, 0.99)),
with the covariance of (T, q, C) from the Jacobian at the solution, scaled by the residual
variance (or by the given standard deviations of ln K and ln t_i).  Reusable by the
measurements inversion (issue 15): no file, no config.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import least_squares

from .hereditary_fast import solve_hereditary_fast_batch
from .ladder import PER_DECADE, Eq10Law
from .scales import sphere_mass

#: local tolerance of the fast solver in the fit (~3e-8 in K, t_i: below any data error)
FIT_RTOL = 1e-6
#: the Prony series spans [SPAN_BELOW min t_i, SPAN_ABOVE max t_i] of the data
SPAN_BELOW, SPAN_ABOVE = 1e-8, 1e8


def _arr(name: str, v, n: int | None = None) -> np.ndarray:
    from .checks import real_array

    a = np.atleast_1d(real_array(name, v))  # real numbers only (viscoimpact.checks)
    if a.ndim != 1 or a.size == 0 or (n is not None and a.size != n):
        raise ValueError(f"{name} must be a non-empty 1-d array"
                         + (f" of length {n}" if n else "") + f"; got shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a) | (a <= 0))
    if bad.size:
        raise ValueError(f"{name}[{int(bad[0])}] must be finite and > 0; got {a[bad[0]]!r}")
    return a


def eq10_full_model(law: Eq10Law, diameter, density, speed, nu: float,
                    t_range: tuple[float, float], rtol: float = FIT_RTOL):
    """K and t_i (s) of the full model for ``law`` at each impact (steel or any ball of
    ``density`` kg/m^3 and ``diameter`` m at ``speed`` m/s on the law's half-space); the Prony
    series covers ``t_range`` (s) widened by SPAN_BELOW, SPAN_ABOVE."""
    R = np.asarray(diameter, float) / 2
    M = sphere_mass(R, np.asarray(density, float))
    prony = law.prony(SPAN_BELOW * t_range[0], SPAN_ABOVE * t_range[1], PER_DECADE)
    b = solve_hereditary_fast_batch(prony, M, R, np.asarray(speed, float), nu, rtol=rtol)
    return b.K, b.t_i


def fit_eq10_full(diameter, density, speed, K, t_i=None, nu: float = 0.5,
                  x0: tuple[float, float, float] = (1.5e-3, 0.36, 4e5),
                  dashpot: bool = True, sigma_lnK: float | None = None,
                  sigma_lnt: float | None = None, rtol: float = FIT_RTOL,
                  max_nfev: int = 200) -> dict:
    """(T, q, C) of Eq. (10) from impacts through the full hereditary model.

    Parameters
    ----------
    diameter, density, speed : array_like
        Ball diameter (m), density (kg/m^3), impact speed (m/s) of each impact; > 0.
    K : array_like
        Measured restitution coefficient (energy ratio) of each impact, in (0, 1).
    t_i : array_like, optional
        Measured impact durations (s); fitted in ln t_i beside ln K when given.
    nu : float
        Poisson ratio of the polymer, in [0, 0.5].
    x0 : (T s, q, C Pa)
        Start of the iteration (e.g. the (7) inversion's values).
    dashpot : bool
        Keep the Newtonian part C T of Eq. (10) (see :class:`~viscoimpact.Eq10Law`).
    sigma_lnK, sigma_lnt : float, optional
        Standard deviations of ln K and ln t_i; by default both equal, from the residuals.

    Returns
    -------
    dict
        ``T``, ``q``, ``C``, ``cov`` (3 x 3, of T s, q, C Pa), ``se`` (standard errors),
        ``K_fit``, ``t_fit`` (the model at the solution), ``residuals`` (ln model - ln data, K
        then t_i), ``nfev``, ``cost``, ``status`` (scipy's), ``message``.

    Raises
    ------
    RuntimeError
        If the iteration does not converge; the message gives the last iterate.
    """
    d = _arr("diameter", diameter)
    n = d.size
    rho = np.broadcast_to(_arr("density", density), (n,)).copy() if np.size(density) == 1 \
        else _arr("density", density, n)
    u = _arr("speed", speed, n)
    k = _arr("K", K, n)
    if np.any(k >= 1):
        i = int(np.argmax(k >= 1))
        raise ValueError(f"K[{i}] must lie in (0, 1); got {k[i]!r}")
    t = None if t_i is None else _arr("t_i", t_i, n)
    if not (isinstance(nu, (int, float)) and 0 <= nu <= 0.5):
        raise ValueError(f"nu must lie in [0, 0.5]; got {nu!r}")
    T0, q0, C0 = (float(x) for x in x0)
    Eq10Law(T0, q0, C0)  # checks x0
    if t is not None:
        t_range = (float(t.min()), float(t.max()))
    else:  # Hertz durations with C bound the impacts well enough for the span
        tr = eq10_full_model(Eq10Law(T0, q0, C0, dashpot), d, rho, u, nu, (T0 * 1e-3, T0 * 1e3),
                             rtol)[1]
        t_range = (float(tr.min()), float(tr.max()))
    wK = 1.0 if sigma_lnK is None else 1.0 / float(sigma_lnK)
    wt = 1.0 if sigma_lnt is None else 1.0 / float(sigma_lnt)

    def model(p):
        law = Eq10Law(math.exp(p[0]), float(p[1]), math.exp(p[2]), dashpot)
        return eq10_full_model(law, d, rho, u, nu, t_range, rtol)

    def resid(p):
        Km, tm = model(p)
        r = [wK * (np.log(Km) - np.log(k))]
        if t is not None:
            r.append(wt * (np.log(tm) - np.log(t)))
        return np.concatenate(r)

    p0 = np.array([math.log(T0), q0, math.log(C0)])
    sol = least_squares(resid, p0, bounds=([-np.inf, 0.01, -np.inf], [np.inf, 0.99, np.inf]),
                        x_scale=[1.0, 0.1, 1.0], xtol=1e-10, ftol=1e-12, gtol=1e-10,
                        max_nfev=max_nfev)
    T, q, C = math.exp(sol.x[0]), float(sol.x[1]), math.exp(sol.x[2])
    if sol.status <= 0:
        raise RuntimeError(f"fit_eq10_full did not converge ({sol.message}); last iterate "
                           f"T = {T:.6g} s, q = {q:.6g}, C = {C:.6g} Pa, cost {sol.cost:.3g}")
    J = sol.jac
    m = sol.fun.size
    if sigma_lnK is None and sigma_lnt is None:
        s2 = float(sol.fun @ sol.fun) / max(m - 3, 1)
    else:
        s2 = 1.0
    cov_p = s2 * np.linalg.pinv(J.T @ J)
    D = np.diag([T, 1.0, C])  # d(T, q, C)/d(ln T, q, ln C)
    cov = D @ cov_p @ D
    Km, tm = model(sol.x)
    return {"T": T, "q": q, "C": C, "cov": cov, "se": np.sqrt(np.diag(cov)), "K_fit": Km,
            "t_fit": tm, "residuals": sol.fun, "nfev": int(sol.nfev), "cost": float(sol.cost),
            "status": int(sol.status), "message": str(sol.message)}
