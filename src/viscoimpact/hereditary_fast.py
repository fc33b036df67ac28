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

Sensitivities (:func:`hereditary_sensitivities`, issue 23): dK/dG_k and dt_i/dG_k for every
Prony weight and for g_inf, by forward differences of this solver in one compiled loop (the
scales and l_k shared by the modes + 2 solves of each impact): ~1e-3 relative at rtol 1e-6
against central differences at rtol 1e-11 and of the Radau reference.  A tangent propagated
with the solution would cost ~2-3 solves instead of modes + 2; not done (the stage-2 history
terms make it long).

Steps are controlled by an embedded quadrature (the Lobatto rule without its middle node) on
``u`` and ``y`` in absolute terms (both are O(1)); ``rtol`` is that local tolerance.  Events
(``u = 0``, ``zeta = y_m``) are roots of the step polynomials, refined by re-solving the step
until they fall on its end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import _numba_cache
from .hereditary import HereditaryResult, Prony
from .scales import scales as _scales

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


@njit(cache=True, error_model="numpy")
def _jvals(w, ew, s, out):
    """out[m] = int_0^1 exp(-w (1 - t)) t^m dt, m < s (w >= 0, ew = exp(-w)): the positive
    series e^{-w} sum_n w^n / (n! (m + n + 1)) for w < 1, else the upward recurrence
    J_m = (1 - m J_{m-1})/w (error growth at most (s-1)! there)."""
    if w < 1.0:
        for m in range(s):
            out[m] = 0.0
        term = 1.0
        for n in range(40):
            for m in range(s):
                out[m] += term * _RECIP[m + n + 1]
            term *= w * _RECIP[n + 1]
            if term < 1e-17:
                break
        for m in range(s):
            out[m] *= ew
    else:
        rw = 1.0 / w
        out[0] = (1.0 - ew) * rw
        for m in range(1, s):
            out[m] = (1.0 - m * out[m - 1]) * rw


@njit(cache=True, error_model="numpy")
def _ivals(z, ez, s, out):
    """out[m] = int_0^1 exp(-z t) t^m dt, m < s (z >= 0, ez = exp(-z)): the alternating
    series sum_n (-z)^n / (n! (m + n + 1)) for z < 1, else I_m = (m I_{m-1} - e^{-z})/z."""
    if z < 1.0:
        for m in range(s):
            out[m] = 0.0
        term = 1.0
        for n in range(40):
            for m in range(s):
                out[m] += term * _RECIP[m + n + 1]
            term *= -z * _RECIP[n + 1]
            if abs(term) < 1e-17:
                break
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
    S[:, :] = 0.0
    cX[:] = 0.0
    for k in range(n):
        for i in range(1, s):
            w = C[i] * h / lk[k]
            e = math.exp(-w)
            ew[i, k] = e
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


# ----------------------------------------------------------------------------- stage 1


@njit(cache=True, error_model="numpy")
def _newton1(h, ua, ya, fa, pa, u, y, f, phi, A, cX, Wt):
    """Collocation equations of a stage-1 step for the node values u[1:], from the guess in
    u; fills y, f, phi.  Returns True on convergence."""
    s = u.size
    ns = s - 1
    J = np.empty((ns, ns))
    res = np.empty(ns)
    sy = np.empty(s)
    dphi = np.empty((ns, ns))
    df = np.empty((ns, ns))
    u[0] = ua
    y[0] = ya
    f[0] = fa
    phi[0] = pa
    for it in range(NEWTON_MAXITER + 1):
        for i in range(1, s):
            acc = 0.0
            for j in range(s):
                acc += A[i, j] * u[j]
            y[i] = ya + h * acc
            sy[i] = math.sqrt(max(y[i], 1e-300))
            phi[i] = 1.5 * sy[i] * u[i]
        for i in range(1, s):
            acc = 0.0
            for j in range(s):
                acc += Wt[i, j] * phi[j]
            f[i] = sy[i] ** 3 + cX[i] + acc
        step = 0.0
        for i in range(1, s):
            acc = 0.0
            for j in range(s):
                acc += A[i, j] * f[j]
            res[i - 1] = u[i] - ua + h * acc
        if it == NEWTON_MAXITER:
            break
        for j in range(1, s):
            for m in range(1, s):
                dphi[j - 1, m - 1] = 0.75 * u[j] / sy[j] * h * A[j, m]
            dphi[j - 1, j - 1] += 1.5 * sy[j]
        for i in range(1, s):
            for m in range(1, s):
                acc = 1.5 * sy[i] * h * A[i, m]
                for j in range(1, s):
                    acc += Wt[i, j] * dphi[j - 1, m - 1]
                df[i - 1, m - 1] = acc
        for i in range(1, s):
            for m in range(1, s):
                acc = 0.0
                for j in range(1, s):
                    acc += A[i, j] * df[j - 1, m - 1]
                J[i - 1, m - 1] = h * acc
            J[i - 1, i - 1] += 1.0
        du = _solve(J, res)
        for i in range(1, s):
            u[i] -= du[i - 1]
            step = max(step, abs(du[i - 1]))
        if not np.all(np.isfinite(du)):
            return False
        if step < NEWTON_TOL:
            # one more evaluation so that y, f, phi belong to the final u
            for i in range(1, s):
                acc = 0.0
                for j in range(s):
                    acc += A[i, j] * u[j]
                y[i] = ya + h * acc
                sy[i] = math.sqrt(max(y[i], 1e-300))
                phi[i] = 1.5 * sy[i] * u[i]
            for i in range(1, s):
                acc = 0.0
                for j in range(s):
                    acc += Wt[i, j] * phi[j]
                f[i] = sy[i] ** 3 + cX[i] + acc
            return True
    return False


@njit(cache=True, error_model="numpy")
def _stage1(g, lk, tol, C, A, E, LC, LB, P, kn_tau, kn_R, st_h, st_beta, st_gamma):
    """Loading from u = 1 to u = 0.  Fills the knots (kn_tau[j], kn_R[j, k]) and the step
    polynomials (st_h, st_beta: u_L(tau_{j+1} - r h_j) = sum beta_m r^m, st_gamma: the same
    for phi).  Returns (number of steps, y_m, status, attempts)."""
    s = C.size
    n = lk.size
    S = np.zeros((s, s))
    Wt = np.zeros((s, s))
    cX = np.zeros(s)
    ew = np.zeros((s, n))
    Jend = np.zeros((n, s))
    jtmp = np.zeros(s)
    u = np.zeros(s)
    y = np.zeros(s)
    f = np.zeros(s)
    phi = np.zeros(s)
    up = np.zeros(s)
    R = np.zeros(n)
    tau, ya, ua, fa, pa = 0.0, 0.0, 1.0, 0.0, 0.0
    kn_tau[0] = 0.0
    kn_R[0, :] = 0.0
    h = min(1e-2, tol ** (2.0 / 3.0))
    hprev = 0.0
    nst = 0
    final = False
    attempts = 0
    while attempts < MAX_STEPS:
        attempts += 1
        if nst >= st_h.size:
            return nst, ya, _FULL, attempts
        _operator(h, lk, g, R, C, LC, S, Wt, cX, ew, Jend, jtmp)
        for i in range(s):
            u[i] = ua if nst == 0 else _lagrange(up, LC, 1.0 + C[i] * h / hprev)
        if not _newton1(h, ua, ya, fa, pa, u, y, f, phi, A, cX, Wt):
            h *= 0.5
            final = False
            continue
        eu = 0.0
        ey = 0.0
        for j in range(s):
            eu += E[j] * f[j]
            ey += E[j] * u[j]
        err = h * max(abs(eu), abs(ey)) / tol
        if err > 1.0 and not final:
            h *= max(0.2, 0.9 * err ** (-1.0 / P))
            continue
        if u[s - 1] < -EVENT_TOL:  # u = 0 inside the step: land on it
            lo = 0.0
            t = _root01(u, 0.0, LC, lo, 1.0)
            h *= max(t, 1e-3)
            final = True
            continue
        if final and u[s - 1] > EVENT_TOL:  # landed short: extend to the root
            hi = 1.0
            while _lagrange(u, LC, hi) > 0.0 and hi < 8.0:
                hi *= 1.25
            h *= _root01(u, 0.0, LC, 1.0, hi)
            continue
        # accept
        _update_memory(h, g, R, phi, LC, ew, Jend)
        st_h[nst] = h
        for m in range(s):
            bb = 0.0
            gg = 0.0
            for j in range(s):
                bb += u[j] * LB[j, m]
                gg += phi[j] * LB[j, m]
            st_beta[nst, m] = bb
            st_gamma[nst, m] = gg
        tau += h
        nst += 1
        kn_tau[nst] = tau
        kn_R[nst, :] = R
        ya, ua, fa, pa = y[s - 1], u[s - 1], f[s - 1], phi[s - 1]
        up[:] = u
        hprev = h
        if final or abs(ua) <= EVENT_TOL:
            return nst, ya, _OK, attempts
        h *= min(3.0, max(0.2, 0.9 * max(err, 1e-10) ** (-1.0 / P)))
    return nst, ya, _STEPS, attempts


# ----------------------------------------------------------------------------- stage 2


@njit(cache=True, error_model="numpy")
def _invert(zeta, nst, kn_Y, st_h, st_beta, jstart):
    """Loading step j and r in [0, 1] (tau_1 = tau_{j+1} - r h_j) with y_m - y_L(tau_1) =
    zeta; on the first step r may exceed 1 (extrapolation, tau_1 < 0, past detachment)."""
    s = st_beta.shape[1]
    if zeta <= 0.0:
        return nst - 1, 0.0
    j = min(max(jstart, 0), nst - 1)
    while j > 0 and zeta > kn_Y[j]:
        j -= 1
    while j < nst - 1 and zeta < kn_Y[j + 1]:
        j += 1
    target = zeta - kn_Y[j + 1]
    span = kn_Y[j] - kn_Y[j + 1]
    hj = st_h[j]
    lo, hi = 0.0, 1.0
    if j == 0 and target > span:
        hi = 4.0
    frac = target / span if span > 0 else 0.0
    r = math.sqrt(max(frac, 0.0)) if j == nst - 1 else frac
    r = min(max(r, lo), hi)
    for _ in range(60):
        p = 0.0
        dp = 0.0
        rp = 1.0
        for m in range(s):
            dp += st_beta[j, m] * rp
            rp *= r
            p += st_beta[j, m] * rp / (m + 1)
        res = hj * p - target
        if res > 0.0:
            hi = r
        else:
            lo = r
        dp *= hj
        rn = r - res / dp if dp > 0.0 else 0.5 * (lo + hi)
        if not (lo <= rn <= hi):
            rn = 0.5 * (lo + hi)
        if abs(rn - r) < 1e-16 + 1e-15 * r:
            r = rn
            break
        r = rn
    return j, r


@njit(cache=True, error_model="numpy")
def _history(tau, zeta, y_m, nst, kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta, st_gamma,
             g, lk, Ei, ej, jc, ivals, bsum, gsum):
    """Loading-history terms at stage-2 time tau and zeta = y_m - x^2: Lambda (memory part),
    the force f, G(tau - tau_1), x and the loading step used.  Ei[k] = exp(-(tau - tau_m)/
    l_k); ej caches exp(-(tau - tau_{j+1})/l_k) for the step jc[0]."""
    s = st_beta.shape[1]
    n = lk.size
    j, r = _invert(zeta, nst, kn_Y, st_h, st_beta, jc[0])
    if j != jc[0]:
        jc[0] = j
        for k in range(n):
            a = (tau - kn_tau[j + 1]) / lk[k]
            ej[k] = math.exp(-a) if a < SKIP else 0.0
    d = r * st_h[j]
    rp = 1.0
    for m in range(s):
        bsum[m] = st_beta[j, m] * rp
        rp *= r
    rp = 1.0
    for m in range(s):
        gsum[m] = st_gamma[j, m] * rp
        rp *= r
    x2 = y_m - zeta
    x = math.sqrt(x2) if x2 > 0.0 else 0.0
    lam = 0.0
    fm = 0.0
    G = 1.0
    for k in range(n):
        lam += Ei[k] * kn_gL[j + 1, k]
        if ej[k] == 0.0:
            continue
        z = d / lk[k]
        ez = math.exp(-z)
        _ivals(z, ez, s, ivals)
        sb = 0.0
        sg = 0.0
        for m in range(s):
            sb += bsum[m] * ivals[m]
            sg += gsum[m] * ivals[m]
        lam += g[k] * ej[k] * d * sb
        fm += ej[k] * (kn_R[j + 1, k] - g[k] * d * sg)
        G += g[k] * ej[k] * ez
    return lam, x * x * x + fm, G, x


@njit(cache=True, error_model="numpy")
def _newton2(h, tau_a, ua, ya, fa, za, y_m, u, y, f, zeta, Gs, A, cX, Wt, nst, kn_tau,
             kn_Y, kn_R, kn_gL, st_h, st_beta, st_gamma, g, lk, Ea, ew, C, ejc, jcs, ivals):
    """Collocation equations of a stage-2 step for u[1:], zeta[1:] from the guess in them;
    fills y, f, Gs.  Returns (converged, max |residual of Ting's condition|)."""
    s = u.size
    ns = s - 1
    n = lk.size
    J = np.zeros((2 * ns, 2 * ns))
    res = np.empty(2 * ns)
    xs = np.empty(s)
    Ei = np.empty(n)
    bsum = np.empty(s)
    gsum = np.empty(s)
    u[0] = ua
    y[0] = ya
    f[0] = fa
    zeta[0] = za
    cres = 0.0
    for it in range(NEWTON_MAXITER + 1):
        for i in range(1, s):
            acc = 0.0
            for j in range(s):
                acc += A[i, j] * u[j]
            y[i] = ya + h * acc
        cres = 0.0
        for i in range(1, s):
            for k in range(n):
                Ei[k] = Ea[k] * ew[i, k]
            jc = jcs[i:i + 1]
            lam, fi, G, x = _history(tau_a + C[i] * h, zeta[i], y_m, nst, kn_tau, kn_Y,
                                     kn_R, kn_gL, st_h, st_beta, st_gamma, g, lk, Ei,
                                     ejc[i], jc, ivals, bsum, gsum)
            f[i] = fi
            Gs[i] = G
            xs[i] = x
            acc = 0.0
            for j in range(s):
                acc += Wt[i, j] * u[j]
            res[ns + i - 1] = zeta[i] + lam - y_m + y[i] + cX[i] + acc
            cres = max(cres, abs(res[ns + i - 1]))
        for i in range(1, s):
            acc = 0.0
            for j in range(s):
                acc += A[i, j] * f[j]
            res[i - 1] = u[i] - ua + h * acc
        if it == NEWTON_MAXITER:
            break
        J[:, :] = 0.0
        for i in range(1, s):
            J[i - 1, i - 1] = 1.0
            J[ns + i - 1, ns + i - 1] = Gs[i]
            for m in range(1, s):
                J[i - 1, ns + m - 1] = -h * A[i, m] * 1.5 * xs[m] * Gs[m]
                J[ns + i - 1, m - 1] = h * A[i, m] + Wt[i, m]
        dz = _solve(J, res)
        if not np.all(np.isfinite(dz)):
            return False, cres
        step = 0.0
        for i in range(1, s):
            u[i] -= dz[i - 1]
            zeta[i] -= dz[ns + i - 1]
            step = max(step, abs(dz[i - 1]), abs(dz[ns + i - 1]) * Gs[i])
        if step < NEWTON_TOL:
            return True, cres
    return False, cres


@njit(cache=True, error_model="numpy")
def _stage2(g, lk, tol, y_m, f_m, tau_m, nst, kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta,
            st_gamma, C, A, E, LC, P, h):
    """Unloading from u = 0, zeta = 0 at tau_m to detachment zeta = y_m.
    Returns (tau_i, u_end, y_end, max constraint residual, steps, status, attempts)."""
    s = C.size
    n = lk.size
    S = np.zeros((s, s))
    Wt = np.zeros((s, s))
    cX = np.zeros(s)
    ew = np.zeros((s, n))
    Jend = np.zeros((n, s))
    jtmp = np.zeros(s)
    ivals = np.zeros(s)
    ejc = np.zeros((s, n))
    jcs = np.full(s, -1, dtype=np.int64)
    u = np.zeros(s)
    y = np.zeros(s)
    f = np.zeros(s)
    zeta = np.zeros(s)
    Gs = np.zeros(s)
    up = np.zeros(s)
    zp = np.zeros(s)
    gA = np.zeros(n)
    Ea = np.ones(n)
    tau, ua, ya, fa, za = tau_m, 0.0, y_m, f_m, 0.0
    hprev = 0.0
    steps = 0
    attempts = 0
    final = False
    cmax = 0.0
    while attempts < MAX_STEPS:
        attempts += 1
        _operator(h, lk, g, gA, C, LC, S, Wt, cX, ew, Jend, jtmp)
        jcs[:] = -1
        if steps == 0:
            for i in range(s):
                t = C[i] * h
                u[i] = -f_m * t
                acc = 0.0
                for j in range(s):
                    acc += Wt[i, j] * (-f_m * C[j] * h)
                rhs = 0.5 * f_m * t * t - acc
                Gg = 1.0
                for k in range(n):
                    Gg += g[k] * math.exp(-min(2.0 * t / lk[k], 700.0))
                zeta[i] = max(rhs, 0.0) / Gg
        else:
            for i in range(s):
                t = 1.0 + C[i] * h / hprev
                u[i] = _lagrange(up, LC, t)
                zeta[i] = _lagrange(zp, LC, t)
        ok, cres = _newton2(h, tau, ua, ya, fa, za, y_m, u, y, f, zeta, Gs, A, cX, Wt, nst,
                            kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta, st_gamma, g, lk, Ea,
                            ew, C, ejc, jcs, ivals)
        if not ok:
            h *= 0.5
            final = False
            continue
        eu = 0.0
        ey = 0.0
        for j in range(s):
            eu += E[j] * f[j]
            ey += E[j] * u[j]
        err = h * max(abs(eu), abs(ey)) / tol
        if err > 1.0 and not final:
            h *= max(0.2, 0.9 * err ** (-1.0 / P))
            continue
        if zeta[s - 1] > y_m * (1.0 + EVENT_TOL):  # detachment inside the step
            t = _root01(zeta, y_m, LC, 0.0, 1.0)
            h *= max(t, 1e-3)
            final = True
            continue
        if final and zeta[s - 1] < y_m * (1.0 - EVENT_TOL):
            hi = 1.0
            while _lagrange(zeta, LC, hi) < y_m and hi < 8.0:
                hi *= 1.25
            h *= _root01(zeta, y_m, LC, 1.0, hi)
            continue
        _update_memory(h, g, gA, u, LC, ew, Jend)
        for k in range(n):
            Ea[k] *= ew[s - 1, k]
        cmax = max(cmax, cres)
        tau += h
        steps += 1
        ua, ya, fa, za = u[s - 1], y[s - 1], f[s - 1], zeta[s - 1]
        up[:] = u
        zp[:] = zeta
        hprev = h
        if final or za >= y_m * (1.0 - EVENT_TOL):
            return tau, ua, ya, cmax, steps, _OK, attempts
        hn = h * min(3.0, max(0.2, 0.9 * max(err, 1e-10) ** (-1.0 / P)))
        # do not extrapolate far past detachment
        zpred = _lagrange(zp, LC, 1.0 + hn / h)
        if zpred > y_m:
            hi = 1.0 + hn / h
            tcross = _root01(zp, y_m, LC, 1.0, hi) if _lagrange(zp, LC, 1.0) < y_m else 1.0
            hn = max(h * (tcross - 1.0) * 1.02, 1e-6 * h)
        h = hn
    return tau, ua, ya, cmax, steps, _STEPS, attempts


@njit(cache=True, error_model="numpy")
def _history_tables(g, lk, nst, kn_tau, st_h, st_beta, kn_Y, kn_gL):
    """After stage 1: kn_Y[j] = y_m - y_L(tau_j) and kn_gL[j, k] = g_k int_{tau_j}^{tau_m}
    exp(-(tau_m - t)/l_k) u_L(t) dt, accumulated backwards from tau_m."""
    s = st_beta.shape[1]
    n = lk.size
    ivals = np.zeros(s)
    Eb = np.ones(n)
    kn_Y[nst] = 0.0
    kn_gL[nst, :] = 0.0
    for j in range(nst - 1, -1, -1):
        hj = st_h[j]
        acc = 0.0
        for m in range(s):
            acc += st_beta[j, m] / (m + 1)
        kn_Y[j] = kn_Y[j + 1] + hj * acc
        for k in range(n):
            z = hj / lk[k]
            ez = math.exp(-z)
            _ivals(z, ez, s, ivals)
            sb = 0.0
            for m in range(s):
                sb += st_beta[j, m] * ivals[m]
            kn_gL[j, k] = kn_gL[j + 1, k] + g[k] * Eb[k] * hj * sb
            Eb[k] *= ez


@njit(cache=True, error_model="numpy")
def _solve_one(g, lk, tol, C, A, E, LC, LB, P, out):
    """Both stages; out = [tau_m, y_m, tau_i, u_end, y_end, constraint, steps, status]."""
    s = C.size
    n = lk.size
    cap = _CAPACITY
    while True:
        kn_tau = np.empty(cap + 1)
        kn_R = np.empty((cap + 1, n))
        st_h = np.empty(cap)
        st_beta = np.empty((cap, s))
        st_gamma = np.empty((cap, s))
        nst, y_m, stat, _ = _stage1(g, lk, tol, C, A, E, LC, LB, P, kn_tau, kn_R, st_h,
                                    st_beta, st_gamma)
        if stat != _FULL:
            break
        if cap > MAX_STEPS:
            stat = _STEPS
            break
        cap *= 2
    out[0] = kn_tau[nst]
    out[1] = y_m
    out[7] = stat
    if stat != _OK:
        return
    # u_L(tau_m) = 0 exactly: the event was located to EVENT_TOL
    st_beta[nst - 1, 0] = 0.0
    kn_Y = np.zeros(nst + 1)
    kn_gL = np.zeros((nst + 1, n))
    _history_tables(g, lk, nst, kn_tau, st_h, st_beta, kn_Y, kn_gL)
    f_m = y_m**1.5
    for k in range(n):
        f_m += kn_R[nst, k]
    tau_i, ue, ye, cmax, st2, stat, _ = _stage2(g, lk, tol, y_m, f_m, kn_tau[nst], nst,
                                                kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta,
                                                st_gamma, C, A, E, LC, P,
                                                0.5 * st_h[max(nst - 2, 0)])
    out[2] = tau_i
    out[3] = ue
    out[4] = ye
    out[5] = cmax
    out[6] = nst + st2
    out[7] = stat


@njit(cache=True, error_model="numpy")
def _solve_many(g, lk_unit, t0, tol, C, A, E, LC, LB, P, out):
    """One Prony series, many impacts: impact i has l_k = lk_unit / t0[i]."""
    row = np.zeros(8)
    for i in range(t0.size):
        _solve_one(g, lk_unit / t0[i], tol, C, A, E, LC, LB, P, row)
        out[i, :] = row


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
    if np.any(~np.isfinite(G) | (G < 0)) or np.any(~np.isfinite(lam) | (lam <= 0)):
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


def solve_hereditary_fast(prony: Prony, M: float, R: float, U0: float, nu: float,
                          rtol: float = 1e-8) -> HereditaryResult:
    """Full hereditary impact, Eqs. (1)-(6), by exponential collocation (module docstring).

    The problem of :func:`viscoimpact.hereditary.solve_hereditary_reference`: a ball of mass M
    (kg) and radius ``R`` (m) at speed ``U0`` (m/s) on a viscoelastic half-space of Poisson
    ratio ``nu`` and relaxation modulus ``prony`` (Pa, s; an empty series is Hertz's elastic
    impact).  ``rtol``: local error tolerance of a step on the dimensionless u and y (in
    [1e-12, 1e-2]).  ``constraint`` of the result is the largest residual of Eq. (5) (Ting's
    form) at the collocation nodes relative to x_m^2 (held to the Newton tolerance);
    ``steps`` counts the accepted steps of both stages.
    """
    g_inf, G, lam = _check_common(prony, nu, rtol)
    for name, v in (("M", M), ("R", R), ("U0", U0)):
        if np.ndim(v) != 0:
            raise ValueError(f"{name} must be a scalar; got {v!r}")
        _check_positive(name, v)
    sc = _scales(g_inf, R, U0, nu, M=M)
    t0 = float(sc.t0)
    out = np.zeros(8)
    _solve_one(G / g_inf, lam / t0, float(rtol), _C, _A, _E, _LC, _LB, _P, out)
    if out[7] != _OK:
        raise _status_error(int(out[7]), "stage 1" if out[2] == 0 else "stage 2")
    return _result(out, t0, float(sc.h0), float(sc.a0))


def _result(out, t0, h0, a0) -> HereditaryResult:
    tau_m, y_m, tau_i, ue, ye, cmax, steps = (float(v) for v in out[:7])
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
                                rtol: float = 1e-8) -> HereditaryBatch:
    """:func:`solve_hereditary_fast` for arrays ``M`` (kg), ``R`` (m), ``U0`` (m/s) broadcast
    together, one Prony series and ``nu``; one compiled loop (one thread)."""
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


# ----------------------------------------------------------------------------- sensitivities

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
