"""The tangent of the fast hereditary solver (:mod:`viscoimpact.hereditary_fast`): forward
sensitivities of its discrete solution to every Prony weight and to ln l, in one pass over a
recording solve's steps (the derivation: :mod:`viscoimpact.hereditary_sens`, method
``"tangent"``).  Numba kernels; the public function is
:func:`viscoimpact.hereditary_sens.hereditary_sensitivities`."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import _numba_cache
from .hereditary_kernels import _OK, SKIP, _ivals, _jvals, _update_memory
from .hereditary_stages import _invert, _jac1, _solve_core

_numba_cache.listen()  # a notice on stderr when these kernels compile


@njit(cache=True, error_model="numpy")
def _kernels(h, lk, C, jt, ew):
    """Kernel values of a step of length h at the nodes i >= 1: ew[i, k] = exp(-w) and
    jt[i, k, m] = J_m(w) = int_0^1 exp(-w (1 - t)) t^m dt for m <= s (one more than the
    memory uses: dJ_m/d ln l_k = w (J_m - J_{m+1})), w = c_i h / l_k."""
    s = C.size
    for k in range(lk.size):
        for i in range(1, s):
            w = C[i] * h / lk[k]
            e = math.exp(-w)
            ew[i, k] = e
            _jvals(w, e, s + 1, jt[i, k])


@njit(cache=True, error_model="numpy")
def _coef(LC, F, a):
    """a[m]: monomial coefficients (in t = (tau - tau_a)/h) of the polynomial through the
    node values F (columns of F: one polynomial per direction when F is 2-d)."""
    s = LC.shape[0]
    for m in range(s):
        acc = 0.0
        for j in range(s):
            acc += F[j] * LC[j, m]
        a[m] = acc


@njit(cache=True, error_model="numpy")
def _mem_tangent(h, g, lk, C, LC, X, dX, F, jt, ew, mem, cols):
    """Tangent of the memory sum_k X_k(tau_i) at the nodes i >= 1 of a step (forcing F at
    the nodes held fixed, its own tangent enters through the step's Jacobian): the
    propagated sum_k ew[i, k] dX[k, p], plus for the weight g_p the mode-p kernel applied to
    F, plus in column cols[k] the derivative of mode k's kernel in ln l_k (cols[k] = modes
    for all: d/d ln l with every l_k scaled).  X: the memories at the step start (g_k
    included)."""
    s = C.size
    n = lk.size
    D = dX.shape[1]
    a = np.empty(s)
    _coef(LC, F, a)
    for i in range(1, s):
        mem[i, :] = 0.0
        for k in range(n):
            e = ew[i, k]
            for p in range(D):
                mem[i, p] += e * dX[k, p]
        for k in range(n):
            cp = C[i]
            dp = 0.0
            ds = 0.0
            for m in range(s):
                dp += a[m] * cp * jt[i, k, m]
                ds += a[m] * cp * (jt[i, k, m] - jt[i, k, m + 1])
                cp *= C[i]
            mem[i, k] += h * dp
            w = C[i] * h / lk[k]
            mem[i, cols[k]] += w * (ew[i, k] * X[k] + g[k] * h * ds)


@njit(cache=True, error_model="numpy")
def _mem_update(h, g, lk, LC, X, dX, F, dF, jt, ew, cols):
    """dX at the step end (X: the memories at the step start, g_k included; F, dF: the
    forcing at the nodes and its tangent)."""
    s = F.size
    n = lk.size
    D = dX.shape[1]
    a = np.empty(s)
    _coef(LC, F, a)
    da = np.zeros((s, D))
    for m in range(s):
        for j in range(s):
            for p in range(D):
                da[m, p] += dF[j, p] * LC[j, m]
    e = s - 1
    for k in range(n):
        w = h / lk[k]
        gh = g[k] * h
        for p in range(D):
            dX[k, p] *= ew[e, k]
        for m in range(s):
            c = gh * jt[e, k, m]
            for p in range(D):
                dX[k, p] += c * da[m, p]
        dp = 0.0
        ds = 0.0
        for m in range(s):
            dp += a[m] * jt[e, k, m]
            ds += a[m] * (jt[e, k, m] - jt[e, k, m + 1])
        dX[k, k] += h * dp
        dX[k, cols[k]] += w * (ew[e, k] * X[k] + gh * ds)


@njit(cache=True, error_model="numpy")
def _tangent_one(g, lk, tol, C, A, E, LC, LB, P, out, dtau, du_end, cols):
    """One impact and its tangent: out as :func:`_solve_one`; dtau[p], du_end[p] the
    derivatives of tau_i and u_end with respect to g_p (p < modes) and, in column cols[k],
    to ln l_k (cols[k] = modes for every k: d/d ln l with all l_k scaled together; modes + k:
    each on its own), steps frozen and the two events (u = 0, zeta = y_m) moved to first
    order (the module docstring gives the equations)."""
    s = C.size
    ns = s - 1
    n = lk.size
    D = dtau.size
    (nst, kn_tau, kn_R, st_h, st_beta, st_gamma, kn_Y, kn_gL, rec1, rec2,
     st2) = _solve_core(g, lk, tol, C, A, E, LC, LB, P, out, True)
    if out[7] != _OK:
        return
    jt = np.zeros((s, n, s + 1))
    ew = np.zeros((s, n))
    mem = np.zeros((s, D))
    Jm = np.zeros((2 * ns, 2 * ns))
    B = np.zeros((2 * ns, D))
    J1 = np.zeros((ns, ns))
    B1 = np.zeros((ns, D))
    du = np.zeros((s, D))
    dy = np.zeros((s, D))
    dphi = np.zeros((s, D))
    sy = np.zeros(s)
    dfe = np.zeros((s, D))
    dphie = np.zeros((s, D))
    # ---- stage 1, steps frozen
    dR = np.zeros((n, D))
    dKR = np.zeros((nst + 1, n, D))
    dbeta = np.zeros((nst, s, D))
    dgam = np.zeros((nst, s, D))
    dua = np.zeros(D)
    dya = np.zeros(D)
    dfa = np.zeros(D)
    dpa = np.zeros(D)
    for js in range(nst):
        h = st_h[js]
        u = rec1[js, 0]
        y = rec1[js, 1]
        phi = rec1[js, 2]
        Wt = rec1[js, 4:]
        R = kn_R[js]
        _kernels(h, lk, C, jt, ew)
        _mem_tangent(h, g, lk, C, LC, R, dR, phi, jt, ew, mem, cols)
        for i in range(1, s):
            sy[i] = math.sqrt(max(y[i], 1e-300))
        for p in range(D):
            dphie[0, p] = dpa[p]
            for i in range(1, s):
                dphie[i, p] = 0.75 * u[i] / sy[i] * (dya[p] + h * A[i, 0] * dua[p])
            for i in range(1, s):
                acc = 1.5 * sy[i] * (dya[p] + h * A[i, 0] * dua[p]) + mem[i, p]
                for j in range(s):
                    acc += Wt[i, j] * dphie[j, p]
                dfe[i, p] = acc
            for i in range(1, s):
                acc = -dua[p] + h * A[i, 0] * dfa[p]
                for j in range(1, s):
                    acc += h * A[i, j] * dfe[j, p]
                B1[i - 1, p] = -acc
        _jac1(h, u, sy, A, Wt, J1)
        X = np.linalg.solve(J1, B1)
        for p in range(D):
            du[0, p] = dua[p]
            for i in range(1, s):
                du[i, p] = X[i - 1, p]
            dy[0, p] = dya[p]
            dphi[0, p] = dpa[p]
            for i in range(1, s):
                acc = dya[p]
                for j in range(s):
                    acc += h * A[i, j] * du[j, p]
                dy[i, p] = acc
                dphi[i, p] = 0.75 * u[i] / sy[i] * acc + 1.5 * sy[i] * du[i, p]
            e = s - 1
            acc = 1.5 * sy[e] * dy[e, p] + mem[e, p]
            for j in range(s):
                acc += Wt[e, j] * dphi[j, p]
            dua[p] = du[e, p]
            dya[p] = dy[e, p]
            dfa[p] = acc
            dpa[p] = dphi[s - 1, p]
        _mem_update(h, g, lk, LC, R, dR, phi, dphi, jt, ew, cols)
        dKR[js + 1] = dR
        for m in range(s):
            for p in range(D):
                bb = 0.0
                gg = 0.0
                for j in range(s):
                    bb += du[j, p] * LB[j, m]
                    gg += dphi[j, p] * LB[j, m]
                dbeta[js, m, p] = bb
                dgam[js, m, p] = gg
    # ---- the event u = 0: tau_m moves, the branch (held at fixed tau) does not
    f_end = rec1[nst - 1, 3, s - 1]
    phi_end = rec1[nst - 1, 2, s - 1]
    y_m = out[1]
    tau_m = out[0]
    dtm = dua / f_end
    dym = dya.copy()
    dfm = 1.5 * math.sqrt(y_m) * dym
    for k in range(n):
        rate = -kn_R[nst, k] / lk[k] + g[k] * phi_end
        for p in range(D):
            dfm[p] += dR[k, p] + rate * dtm[p]
    # ---- the history tables' tangents (kn_Y, kn_gL at fixed tau)
    dKY = np.zeros((nst + 1, D))
    dGL = np.zeros((nst + 1, n, D))
    Eb = np.ones(n)
    iv = np.zeros(s + 1)
    for js in range(nst - 1, -1, -1):
        hj = st_h[js]
        for p in range(D):
            acc = 0.0
            for m in range(s):
                acc += dbeta[js, m, p] / (m + 1)
            dKY[js, p] = dKY[js + 1, p] + hj * acc
        Tm = tau_m - kn_tau[js + 1]
        for k in range(n):
            z = hj / lk[k]
            ez = math.exp(-z)
            _ivals(z, ez, s + 1, iv)
            base = 0.0
            dsc = 0.0
            for m in range(s):
                base += st_beta[js, m] * iv[m]
                dsc += st_beta[js, m] * z * iv[m + 1]
            fac = g[k] * Eb[k] * hj
            dGL[js, k, :] = dGL[js + 1, k, :]
            for m in range(s):
                c = fac * iv[m]
                for p in range(D):
                    dGL[js, k, p] += c * dbeta[js, m, p]
            dGL[js, k, k] += Eb[k] * hj * base
            dGL[js, k, cols[k]] += fac * (Tm / lk[k] * base + dsc)
            Eb[k] *= ez
    # ---- stage 2, steps frozen
    gA = np.zeros(n)
    dgA = np.zeros((n, D))
    Ea = np.ones(n)
    Ei = np.zeros(n)
    ej = np.zeros(n)
    ivk = np.zeros((n, s + 1))
    dlk = np.zeros(n)
    dfk = np.zeros(n)
    scl = np.zeros(n)
    scf = np.zeros(n)
    Wm = np.zeros(s)
    lamk = np.zeros(n)
    fmk = np.zeros(n)
    Gn = np.zeros(s)
    fz = np.zeros(s)
    dle = np.zeros((s, D))
    dua[:] = 0.0
    dya[:] = dym
    dfa[:] = dfm
    dze = np.zeros(D)
    sig = 0.0
    jc = nst - 1
    h = 0.0
    for js in range(st2):
        h = rec2[js, 0, 0]
        u = rec2[js, 1]
        zeta = rec2[js, 3]
        Wt = rec2[js, 5:]
        _kernels(h, lk, C, jt, ew)
        _mem_tangent(h, g, lk, C, LC, gA, dgA, u, jt, ew, mem, cols)
        for i in range(1, s):
            sig_i = sig + C[i] * h
            tau = tau_m + sig_i
            for k in range(n):
                Ei[k] = Ea[k] * ew[i, k]
            j, r = _invert(zeta[i], nst, kn_Y, st_h, st_beta, jc)
            jc = j
            hj = st_h[j]
            d = r * hj
            uL = 0.0
            pL = 0.0
            rp = 1.0
            for m in range(s):
                uL += st_beta[j, m] * rp
                pL += st_gamma[j, m] * rp
                rp *= r
            x2 = y_m - zeta[i]
            x = math.sqrt(x2) if x2 > 0.0 else 0.0
            G1 = 0.0
            for m in range(s):
                Wm[m] = 0.0
            shl = 0.0
            shf = 0.0
            for k in range(n):
                a = (tau - kn_tau[j + 1]) / lk[k]
                lamk[k] = Ei[k] * kn_gL[j + 1, k]
                scl[k] = sig_i / lk[k] * lamk[k]
                scf[k] = 0.0
                if a < SKIP:
                    ej[k] = math.exp(-a)
                    z = d / lk[k]
                    ez = math.exp(-z)
                    _ivals(z, ez, s + 1, ivk[k])
                    sb = 0.0
                    sg = 0.0
                    sbz = 0.0
                    sgz = 0.0
                    rp = 1.0
                    for m in range(s):
                        Wm[m] += g[k] * ej[k] * d * ivk[k, m] * rp
                        sb += st_beta[j, m] * rp * ivk[k, m]
                        sg += st_gamma[j, m] * rp * ivk[k, m]
                        sbz += st_beta[j, m] * rp * z * ivk[k, m + 1]
                        sgz += st_gamma[j, m] * rp * z * ivk[k, m + 1]
                        rp *= r
                    loc = g[k] * ej[k] * d * sb
                    lamk[k] += loc
                    fmk[k] = ej[k] * (kn_R[j + 1, k] - g[k] * d * sg)
                    G1 += g[k] * ej[k] * ez
                    scl[k] += a * loc + g[k] * ej[k] * d * sbz
                    scf[k] = a * fmk[k] - g[k] * ej[k] * d * sgz
                    dlk[k] = ej[k] * d * sb  # the direct terms of the weight g_k
                    dfk[k] = -ej[k] * d * sg
                else:
                    ej[k] = 0.0
                    fmk[k] = 0.0
                    dlk[k] = 0.0
                    dfk[k] = 0.0
                shl += lamk[k] / lk[k]
                shf += fmk[k] / lk[k]
            Gn[i] = 1.0 + G1
            ratio = pL / uL if uL != 0.0 else 1.5 * x
            fz[i] = -1.5 * x - G1 * ratio
            for p in range(D):
                acc = dKY[j + 1, p]
                rp = r
                for m in range(s):
                    acc += hj * dbeta[j, m, p] * rp / (m + 1)
                    rp *= r
                dl = -G1 * acc - dtm[p] * shl
                dfv = G1 * ratio * acc - dtm[p] * shf + 1.5 * x * dym[p]
                for m in range(s):
                    dl += Wm[m] * dbeta[j, m, p]
                    dfv -= Wm[m] * dgam[j, m, p]
                dle[i, p] = dl
                dfe[i, p] = dfv
            for k in range(n):
                a, b = Ei[k], ej[k]
                for p in range(D):
                    dle[i, p] += a * dGL[j + 1, k, p]
                    dfe[i, p] += b * dKR[j + 1, k, p]
            for k in range(n):
                dle[i, k] += dlk[k]
                dfe[i, k] += dfk[k]
                dle[i, cols[k]] += scl[k]
                dfe[i, cols[k]] += scf[k]
        for p in range(D):
            for i in range(1, s):
                acc = -dua[p] + h * A[i, 0] * dfa[p]
                for j in range(1, s):
                    acc += h * A[i, j] * dfe[j, p]
                B[i - 1, p] = -acc
                B[ns + i - 1, p] = -(dle[i, p] - dym[p] + dya[p] + h * A[i, 0] * dua[p]
                                     + mem[i, p] + Wt[i, 0] * dua[p])
        Jm[:, :] = 0.0
        for i in range(1, s):
            Jm[i - 1, i - 1] = 1.0
            Jm[ns + i - 1, ns + i - 1] = Gn[i]
            for m in range(1, s):
                Jm[i - 1, ns + m - 1] = h * A[i, m] * fz[m]
                Jm[ns + i - 1, m - 1] = h * A[i, m] + Wt[i, m]
        X = np.linalg.solve(Jm, B)
        for p in range(D):
            du[0, p] = dua[p]
            for i in range(1, s):
                du[i, p] = X[i - 1, p]
            acc = dya[p]
            for j in range(s):
                acc += h * A[s - 1, j] * du[j, p]
            dya[p] = acc
            dfa[p] = dfe[s - 1, p] + fz[s - 1] * X[2 * ns - 1, p]
            dze[p] = X[2 * ns - 1, p]
            dua[p] = du[s - 1, p]
        _mem_update(h, g, lk, LC, gA, dgA, u, du, jt, ew, cols)
        _update_memory(h, g, gA, u, LC, ew, jt[s - 1])
        for k in range(n):
            Ea[k] *= ew[s - 1, k]
        sig += h
    # ---- the event zeta = y_m: tau_i moves
    zl = rec2[st2 - 1, 3]
    zdot = 0.0
    for j in range(s):
        for m in range(1, s):
            zdot += zl[j] * LC[j, m] * m
    zdot /= h
    f_last = rec2[st2 - 1, 4, s - 1]
    for p in range(D):
        dsig = (dym[p] - dze[p]) / zdot
        dtau[p] = dtm[p] + dsig
        du_end[p] = dua[p] - f_last * dsig


@njit(cache=True, error_model="numpy")
def _tangent_many(g, lk_unit, t0, tol, C, A, E, LC, LB, P, out, dtau, du_end, cols):
    """:func:`_tangent_one` for impact i with l_k = lk_unit / t0[i]."""
    row = np.zeros(8)
    for i in range(t0.size):
        _tangent_one(g, lk_unit / t0[i], tol, C, A, E, LC, LB, P, row, dtau[i], du_end[i],
                     cols)
        out[i, :] = row
