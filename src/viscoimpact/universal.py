"""The universal curve as a fast interpolant: K(s), tau_i(1, s), s(beta), K(beta).

K and g1^{2/5} tau_i depend on (g1, g2) only through s = g2/g1^{3/5} (text after Eq. 9).
``ln K`` and ``ln tau_i(1, s)`` are smooth in ``x = ln s``; both are interpolated piecewise by
Chebyshev polynomials on ``S_RANGE`` from solver runs at the Chebyshev nodes, built once per
process on first use (about 0.05 s).  The inverse ``x(ln beta)``, with
``ln beta = x - ln tau_i(1, s)``, is interpolated the same way, its nodes found by Newton
iteration on the forward interpolant.  Outside ``S_RANGE`` every function falls back to the
solver: it never extrapolates.  The relative error in K and tau_i, certified by the tests at
off-node points against the solver, is below ``INTERP_RTOL``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit
from numpy.polynomial import chebyshev as C
from scipy.optimize import brentq

from .asymptotics import k_large_beta, k_small_beta
from .checks import bounded, real_array, real_scalar
from .model import DEFAULT_RTOL, solve_impact

S_RANGE = (1e-6, 1e6)
#: certified bound of the interpolant's relative error in K and tau_i over S_RANGE
INTERP_RTOL = 1e-11
#: K closer to 1 than this (1 - K < K_ELASTIC_GAP) is refused by the inversions s(K): the
#: solver's K carries an absolute error of a few 1e-16 at s -> 0 (K(s -> 0) = 1 - 4.4e-16), so
#: s = (1 - K)/3.46 would be mostly rounding error below it (relative error ~4e-4 at the gap)
K_ELASTIC_GAP = 1e-12
#: smallest K the inversions s(K) accept: K(s) ~ s^(-10/3) (Eq. 12) reaches it near s = 1e24,
#: well inside the solver's S_MAX
K_MIN = 1e-80
#: bound on the bracket expansions of the inversions (each step moves ln s by 2 or 4)
_MAX_BRACKET = 64
_PIECES = 48
_DEG = 16


@njit(cache=True)
def _cheb_eval(x, a, h, coef, out):
    n = coef.shape[0]
    deg = coef.shape[1] - 1
    for i in range(x.size):
        j = int((x[i] - a) / h)
        if j < 0:
            j = 0
        elif j >= n:
            j = n - 1
        t = 2.0 * (x[i] - (a + j * h)) / h - 1.0
        b1 = 0.0
        b2 = 0.0
        for k in range(deg, 0, -1):
            b0 = coef[j, k] + 2.0 * t * b1 - b2
            b2 = b1
            b1 = b0
        out[i] = coef[j, 0] + t * b1 - b2


class _Piecewise:
    """Piecewise Chebyshev interpolant on equal pieces of [a, b]."""

    def __init__(self, f, a: float, b: float, pieces: int, deg: int):
        self.a, self.b, self.h = a, b, (b - a) / pieces
        nodes = np.cos(np.pi * (np.arange(deg + 1) + 0.5) / (deg + 1))
        left = a + self.h * np.arange(pieces)
        xs = left[:, None] + 0.5 * self.h * (nodes[None, :] + 1.0)
        ys = f(xs.ravel()).reshape(xs.shape)
        self.coef = np.ascontiguousarray(
            np.array([C.chebfit(nodes, ys[j], deg) for j in range(pieces)])
        )

    def __call__(self, x: np.ndarray) -> np.ndarray:
        x = np.ascontiguousarray(x, dtype=float).ravel()
        out = np.empty(x.size)
        _cheb_eval(x, self.a, self.h, self.coef, out)
        return out


_CACHE: dict[str, _Piecewise] = {}


def _interpolants() -> dict[str, _Piecewise]:
    if not _CACHE:
        lo, hi = np.log(S_RANGE[0]), np.log(S_RANGE[1])

        def lnk(x):
            return np.log(solve_impact(1.0, np.exp(x)).K)

        def lntau(x):
            return np.log(solve_impact(1.0, np.exp(x)).tau_i)

        _CACHE["lnK"] = _Piecewise(lnk, lo, hi, _PIECES, _DEG)
        _CACHE["lntau"] = tau = _Piecewise(lntau, lo, hi, _PIECES, _DEG)

        def x_of_lnbeta(lb):
            # Newton on ln beta = x - ln tau(x), with the forward interpolant
            x = np.clip(lb + np.log(3.2), lo, hi)
            dx = 1e-6
            for _ in range(60):
                f = x - tau(x) - lb
                d = 1.0 - (tau(x + dx) - tau(x - dx)) / (2 * dx)
                step = f / d
                x = np.clip(x - step, lo, hi)
                if np.max(np.abs(step)) < 1e-15 * max(1.0, np.max(np.abs(x))):
                    break
            return x

        lb_lo = lo - tau(np.array([lo]))[0]
        lb_hi = hi - tau(np.array([hi]))[0]
        _CACHE["x_of_lnbeta"] = _Piecewise(x_of_lnbeta, lb_lo, lb_hi, _PIECES, _DEG)
    return _CACHE


def _s_array(s) -> np.ndarray:
    return bounded("s", s, 0.0)


def _inside(a: np.ndarray) -> np.ndarray:
    return (a >= S_RANGE[0]) & (a <= S_RANGE[1])


def _of_s(s, table: str, field: str) -> np.ndarray:
    """exp of interpolant ``table`` in ln s inside S_RANGE, the solver's ``field`` outside."""
    a = _s_array(s)
    out = np.empty(a.shape)
    inside = _inside(a)
    out[inside] = np.exp(_interpolants()[table](np.log(a[inside])))
    if np.any(~inside):
        out[~inside] = getattr(solve_impact(1.0, a[~inside]), field)
    return out


def k_of_s(s) -> np.ndarray:
    """K(s) of the universal curve, s = g2/g1^{3/5} (interpolant; solver outside S_RANGE)."""
    return _of_s(s, "lnK", "K")


def tau_i_of_s(s) -> np.ndarray:
    """tau_i(1, s) = g1^{2/5} tau_i(g1, g2) (interpolant; solver outside S_RANGE)."""
    return _of_s(s, "lntau", "tau_i")


def beta_range() -> tuple[float, float]:
    """The beta interval that S_RANGE maps onto (where s_of_beta interpolates)."""
    p = _interpolants()["x_of_lnbeta"]
    return float(np.exp(p.a)), float(np.exp(p.b))


def s_of_beta(beta) -> np.ndarray:
    """s with beta(s) = s/tau_i(1, s) = beta (interpolant; Newton on the solver outside)."""
    b = bounded("beta", beta, 0.0, low_open=True)
    lo, hi = beta_range()
    out = np.empty(b.shape)
    inside = (b >= lo) & (b <= hi)
    out[inside] = np.exp(_interpolants()["x_of_lnbeta"](np.log(b[inside])))
    if np.any(~inside):
        out[~inside] = s_of_beta_exact(b[~inside])
    return out


def k_of_beta(beta) -> np.ndarray:
    """K(beta), the universal restitution curve of Fig. 2."""
    return k_of_s(s_of_beta(beta))


def _lnmlnk(x: np.ndarray) -> np.ndarray:
    # ln(-ln K) on the interpolant: close to linear in x = ln s at both ends (1 - K ~ c1 s,
    # K ~ s^(-10/3)), so Newton on it is well conditioned even where K is near 1
    return np.log(-_interpolants()["lnK"](x))


def _s_of_k_solver(k: float) -> float:
    """s with K(1, s) = k by brentq in ln s on the solver itself (outside S_RANGE)."""
    target = np.log(-np.log(k))

    def f(x: float) -> float:
        return float(np.log(-np.log(solve_impact(1.0, np.exp(x)).K))) - target

    lo = hi = float(np.log(-np.log(k) / 3.46))  # 1 - K ~ 3.46 s for small s
    for _ in range(_MAX_BRACKET):
        if f(lo) <= 0:
            break
        lo -= 2.0
    else:
        raise ValueError(f"K = {k!r}: no s brackets it (the solver's K stays below it)")
    for _ in range(_MAX_BRACKET):
        if f(hi) >= 0:
            break
        hi += 2.0
    else:
        raise ValueError(f"K = {k!r}: no s brackets it (the solver's K stays above it)")
    return float(np.exp(brentq(f, lo, hi, xtol=1e-14, rtol=1e-15)))


def _k_array(K) -> np.ndarray:
    """K as a float array after the checks of the inversions s(K), naming the value."""
    k = real_array("K", K)
    bad = ~np.isfinite(k) | (k <= 0) | (k > 1)
    if np.any(bad):
        raise ValueError(f"K must lie in (0, 1]; got {k[bad].ravel()[0]!r}")
    near1 = (k < 1.0) & (k > 1.0 - K_ELASTIC_GAP)
    if np.any(near1):
        raise ValueError(
            f"K = {k[near1].ravel()[0]!r} is within {K_ELASTIC_GAP:g} of 1: the solver cannot "
            "tell it from an elastic impact (s = 0); give K = 1 if it is one"
        )
    low = k < K_MIN
    if np.any(low):
        raise ValueError(f"K = {k[low].ravel()[0]!r} is below K_MIN = {K_MIN:g} (s > 1e24 on the "
                         "universal curve): use Eq. (12) directly")
    return k


def monotone_root(f, target, lo: float, hi: float, n_grid: int = 385) -> np.ndarray:
    """x in [lo, hi] with f(x) = target for a smooth increasing vectorised ``f``: the inverse
    of every curve of the universal model (:func:`s_of_k`, the self-consistent duration of
    Eq. (14) under Eq. (10) in :mod:`viscoimpact.measurements.fit`).

    Start from linear interpolation on ``n_grid`` points of [lo, hi], then Newton with a
    central-difference slope (step 1e-7), kept inside the bracket that each residual's sign
    narrows (bisection where a Newton step leaves it), until every step is below 1e-14.  A
    target outside [f(lo), f(hi)] converges to the nearer end."""
    target = np.asarray(target, float)
    grid = np.linspace(lo, hi, int(n_grid))
    x = np.interp(target, f(grid), grid)
    a, b = np.full(x.shape, float(lo)), np.full(x.shape, float(hi))
    dx = 1e-7
    for _ in range(60):
        r = f(x) - target
        a = np.where(r < 0, x, a)
        b = np.where(r > 0, x, b)
        d = (f(x + dx) - f(x - dx)) / (2 * dx)
        xn = x - r / d
        bad = ~((xn > a) & (xn < b))
        xn[bad] = 0.5 * (a[bad] + b[bad])
        step = np.abs(xn - x)
        x = xn
        if np.max(step, initial=0.0) < 1e-14:
            break
    return x


def s_of_k(K) -> np.ndarray:
    """s = g2/g1^{3/5} with K(1, s) = K, the inverse of the monotone universal K(s).

    Inside the interpolant's K range: bracketed Newton in ``x = ln s`` on ``ln(-ln K(x))`` of the
    interpolant; outside it brentq on the solver.  ``K = 1`` gives ``s = 0`` (elastic).  The
    residual |K(1, s) - K| / K stays below INTERP_RTOL; the relative error in s is that divided
    by |d ln K / d ln s| (about 1 - K for K near 1), i.e. at most ~4e-10 at s = 1e-6.
    """
    k = _k_array(K)
    p = _interpolants()["lnK"]
    out = np.zeros(k.shape)
    k_hi = float(np.exp(p(np.array([p.a]))[0]))  # K at s = S_RANGE[0]
    k_lo = float(np.exp(p(np.array([p.b]))[0]))  # K at s = S_RANGE[1]
    inside = (k >= k_lo) & (k <= k_hi)
    outside = ~inside & (k < 1.0)
    if np.any(inside):
        out[inside] = np.exp(monotone_root(_lnmlnk, np.log(-np.log(k[inside])), p.a, p.b,
                                           8 * p.coef.shape[0] + 1))
    if np.any(outside):
        out[outside] = np.vectorize(_s_of_k_solver, otypes=[float])(k[outside])
    return out


# --- exact: the solver itself, no interpolant ------------------------------------------------

_LS_TABLE = np.linspace(np.log(1e-9), np.log(1e9), 181)


def _log_beta(log_s: np.ndarray, rtol: float) -> np.ndarray:
    r = solve_impact(1.0, np.exp(log_s), rtol=rtol)
    return np.log(r.beta)


def s_of_beta_exact(beta, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """s = g2/g1^{3/5} at which the solver gives ``beta``: Newton on log beta(log s).

    beta must lie in the range covered by s in [1e-9, 1e9] (about 3e-10 to 1e10).
    """
    b = real_array("beta", beta)
    lb_table = _log_beta(_LS_TABLE, rtol)
    lb = np.log(b)
    if not np.all(np.isfinite(lb)) or np.any(lb < lb_table[0]) or np.any(lb > lb_table[-1]):
        raise ValueError(
            f"beta must lie in [{np.exp(lb_table[0]):.3g}, {np.exp(lb_table[-1]):.3g}]"
        )
    x = np.interp(lb, lb_table, _LS_TABLE)
    dx = 1e-5
    for _ in range(8):
        f = _log_beta(x, rtol) - lb
        d = (_log_beta(x + dx, rtol) - _log_beta(x - dx, rtol)) / (2 * dx)
        step = f / d
        x = x - step
        if np.all(np.abs(step) < 1e-15 * np.maximum(1.0, np.abs(x))):
            break
    return np.exp(x)


def k_of_beta_exact(beta, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """K(beta) by the solver at s = s_of_beta_exact(beta) (the universal curve, Fig. 2)."""
    return solve_impact(1.0, s_of_beta_exact(beta, rtol), rtol=rtol).K


def beta_of_k_exact(k: float, rtol: float = DEFAULT_RTOL) -> float:
    """beta at which the universal curve has restitution coefficient ``k`` (0 < k < 1)."""
    k = real_scalar("k", k, 0.0, 1.0, low_open=True, high_open=True)

    def f(ls):
        return float(solve_impact(1.0, np.exp(ls), rtol=rtol).K) - k
    ls = brentq(f, np.log(1e-12), np.log(1e9), xtol=1e-14, rtol=1e-15)
    return float(solve_impact(1.0, np.exp(ls), rtol=rtol).beta)


def _crossing(err, lo: float, hi: float, tol: float) -> float:
    """beta in [lo, hi] where the relative error crosses ``tol`` (bisection in log beta)."""
    return float(np.exp(brentq(lambda lb: err(np.exp(lb)) - tol, np.log(lo), np.log(hi),
                               xtol=1e-12, rtol=1e-12)))


def _rel_err(asym, rtol: float):
    def err(b):
        ka = float(asym(b))
        k = float(k_of_beta_exact(np.array([b]), rtol)[0])
        return abs(ka - k) / k if np.isfinite(ka) else np.inf

    return err


_SCAN = np.logspace(-8, 9, 69)


def validity_edges(tolerance: float, rtol: float = DEFAULT_RTOL) -> tuple[float, float]:
    """Edges of the beta ranges in which Eq. (11) and Eq. (12) are within ``tolerance`` in K.

    Returns ``(beta_small_max, beta_large_min)``: Eq. (11) is within tolerance on
    ``(0, beta_small_max]`` and Eq. (12) on ``[beta_large_min, inf)`` (the largest such intervals
    reaching the asymptotic ends).  A scan over beta in [1e-8, 1e9] brackets each edge, which is
    then located to 1e-12 by root-finding on the solver; ``inf`` where (12) misses the tolerance
    over the whole scan, ``0`` where (11) does.
    """
    tolerance = real_scalar("tolerance", tolerance, 0.0, 1.0, low_open=True, high_open=True)
    k = solve_impact(1.0, s_of_beta_exact(_SCAN, rtol), rtol=rtol).K
    with np.errstate(invalid="ignore"):
        e_small = np.abs(k_small_beta(_SCAN) - k) / k
        e_large = np.abs(k_large_beta(_SCAN) - k) / k
    bad = np.flatnonzero(~(e_small <= tolerance))
    if bad[0] == 0:
        b_small = 0.0
    else:
        b_small = _crossing(_rel_err(k_small_beta, rtol), _SCAN[bad[0] - 1], _SCAN[bad[0]],
                            tolerance)
    bad = np.flatnonzero(~(e_large <= tolerance))
    if bad[-1] == _SCAN.size - 1:
        b_large = np.inf
    else:
        b_large = _crossing(_rel_err(k_large_beta, rtol), _SCAN[bad[-1]], _SCAN[bad[-1] + 1],
                            tolerance)
    return b_small, b_large


#: names of the models that :func:`k_to_tolerance` may serve a point with, by code
MODELS = ("eq11", "eq12", "interpolant", "solver")
#: relative error bound of the solver at its default tolerance (tests/unit/test_accuracy.py)
SOLVER_ERROR_BOUND = 1e-12


@lru_cache(maxsize=64)
def _edges(tol: float, rtol: float) -> tuple[float, float]:
    return validity_edges(tol, rtol)


def k_to_tolerance(beta, tol: float, rtol: float = DEFAULT_RTOL) -> dict[str, np.ndarray]:
    """K(beta) from the cheapest model whose error is within ``tol``; records which served.

    Eq. (11) serves beta up to, and Eq. (12) beta from, the measured edges where their relative
    error in K reaches ``tol`` (:func:`validity_edges`, solver at ``rtol``); the interpolant serves
    the rest when ``tol >= INTERP_RTOL``, the solver otherwise or outside the interpolant.
    Returns ``K``, ``model`` (codes into ``MODELS``) and ``bound`` (relative error bound).
    """
    tol = real_scalar("tol", tol, 0.0, 1.0, low_open=True, high_open=True)
    b = bounded("beta", beta, 0.0, low_open=True)
    b_small, b_large = _edges(float(tol), float(rtol))
    lo, hi = beta_range()
    model = np.full(b.shape, 3, dtype=np.int8)
    model[(b >= lo) & (b <= hi) & (tol >= INTERP_RTOL)] = 2
    model[b <= b_small] = 0
    model[b >= b_large] = 1
    K = np.empty(b.shape)
    bound = np.empty(b.shape)
    for code, f, err in (
        (0, k_small_beta, tol),
        (1, k_large_beta, tol),
        (2, k_of_beta, INTERP_RTOL),
        (3, lambda x: solve_impact(1.0, s_of_beta_exact(x, rtol), rtol=rtol).K,
         SOLVER_ERROR_BOUND),
    ):
        m = model == code
        if np.any(m):
            K[m] = f(b[m])
            bound[m] = err
    return {"K": K, "model": model, "bound": bound}
