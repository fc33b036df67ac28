"""Model no more than a scene needs: a Prony series reduced to the modes an impact can tell
apart, with a bound on the error and the Jacobian of the reduced series.

Over an impact the memory of a mode ``g exp(-t/l)`` acts on a forcing ``phi`` that varies on
time scales between ``t_lo`` (the fastest of the response) and ``t_hi`` (the whole impact):

* a *fast* mode (``l << t_lo``) acts through the moments of its kernel,
  ``int g exp(-s/l) phi(t - s) ds = sum_p (-1)^p g l^(p+1) phi^(p)(t)``, i.e. a viscosity
  ``g l`` with corrections ``g l^(p+1)``;
* a *slow* mode (``l >> t_hi``) through the Taylor series of its kernel,
  ``g exp(-t/l) = sum_p g (-t/l)^p / p!``, i.e. an elastic part ``g`` with a creep
  ``g/l`` and smaller terms.

The fast modes together are the positive measure ``sum_k g_k l_k delta(x - l_k)``; the
m-point Gauss quadrature of that measure is m modes with positive weights and times inside
the group's range whose first 2m moments are the group's: the kernel action agrees up to the
term ``p = 2m``, whose coefficient (the first moment the rule misses, ``sum_k g_k l_k^(2m+1)``
minus the rule's, >= 0) over ``t_lo^(2m)`` is the leading error relative to the forcing.  The
slow modes likewise are the measure ``sum_k g_k delta(x - 1/l_k)``, with the leading error the
missed moment of ``x^(2m)`` times ``t_hi^(2m) / (2m)!``.  :func:`reduce_prony` merges the
longest runs of fast and of slow modes whose leading error stays within ``tol / 2`` each
(``m = 2``: two modes per group, 4 moments kept; one mode when a group is too small or nearly
one point), the weights relative to ``g_inf``, and keeps the rest.

The solvers' option ``reduce`` (:func:`viscoimpact.hereditary_fast.solve_hereditary_fast`,
default on) reduces each impact's dimensionless series with ``tol = rtol``, ``t_hi = 2
tau_i`` and ``t_lo = tau_i / 8``, ``tau_i`` from a Hertz-type estimate (:func:`_tau_estimate`)
and checked against the ``tau_i`` found (the solve redone on it when outside).  Measured on
the 36 Southern-Thomas balls and speeds (BR 37 modes -> 13-17; a two-peak spectrum 19 ->
9-12): the reduced solve within 0.1 rtol of the full series (rtol 1e-6 and 1e-8).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import _numba_cache
from .laws import Prony

_numba_cache.listen()

#: Gauss points per merged group (moments matched: 2 GAUSS_POINTS)
GAUSS_POINTS = 2


@njit(cache=True, error_model="numpy")
def _gauss(w, x, idx, m, W, X):
    """m-point (1 or 2) Gauss quadrature of the measure sum w[idx] delta(. - x[idx]):
    weights W, nodes X; returns the number of points used (1 when the 2-point rule is
    ill-conditioned)."""
    sc = 0.0
    for k in idx:
        sc = max(sc, x[k])
    mu = np.zeros(4)
    for k in idx:
        xs = x[k] / sc
        p = w[k]
        for q in range(4):
            mu[q] += p
            p *= xs
    if m >= 2 and idx.size >= 3:
        D = mu[0] * mu[2] - mu[1] * mu[1]
        if D > 1e-10 * mu[0] * mu[2]:
            c0 = (mu[1] * mu[3] - mu[2] * mu[2]) / D
            c1 = (mu[1] * mu[2] - mu[0] * mu[3]) / D
            disc = c1 * c1 - 4.0 * c0
            if disc > 0.0:
                r = math.sqrt(disc)
                x1 = 0.5 * (-c1 + r)
                x2 = 0.5 * (-c1 - r)
                if x2 > 0.0 and x1 > x2:
                    w1 = (mu[1] - x2 * mu[0]) / (x1 - x2)
                    w2 = mu[0] - w1
                    if w1 > 0.0 and w2 > 0.0:
                        W[0], X[0], W[1], X[1] = w1, x1 * sc, w2, x2 * sc
                        return 2
    W[0] = mu[0]
    X[0] = mu[1] / mu[0] * sc
    return 1


@njit(cache=True, error_model="numpy")
def _gap(w, x, idx, m, W, X):
    """The first moment the Gauss rule of the measure (w[idx], x[idx]) misses:
    sum w x^(2p) - sum W X^(2p), p the number of its points (>= 0)."""
    npts = _gauss(w, x, idx, m, W, X)
    e = 2 * npts
    acc = 0.0
    for k in idx:
        acc += w[k] * x[k] ** e
    for j in range(npts):
        acc -= W[j] * X[j] ** e
    return acc


@njit(cache=True, error_model="numpy")
def _reduce(g, lk, t_lo, t_hi, tol, m, og, ol, label):
    """The reduced series of (g, lk) for the window [t_lo, t_hi] (same units as lk) into
    og, ol (capacity lk.size); label[k] = 0 kept, 1 merged in the fast group, 2 in the slow
    one.  Returns (modes, fast points, slow points): og/ol hold the kept modes in their
    order, then the fast group's points, then the slow group's."""
    n = lk.size
    order = np.argsort(lk)
    label[:] = 0
    W = np.zeros(2)
    X = np.zeros(2)
    fl = g * lk
    fx = 1.0 / lk
    # fast: the longest run from the shortest l whose leading error stays within tol / 2
    nf = 0
    for q in range(m + 1, n + 1):
        if _gap(fl, lk, order[:q], m, W, X) / t_lo ** (2 * m) > 0.5 * tol:
            break
        nf = q
    fact = 1.0
    for p in range(2, 2 * m + 1):
        fact *= p
    ns = 0
    for q in range(m + 1, n - nf + 1):
        if _gap(g, fx, order[n - q:], m, W, X) * t_hi ** (2 * m) / fact > 0.5 * tol:
            break
        ns = q
    if nf <= m:
        nf = 0
    if ns <= m:
        ns = 0
    for q in range(nf):
        label[order[q]] = 1
    for q in range(n - ns, n):
        label[order[q]] = 2
    c = 0
    for k in range(n):
        if label[k] == 0:
            og[c] = g[k]
            ol[c] = lk[k]
            c += 1
    pf = 0
    ps = 0
    if nf > 0:
        idx = order[:nf]
        pf = _gauss(fl, lk, idx, m, W, X)
        for j in range(pf):
            og[c] = W[j] / X[j]
            ol[c] = X[j]
            c += 1
    if ns > 0:
        idx = order[n - ns:]
        ps = _gauss(g, fx, idx, m, W, X)
        for j in range(ps):
            og[c] = W[j]
            ol[c] = 1.0 / X[j]
            c += 1
    return c, pf, ps


def _gauss_jacobian(w, x, W, X):
    """d(W, X)/dw of the Gauss rule (W, X) of the measure (w, x) with len(W) points:
    the first 2 len(W) moments sum W X^p = sum w x^p differentiated (x fixed)."""
    k = W.size
    p = np.arange(2 * k)
    sc = np.max(x)
    xs, Xs = x / sc, X / sc
    # moments' derivative w.r.t. (W, X) and w.r.t. w
    A = np.concatenate([Xs[None, :] ** p[:, None],
                        W[None, :] * p[:, None] * Xs[None, :] ** np.maximum(p - 1, 0)[:, None]],
                       axis=1)
    B = xs[None, :] ** p[:, None]
    D = np.linalg.solve(A, B)
    return D[:k], D[k:] * sc


def reduce_prony(prony: Prony, t_max: float, tol: float, t_min: float | None = None
                 ) -> tuple[Prony, np.ndarray, np.ndarray]:
    """The Prony series reduced for impacts that last at most ``t_max`` (s) and whose
    response varies no faster than on ``t_min`` (s; default ``t_max / 50``), to ``tol``
    (bound on the kernel's action relative to the forcing, module docstring).

    Returns
    -------
    reduced : Prony
        Same ``g_inf``; the modes kept, in their order, then the points of the fast group,
        then those of the slow group (Pa, s).
    dG : ndarray (n_reduced, n)
        d reduced.G / d prony.G (the relaxation times held fixed).
    dlam : ndarray (n_reduced, n)
        d reduced.lam / d prony.G (s/Pa).
    """
    G = np.asarray(prony.G, dtype=float)
    lam = np.asarray(prony.lam, dtype=float)
    for name, v in (("t_max", t_max), ("tol", tol)):
        if not (np.isscalar(v) and np.isfinite(v) and v > 0):
            raise ValueError(f"reduce_prony: {name} must be finite and > 0; got {v!r}")
    t_min = t_max / 50.0 if t_min is None else t_min
    if not (np.isscalar(t_min) and np.isfinite(t_min) and 0 < t_min <= t_max):
        raise ValueError(f"reduce_prony: t_min must lie in (0, t_max]; got {t_min!r}")
    n = G.size
    og, ol, label = np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.int64)
    g_inf = float(prony.g_inf)
    c, pf, ps = _reduce(G / g_inf, lam, float(t_min), float(t_max), float(tol), GAUSS_POINTS,
                        og, ol, label) if n else (0, 0, 0)
    og *= g_inf
    dG = np.zeros((c, n))
    dlam = np.zeros((c, n))
    kept = np.flatnonzero(label == 0)
    dG[np.arange(kept.size), kept] = 1.0
    row = kept.size
    for grp, npts in ((1, pf), (2, ps)):
        if npts == 0:
            continue
        idx = np.flatnonzero(label == grp)
        sl = slice(row, row + npts)
        if grp == 1:  # measure g l at x = l; mode G = W / X, lam = X
            W, X = og[sl] * ol[sl], ol[sl]
            dW, dX = _gauss_jacobian(G[idx] * lam[idx], lam[idx], W, X)
            dW = dW * lam[idx][None, :]
            dX = dX * lam[idx][None, :]
            dG[sl, idx] = dW / X[:, None] - (W / X**2)[:, None] * dX
            dlam[sl, idx] = dX
        else:  # measure g at x = 1/l; mode G = W, lam = 1/X
            W, X = og[sl], 1.0 / ol[sl]
            dW, dX = _gauss_jacobian(G[idx], 1.0 / lam[idx], W, X)
            dG[sl, idx] = dW
            dlam[sl, idx] = -dX / X[:, None] ** 2
        row += npts
    return Prony(prony.g_inf, og[:c].copy(), ol[:c].copy()), dG, dlam


# ----------------------------------------------------------------------------- solver drivers

#: the window of the solver's reduction: t_lo = tau_i / LO_DIV, t_hi = HI_MUL tau_i, with the
#: kernel tolerance REDUCE_TOL rtol (errors in K and t_i measured <= 0.1 of it, tests)
LO_DIV, HI_MUL, REDUCE_TOL = 8.0, 2.0, 1.0
#: :func:`_tau_estimate` over tau_i: 1.04-1.83 over the tests' scenes; t_lo is taken from
#: the estimate divided by this (and t_hi from the estimate)
TAU_HIGH = 1.6
#: a reduced solve is redone on its own tau_i when that falls outside the window assumed
#: by more than this factor
WINDOW_SLACK = 1.5


@njit(cache=True, error_model="numpy")
def _tau_estimate(g, lk, tau_h):
    """tau_i of Hertz's impact (tau_h, modulus g_inf = 1) with the kernel at the impact time,
    tau = tau_h g(tau)^(-2/5), g(t) = 1 + sum g_k exp(-t/l_k) (a few fixed-point steps)."""
    tau = tau_h
    for _ in range(8):
        gs = 1.0
        for k in range(lk.size):
            a = tau / lk[k]
            if a < 40.0:
                gs += g[k] * math.exp(-a)
        tau = tau_h * gs ** -0.4
    return tau


@njit(cache=True, error_model="numpy")
def _window(g, lk, tau_h):
    """The solver's first window (t_lo, t_hi) for the dimensionless series (g, lk), from
    :func:`_tau_estimate`."""
    tau = _tau_estimate(g, lk, tau_h)
    return tau / (TAU_HIGH * LO_DIV), HI_MUL * tau


def window_holds(lo: float, hi: float, tau_i: float) -> bool:
    """Whether the window (lo, hi) a reduced solve assumed covers the tau_i it found (up to
    WINDOW_SLACK)."""
    return lo <= WINDOW_SLACK * tau_i / LO_DIV and hi >= HI_MUL * tau_i / WINDOW_SLACK


def widened(lo: float, hi: float, tau_i: float) -> tuple[float, float]:
    """The window (lo, hi) widened to cover ``tau_i``."""
    return min(lo, tau_i / LO_DIV), max(hi, HI_MUL * tau_i)
