"""Numerical building blocks of the fast hereditary solver (:mod:`viscoimpact.hereditary_fast`,
whose docstring gives the formulation and method): the Lobatto tables, the exact convolution
integrals of the memories, the step polynomials, a small dense linear solve, the one step-size
controller of both stages (:func:`_control`, :func:`_grow`) and the argument checks of the
public functions.  Numba kernels, cached on disk (:mod:`viscoimpact._numba_cache`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import _numba_cache
from .hereditary import Prony

_numba_cache.listen()  # a notice on stderr when these kernels compile

#: collocation nodes per step (Lobatto, both ends included): order 2 NODES - 2
NODES = 5
#: bound on the steps (accepted or not) of each stage: no input can hang the solver
MAX_STEPS = 20000
#: Newton iterations allowed per step before the step is halved
NEWTON_MAXITER = 12
#: Newton stops when the update is below this (absolute, in u and G zeta)
NEWTON_TOL = 1e-13
#: events are accepted within this (absolute) of the step end
EVENT_TOL = 1e-13
#: modes whose kernel has decayed by more than exp(-SKIP) are left out of a sum
SKIP = 40.0
#: accepted range of rtol
RTOL_RANGE = (1e-12, 1e-2)

#: loading steps stored at first; doubled (and stage 1 redone) when exceeded
_CAPACITY = 256

_OK, _STEPS, _NEWTON, _FULL = 0, 1, 2, 3


def _tables(s: int):
    """Lobatto nodes c, collocation matrix A, weights b, error weights e (b minus the rule
    without the middle node), Lagrange monomial coefficients LC (l_j(t) = sum LC[j,m] t^m) and
    reversed ones LB (l_j(1 - r) = sum LB[j,m] r^m), and the order of the error estimate."""
    inner = np.polynomial.legendre.Legendre.basis(s - 1).deriv().roots()
    c = np.concatenate([[0.0], 0.5 * (np.sort(inner) + 1.0), [1.0]])
    V = c[:, None] ** np.arange(s)[None, :]
    LC = np.linalg.inv(V).T
    A = np.array([[np.sum(LC[j] * c[i] ** (np.arange(s) + 1) / (np.arange(s) + 1))
                   for j in range(s)] for i in range(s)])
    b = A[-1].copy()
    keep = [j for j in range(s) if j != s // 2]
    ck = c[keep]
    Vk = ck[:, None] ** np.arange(s - 1)[None, :]
    bk = np.linalg.solve(Vk.T, 1.0 / (np.arange(s - 1) + 1))
    bhat = np.zeros(s)
    bhat[keep] = bk
    # degree integrated exactly by the reduced rule
    deg = s - 2
    while deg + 1 < 2 * s:
        m = deg + 1
        if abs(np.dot(bhat, c**m) - 1.0 / (m + 1)) > 1e-12:
            break
        deg = m
    LB = np.zeros((s, s))
    for j in range(s):
        for m in range(s):
            for q in range(m + 1):
                LB[j, q] += LC[j, m] * math.comb(m, q) * (-1.0) ** q
    return c, A, b, b - bhat, LC, LB, float(deg + 2)


_C, _A, _B, _E, _LC, _LB, _P = _tables(NODES)


#: 1/n, n = 0..63 (the series below multiply instead of dividing)
_RECIP = np.concatenate([[0.0], 1.0 / np.arange(1, 64)])


@njit(cache=True, error_model="numpy", inline="always")
def _series(x, s, out):
    """out[m] = sum_n x^n / (n! (m + n + 1)), m < s (|x| < 1), to 1e-17 in the terms."""
    for m in range(s):
        out[m] = 0.0
    term = 1.0
    for n in range(40):
        for m in range(s):
            out[m] += term * _RECIP[m + n + 1]
        term *= x * _RECIP[n + 1]
        if abs(term) < 1e-17:
            break


@njit(cache=True, error_model="numpy", inline="always")
def _series_top(x, m):
    """sum_n x^n / (n! (m + n + 1)) (|x| < 1), to 1e-17 in the terms."""
    acc = 0.0
    term = 1.0
    for n in range(40):
        acc += term * _RECIP[m + n + 1]
        term *= x * _RECIP[n + 1]
        if abs(term) < 1e-17:
            break
    return acc


@njit(cache=True, error_model="numpy")
def _jvals(w, ew, s, out):
    """out[m] = int_0^1 exp(-w (1 - t)) t^m dt, m < s (w >= 0, ew = exp(-w)): for w < 1 the
    positive series e^{-w} sum_n w^n / (n! (s + n)) for m = s - 1 and the downward recurrence
    J_{m-1} = (1 - w J_m)/m (stable there), else the upward recurrence J_m = (1 - m J_{m-1})/w
    (error growth at most (s-1)! there)."""
    if w < 1.0:
        out[s - 1] = ew * _series_top(w, s - 1)
        for m in range(s - 1, 0, -1):
            out[m - 1] = (1.0 - w * out[m]) * _RECIP[m]
    else:
        rw = 1.0 / w
        out[0] = (1.0 - ew) * rw
        for m in range(1, s):
            out[m] = (1.0 - m * out[m - 1]) * rw


@njit(cache=True, error_model="numpy")
def _ivals(z, ez, s, out):
    """out[m] = int_0^1 exp(-z t) t^m dt, m < s (z >= 0, ez = exp(-z)): for z < 1 the
    alternating series sum_n (-z)^n / (n! (s + n)) for m = s - 1 and the downward recurrence
    I_{m-1} = (z I_m + e^{-z})/m, else the upward one I_m = (m I_{m-1} - e^{-z})/z."""
    if z < 1.0:
        out[s - 1] = _series_top(-z, s - 1)
        for m in range(s - 1, 0, -1):
            out[m - 1] = (z * out[m] + ez) * _RECIP[m]
    else:
        rz = 1.0 / z
        out[0] = (1.0 - ez) * rz
        for m in range(1, s):
            out[m] = (m * out[m - 1] - ez) * rz


@njit(cache=True, error_model="numpy")
def _operator(h, lk, g, X, C, LC, S, Wt, cX, ew, Jend, jtmp):
    """Memory over a step of length h: for the nodes i >= 1, X_k(tau_i) = exp(-c_i h/l_k) X_k
    + g_k int exp(-(tau_i - t)/l_k) F(t) dt with F the polynomial through the node values F_j:
    sum_k X_k(tau_i) = cX[i] + sum_j Wt[i, j] F_j.  Keeps ew[i, k] = exp(-c_i h/l_k) and
    Jend[k] (the integrals at the step end) for the per-mode update."""
    s = C.size
    n = lk.size
    mid = s // 2
    S[:, :] = 0.0
    cX[:] = 0.0
    for k in range(n):
        r = h / lk[k]
        # exp(-c_i r): below the middle directly, above it by the symmetry c_i + c_{s-1-i} = 1
        if s % 2 == 1:
            em = math.exp(-C[mid] * r)
            ew[mid, k] = em
            ew[s - 1, k] = em * em
        else:
            ew[s - 1, k] = math.exp(-r)
        for i in range(1, s - 1):
            j = s - 1 - i
            if i < j:
                ew[i, k] = math.exp(-C[i] * r)
            elif i > j:
                ew[i, k] = ew[s - 1, k] / ew[j, k] if ew[j, k] > 0.0 else 0.0
        for i in range(1, s):
            w = C[i] * r
            e = ew[i, k]
            _jvals(w, e, s, jtmp)
            cX[i] += e * X[k]
            for m in range(s):
                S[i, m] += g[k] * jtmp[m]
            if i == s - 1:
                for m in range(s):
                    Jend[k, m] = jtmp[m]
    Wt[:, :] = 0.0
    for i in range(1, s):
        for j in range(s):
            acc = 0.0
            cp = C[i]
            for m in range(s):
                acc += LC[j, m] * cp * S[i, m]
                cp *= C[i]
            Wt[i, j] = h * acc


@njit(cache=True, error_model="numpy")
def _update_memory(h, g, X, F, LC, ew, Jend):
    """X_k at the step end from the node values F of the forcing (exact convolution)."""
    s = F.size
    a = np.zeros(s)
    for m in range(s):
        for j in range(s):
            a[m] += F[j] * LC[j, m]
    for k in range(X.size):
        acc = 0.0
        for m in range(s):
            acc += a[m] * Jend[k, m]
        X[k] = ew[s - 1, k] * X[k] + g[k] * h * acc


@njit(cache=True, error_model="numpy")
def _lagrange(vals, LC, t):
    """Polynomial through (c_j, vals_j) at t."""
    s = vals.size
    r = 0.0
    tp = 1.0
    for m in range(s):
        a = 0.0
        for j in range(s):
            a += vals[j] * LC[j, m]
        r += a * tp
        tp *= t
    return r


@njit(cache=True, error_model="numpy")
def _root01(vals, target, LC, lo, hi):
    """t in [lo, hi] where the polynomial through (c_j, vals_j) equals target (bisection +
    secant; the polynomial is monotone there)."""
    flo = _lagrange(vals, LC, lo) - target
    fhi = _lagrange(vals, LC, hi) - target
    if flo == 0.0:
        return lo
    if fhi == 0.0:
        return hi
    t = lo
    for _ in range(200):
        t = hi - fhi * (hi - lo) / (fhi - flo) if fhi != flo else 0.5 * (lo + hi)
        if not (lo < t < hi):
            t = 0.5 * (lo + hi)
        ft = _lagrange(vals, LC, t) - target
        if (ft < 0.0) == (flo < 0.0):
            lo, flo = t, ft
        else:
            hi, fhi = t, ft
        if hi - lo < 1e-15 or ft == 0.0:
            break
    return t


@njit(cache=True, error_model="numpy")
def _solve(A, b):
    """x = A^{-1} b by Gaussian elimination with partial pivoting (small dense A, which is
    overwritten; b too)."""
    n = b.size
    for c in range(n):
        p = c
        big = abs(A[c, c])
        for r in range(c + 1, n):
            if abs(A[r, c]) > big:
                big = abs(A[r, c])
                p = r
        if big == 0.0:
            return np.full(n, np.nan)
        if p != c:
            for q in range(c, n):
                A[c, q], A[p, q] = A[p, q], A[c, q]
            b[c], b[p] = b[p], b[c]
        inv = 1.0 / A[c, c]
        for r in range(c + 1, n):
            fac = A[r, c] * inv
            if fac != 0.0:
                for q in range(c + 1, n):
                    A[r, q] -= fac * A[c, q]
                b[r] -= fac * b[c]
    x = np.empty(n)
    for r in range(n - 1, -1, -1):
        acc = b[r]
        for q in range(r + 1, n):
            acc -= A[r, q] * x[q]
        x[r] = acc / A[r, r]
    return x


# ----------------------------------------------------------------------------- step control


@njit(cache=True, error_model="numpy", inline="always")
def _grow(err, P):
    """Factor of the next step after an accepted one of scaled error ``err``."""
    return min(5.0, max(0.2, 0.9 * max(err, 1e-10) ** (-1.0 / P)))


@njit(cache=True, error_model="numpy", inline="always")
def _control(ok, h, final, tol, E, f, u, ev, target, sign, cross, short, LC, P):
    """The step-size controller of both stages, after the Newton iteration of a step of
    length ``h`` (``ok``: it converged).  The error is the embedded quadrature (weights E) of
    du/dtau = -f and dy/dtau = u, in absolute terms over ``tol``.  The stage ends at the event
    ``ev = target`` with ``sign`` the direction ``ev`` moves in (+1 up, -1 down): the end value
    beyond ``cross`` means the event lies inside the step (land on it, ``final``); a ``final``
    step whose end stays before ``short`` is extended to the root.  Returns (accepted, h of
    the next attempt or the accepted h, final, scaled error)."""
    if not ok:
        return False, h * 0.5, False, 0.0
    s = u.size
    eu = 0.0
    ey = 0.0
    for j in range(s):
        eu += E[j] * f[j]
        ey += E[j] * u[j]
    err = h * max(abs(eu), abs(ey)) / tol
    if err > 1.0:
        return False, h * max(0.2, 0.9 * err ** (-1.0 / P)), False, err
    if sign * ev[s - 1] > sign * cross:
        t = _root01(ev, target, LC, 0.0, 1.0)
        return False, h * max(t, 1e-3), True, err
    if final and sign * ev[s - 1] < sign * short:
        hi = 1.0
        while sign * _lagrange(ev, LC, hi) < sign * target and hi < 8.0:
            hi *= 1.25
        return False, h * _root01(ev, target, LC, 1.0, hi), final, err
    return True, h, final, err


# ----------------------------------------------------------------------------- checks


@njit(cache=True)
def _series_ok(G, lam):
    """All G finite and >= 0, all lam finite and > 0 (one compiled pass)."""
    for k in range(G.size):
        if not (0.0 <= G[k] < np.inf and 0.0 < lam[k] < np.inf):
            return False
    return True


def _check_prony(prony) -> tuple[float, np.ndarray, np.ndarray]:
    if not isinstance(prony, Prony):
        raise ValueError(f"prony must be a viscoimpact.hereditary.Prony; got {prony!r}")
    g_inf = prony.g_inf
    G = np.asarray(prony.G, dtype=float)
    lam = np.asarray(prony.lam, dtype=float)
    if not (np.isfinite(g_inf) and g_inf > 0):
        raise ValueError(f"prony.g_inf must be finite and > 0; got {g_inf!r}")
    if G.ndim != 1 or G.shape != lam.shape:
        raise ValueError("prony.G and prony.lam must be 1-d arrays of the same length")
    if not _series_ok(G, lam):
        raise ValueError("prony: G must be >= 0 and lam > 0, all finite")
    return float(g_inf), G, lam


def _check_positive(name: str, v) -> np.ndarray:
    from .checks import bounded

    a = bounded(name, v, 0.0, low_open=True)  # real, finite and > 0 (viscoimpact.checks)
    if a.ndim > 1 or a.size == 0:
        raise ValueError(f"{name} must be finite and > 0; got {v!r}")
    return a


def _check_common(prony, nu, rtol) -> tuple[float, np.ndarray, np.ndarray]:
    out = _check_prony(prony)
    if not (isinstance(nu, (int, float, np.floating, np.integer)) and 0 <= nu < 1):
        raise ValueError(f"nu must lie in [0, 1); got {nu!r}")
    lo, hi = RTOL_RANGE
    if not (isinstance(rtol, (int, float, np.floating)) and lo <= rtol <= hi):
        raise ValueError(f"rtol must lie in [{lo:g}, {hi:g}]; got {rtol!r}")
    return out


def _status_error(stat: int, where: str) -> RuntimeError:
    why = {_STEPS: f"more than {MAX_STEPS} steps", _NEWTON: "Newton failure"}.get(stat, "?")
    return RuntimeError(f"solve_hereditary_fast: {where} did not finish ({why})")

