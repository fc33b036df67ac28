"""Fit the (T, q, C) law of Eq. (10) to impacts through the full hereditary model.

:func:`fit_eq10_full` takes ball-drop impacts (ball diameter, density, speed, measured K and,
optionally, the impact duration t_i) and the Poisson ratio, and finds the (T, q, C) for which
the full hereditary model, Eqs. (1)-(6) (:func:`viscoimpact.solve_hereditary_fast_batch` on the
Prony series of the law, :class:`viscoimpact.Eq10Law`), reproduces them: least squares in ln K
and ln t_i (scipy ``least_squares``, parameters ln T, q, ln C, q bounded to (0.01, 0.99)),
with the covariance of (T, q, C) from the Jacobian at the solution, scaled by the residual
variance (or by the given standard deviations of ln K and ln t_i).  No file, no config: the
fit is :func:`viscoimpact.measurements.fit.fit` (forward model ``full``), with the settings of
the BR replication (:data:`OPTIONS`, q bounded to :data:`Q_BOUNDS`) kept so that its numbers
stand.
"""

from __future__ import annotations

import math

import numpy as np

from .ladder import SPAN_ABOVE, SPAN_BELOW  # noqa: F401 - the span of the Prony series
from .laws import Eq10Law
from .measurements.fit import FIT_RTOL, fit, full_model, scenes

#: scipy least_squares settings of this fit (parameters ln T, q, ln C)
OPTIONS = {"x_scale": [1.0, 0.1, 1.0], "xtol": 1e-10, "ftol": 1e-12, "gtol": 1e-10,
           "diff_step": None}
#: bounds of q
Q_BOUNDS = (0.01, 0.99)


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
    series covers ``t_range`` (s) widened by SPAN_BELOW, SPAN_ABOVE
    (:func:`viscoimpact.measurements.fit.full_model`)."""
    return full_model(law, diameter, density, speed, nu, t_range, rtol)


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
    imp = scenes(d, rho, u, k, t)
    r = fit(imp, nu, "full", "eq10" if dashpot else "eq10_no_dashpot", ("ln_T", "q", "ln_C"),
            [math.log(T0), q0, math.log(C0)], times=t is not None, weights=(wK, wt),
            known_sigma=sigma_lnK is not None or sigma_lnt is not None,
            bounds={"q": Q_BOUNDS}, settings={"t_range": t_range, "rtol": rtol},
            options={**OPTIONS, "max_nfev": max_nfev}, where="fit_eq10_full",
            error=RuntimeError)
    T, q, C = math.exp(r.theta["ln_T"]), r.theta["q"], math.exp(r.theta["ln_C"])
    D = np.diag([T, 1.0, C])  # d(T, q, C)/d(ln T, q, ln C)
    cov = D @ r.cov @ D
    return {"T": T, "q": q, "C": C, "cov": cov, "se": np.sqrt(np.diag(cov)), "K_fit": r.K,
            "t_fit": r.t_i, "residuals": r.fun, "nfev": r.nfev, "cost": r.cost,
            "status": r.status, "message": r.message}
