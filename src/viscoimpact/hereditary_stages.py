"""The two stages of the fast hereditary solver (:mod:`viscoimpact.hereditary_fast`, whose
docstring gives the formulation): one Newton iteration of the collocation equations for both
(:func:`_newton`; stage 1 solves for u at the nodes, stage 2 for u and zeta), the stage loops
sharing the step-size controller of :mod:`viscoimpact.hereditary_kernels`, the loading
history that stage 2 reads, and the compiled drivers of one and many impacts.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import _numba_cache
from .hereditary_kernels import (
    _CAPACITY,
    _FULL,
    _OK,
    _STEPS,
    EVENT_TOL,
    MAX_STEPS,
    NEWTON_MAXITER,
    NEWTON_TOL,
    SKIP,
    _control,
    _grow,
    _ivals,
    _lagrange,
    _operator,
    _root01,
    _solve,
    _update_memory,
)

_numba_cache.listen()  # a notice on stderr when these kernels compile


@njit(cache=True, error_model="numpy", inline="always")
def _workspace(s, n):
    """Arrays of one stage: the step operator's (S, Wt, cX, ew, Jend, jtmp) and the node
    values u, y, f and the previous step's u."""
    return (np.zeros((s, s)), np.zeros((s, s)), np.zeros(s), np.zeros((s, n)), np.zeros((n, s)),
            np.zeros(s), np.zeros(s), np.zeros(s), np.zeros(s), np.zeros(s))


# ----------------------------------------------------------------------------- Newton


@njit(cache=True, error_model="numpy", inline="always")
def _rowdot(M, i, v):
    """sum_j M[i, j] v[j], in the order of j."""
    acc = 0.0
    for j in range(v.size):
        acc += M[i, j] * v[j]
    return acc


@njit(cache=True, error_model="numpy", inline="always")
def _collocate(h, ya, A, u, y):
    """y at the nodes i >= 1 of a step from y(0) = ya and dy/dtau = u (Lobatto IIIA)."""
    s = u.size
    for i in range(1, s):
        acc = _rowdot(A, i, u)
        y[i] = ya + h * acc


@njit(cache=True, error_model="numpy", inline="always")
def _eval1(h, ya, u, y, f, phi, sy, A, cX, Wt):
    """Stage 1 at the node values u: y by collocation, phi = (3/2) x u, f = x^3 + memory."""
    s = u.size
    _collocate(h, ya, A, u, y)
    for i in range(1, s):
        sy[i] = math.sqrt(max(y[i], 1e-300))
        phi[i] = 1.5 * sy[i] * u[i]
    for i in range(1, s):
        acc = _rowdot(Wt, i, phi)
        f[i] = sy[i] ** 3 + cX[i] + acc


@njit(cache=True, error_model="numpy")
def _jac1(h, u, sy, A, Wt, J):
    """Jacobian of the stage-1 residuals with respect to u[1:]."""
    s = u.size
    ns = s - 1
    dphi = np.empty((ns, ns))
    df = np.empty((ns, ns))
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


@njit(cache=True, error_model="numpy")
def _newton(two, h, tau_a, ua, ya, fa, pa, za, y_m, u, y, f, phi, zeta, Gs, A, cX, Wt, nst,
            kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta, st_gamma, g, lk, Ea, ew, C, ejc, jcs,
            ivals):
    """Collocation equations of a step from the guess in the node values: stage 1 (``two``
    False) for u[1:], filling y, f, phi; stage 2 for u[1:] and zeta[1:] (Ting's condition
    with the loading history at tau_1), filling y, f, Gs.  The stage-2 arguments after
    ``nst`` are unused in stage 1.  Returns (converged, max |residual of Ting's condition|)."""
    s = u.size
    ns = s - 1
    n = lk.size
    nz = 2 * ns if two else ns
    J = np.zeros((nz, nz))
    res = np.empty(nz)
    sy = np.empty(s)  # stage 1: x at the nodes; stage 2: x too, from zeta
    m2 = s if two else 0  # stage 2's scratch only
    Ei = np.empty(n if two else 0)
    bsum = np.empty(m2)
    gsum = np.empty(m2)
    u[0] = ua
    y[0] = ya
    f[0] = fa
    phi[0] = pa
    zeta[0] = za
    cres = 0.0
    prev = np.inf
    for it in range(NEWTON_MAXITER + 1):
        if two:
            _collocate(h, ya, A, u, y)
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
                sy[i] = x
                acc = _rowdot(Wt, i, u)
                res[ns + i - 1] = zeta[i] + lam - y_m + y[i] + cX[i] + acc
                cres = max(cres, abs(res[ns + i - 1]))
        else:
            _eval1(h, ya, u, y, f, phi, sy, A, cX, Wt)
        for i in range(1, s):
            acc = _rowdot(A, i, f)
            res[i - 1] = u[i] - ua + h * acc
        if it == NEWTON_MAXITER:
            break
        if two:
            J[:, :] = 0.0
            for i in range(1, s):
                J[i - 1, i - 1] = 1.0
                J[ns + i - 1, ns + i - 1] = Gs[i]
                for m in range(1, s):
                    J[i - 1, ns + m - 1] = -h * A[i, m] * 1.5 * sy[m] * Gs[m]
                    J[ns + i - 1, m - 1] = h * A[i, m] + Wt[i, m]
        else:
            _jac1(h, u, sy, A, Wt, J)
        dz = _solve(J, res)
        if not np.all(np.isfinite(dz)):
            return False, cres
        step = 0.0
        for i in range(1, s):
            u[i] -= dz[i - 1]
            step = max(step, abs(dz[i - 1]))
            if two:
                zeta[i] -= dz[ns + i - 1]
                step = max(step, abs(dz[ns + i - 1]) * Gs[i])
        # converged, or the next update (quadratic convergence: step^2/prev) would be
        if step < NEWTON_TOL or (step < 100.0 * NEWTON_TOL and step * step < NEWTON_TOL * prev):
            if not two:  # y, f, phi of the final u
                _eval1(h, ya, u, y, f, phi, sy, A, cX, Wt)
            return True, cres
        prev = step
    return False, cres


# ----------------------------------------------------------------------------- stage 1


@njit(cache=True, error_model="numpy")
def _stage1(g, lk, tol, C, A, E, LC, LB, P, kn_tau, kn_R, st_h, st_beta, st_gamma, rec):
    """Loading from u = 1 to u = 0.  Fills the knots (kn_tau[j], kn_R[j, k]) and the step
    polynomials (st_h, st_beta: u_L(tau_{j+1} - r h_j) = sum beta_m r^m, st_gamma: the same
    for phi); when ``rec`` has rows, rec[j] = the node values u, y, phi, f of step j, then its
    memory operator Wt (for the sensitivities).  Returns (number of steps, y_m, status,
    attempts)."""
    s = C.size
    n = lk.size
    S, Wt, cX, ew, Jend, jtmp, u, y, f, up = _workspace(s, n)
    phi = np.zeros(s)
    R = np.zeros(n)
    # stage 2's arguments of _newton, unused here
    e1, e2, ei = np.zeros(1), np.zeros((1, 1)), np.zeros(1, dtype=np.int64)
    zd = np.zeros(s)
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
        ok, _ = _newton(False, h, tau, ua, ya, fa, pa, 0.0, 0.0, u, y, f, phi, zd, zd, A,
                        cX, Wt, nst, kn_tau, e1, kn_R, e2, st_h, st_beta, st_gamma, g, lk, e1,
                        ew, C, e2, ei, e1)
        accept, h, final, err = _control(ok, h, final, tol, E, f, u, u, 0.0, -1.0,
                                         -EVENT_TOL, EVENT_TOL, LC, P)
        if not accept:
            continue
        _update_memory(h, g, R, phi, LC, ew, Jend)
        st_h[nst] = h
        if rec.shape[0] > 0:
            rec[nst, 0, :] = u
            rec[nst, 1, :] = y
            rec[nst, 2, :] = phi
            rec[nst, 3, :] = f
            rec[nst, 4:, :] = Wt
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
        h *= _grow(err, P)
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
def _stage2(g, lk, tol, y_m, f_m, tau_m, nst, kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta,
            st_gamma, C, A, E, LC, P, h, record, rec):
    """Unloading from u = 0, zeta = 0 at tau_m to detachment zeta = y_m; when ``record``,
    rec[j] = h, then the node values u, y, zeta, f of step j, then its memory operator Wt
    (status _FULL when rec is too short).  Returns (tau_i, u_end, y_end, max constraint
    residual, steps, status, attempts)."""
    s = C.size
    n = lk.size
    S, Wt, cX, ew, Jend, jtmp, u, y, f, up = _workspace(s, n)
    ivals = np.zeros(s)
    ejc = np.zeros((s, n))
    jcs = np.full(s, -1, dtype=np.int64)
    zeta = np.zeros(s)
    Gs = np.zeros(s)
    phi = np.zeros(s)  # stage 1's argument of _newton, unused here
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
        ok, cres = _newton(True, h, tau, ua, ya, fa, 0.0, za, y_m, u, y, f, phi, zeta, Gs, A,
                           cX, Wt, nst, kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta, st_gamma, g,
                           lk, Ea, ew, C, ejc, jcs, ivals)
        accept, h, final, err = _control(ok, h, final, tol, E, f, u, zeta, y_m, 1.0,
                                         y_m * (1.0 + EVENT_TOL), y_m * (1.0 - EVENT_TOL),
                                         LC, P)
        if not accept:
            continue
        _update_memory(h, g, gA, u, LC, ew, Jend)
        for k in range(n):
            Ea[k] *= ew[s - 1, k]
        cmax = max(cmax, cres)
        if record:
            if steps >= rec.shape[0]:
                return tau, ua, ya, cmax, steps, _FULL, attempts
            rec[steps, 0, :] = h
            rec[steps, 1, :] = u
            rec[steps, 2, :] = y
            rec[steps, 3, :] = zeta
            rec[steps, 4, :] = f
            rec[steps, 5:, :] = Wt
        tau += h
        steps += 1
        ua, ya, fa, za = u[s - 1], y[s - 1], f[s - 1], zeta[s - 1]
        up[:] = u
        zp[:] = zeta
        hprev = h
        if final or za >= y_m * (1.0 - EVENT_TOL):
            return tau, ua, ya, cmax, steps, _OK, attempts
        hn = h * _grow(err, P)
        # do not extrapolate far past detachment
        zpred = _lagrange(zp, LC, 1.0 + hn / h)
        if zpred > y_m:
            hi = 1.0 + hn / h
            tcross = _root01(zp, y_m, LC, 1.0, hi) if _lagrange(zp, LC, 1.0) < y_m else 1.0
            # short of it (a Newton past detachment fails): the final step, extended to it
            hn = max(h * (tcross - 1.0) * 0.97, 1e-6 * h)
            final = True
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
def _solve_core(g, lk, tol, C, A, E, LC, LB, P, out, record):
    """Both stages; out = [tau_m, y_m, tau_i, u_end, y_end, constraint, steps, status].
    Returns the loading branch (nst, kn_tau, kn_R, st_h, st_beta, st_gamma, kn_Y, kn_gL) and,
    when ``record``, the node values of the steps of both stages (rec1, rec2, stage-2
    steps); the sensitivities (:mod:`viscoimpact.hereditary_sens`) read them."""
    s = C.size
    n = lk.size
    cap = _CAPACITY
    while True:
        kn_tau = np.empty(cap + 1)
        kn_R = np.empty((cap + 1, n))
        st_h = np.empty(cap)
        st_beta = np.empty((cap, s))
        st_gamma = np.empty((cap, s))
        rec1 = np.empty((cap if record else 0, 4 + s, s))
        nst, y_m, stat, _ = _stage1(g, lk, tol, C, A, E, LC, LB, P, kn_tau, kn_R, st_h,
                                    st_beta, st_gamma, rec1)
        if stat != _FULL:
            break
        if cap > MAX_STEPS:
            stat = _STEPS
            break
        cap *= 2
    out[0] = kn_tau[nst]
    out[1] = y_m
    out[7] = stat
    kn_Y = np.zeros(nst + 1)
    kn_gL = np.zeros((nst + 1, n))
    rec2 = np.empty((0, 5 + s, s))
    st2 = 0
    if stat != _OK:
        return nst, kn_tau, kn_R, st_h, st_beta, st_gamma, kn_Y, kn_gL, rec1, rec2, st2
    # u_L(tau_m) = 0 exactly: the event was located to EVENT_TOL
    st_beta[nst - 1, 0] = 0.0
    _history_tables(g, lk, nst, kn_tau, st_h, st_beta, kn_Y, kn_gL)
    f_m = y_m**1.5
    for k in range(n):
        f_m += kn_R[nst, k]
    cap2 = 2 * nst + 16
    while True:
        rec2 = np.empty((cap2 if record else 0, 5 + s, s))
        tau_i, ue, ye, cmax, st2, stat, _ = _stage2(g, lk, tol, y_m, f_m, kn_tau[nst], nst,
                                                    kn_tau, kn_Y, kn_R, kn_gL, st_h, st_beta,
                                                    st_gamma, C, A, E, LC, P,
                                                    0.5 * st_h[max(nst - 2, 0)], record, rec2)
        if stat != _FULL:
            break
        cap2 *= 2
    out[2] = tau_i
    out[3] = ue
    out[4] = ye
    out[5] = cmax
    out[6] = nst + st2
    out[7] = stat
    return nst, kn_tau, kn_R, st_h, st_beta, st_gamma, kn_Y, kn_gL, rec1, rec2, st2


@njit(cache=True, error_model="numpy")
def _solve_one(g, lk, tol, C, A, E, LC, LB, P, out):
    """Both stages; out = [tau_m, y_m, tau_i, u_end, y_end, constraint, steps, status]."""
    _solve_core(g, lk, tol, C, A, E, LC, LB, P, out, False)


@njit(cache=True, error_model="numpy")
def _solve_many(g, lk_unit, t0, tol, C, A, E, LC, LB, P, out):
    """One Prony series, many impacts: impact i has l_k = lk_unit / t0[i]."""
    row = np.zeros(8)
    for i in range(t0.size):
        _solve_one(g, lk_unit / t0[i], tol, C, A, E, LC, LB, P, row)
        out[i, :] = row

