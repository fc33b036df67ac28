"""The numba kernels of :mod:`viscoimpact.model`: the scalar Taylor integrator (``_stage``,
used by :func:`~viscoimpact.model.trajectory` and :mod:`viscoimpact.kelvin_voigt`) and the SIMD
lanes of :func:`~viscoimpact.model.solve_impact` (the method is described there).

They read :mod:`viscoimpact.model.constants` at compile time.  numba's cache follows the
edits of this file only: after changing a constant there, remove the ``__pycache__`` beside
it (the native object of :mod:`viscoimpact.model.native` hashes both files and is rebuilt by
itself).
"""

from __future__ import annotations

import math

import numpy as np
from numba import literally, njit, prange

from ..simd import vhorner, vstep, vtaylor
from .constants import (
    _CHUNK,
    _MAX_RETRIES,
    _MAXSTEPS,
    _NOSTEP,
    _OK,
    _SMALL_BATCH,
    LANE_FLOATS,
    LANE_INTS,
    NL,
    NL_SMALL,
)


@njit(cache=True)
def _coeffs_stage1(p0, u0, g1, g2, H, n, P, U, T, A, B, C):
    P[0] = p0
    U[0] = u0
    T[0] = 0.0
    for k in range(n):
        a = 0.0
        for j in range(k + 1):
            a += P[j] * P[k - j]
        A[k] = a
        b = 0.0
        c = 0.0
        for j in range(k + 1):
            b += A[j] * A[k - j]
            c += A[j] * U[k - j]
        B[k] = b
        C[k] = c
        P[k + 1] = H * U[k] / (k + 1)
        U[k + 1] = H * (-2.0 * (g1 * b) - 3.0 * (g2 * c)) / (k + 1)
        T[k + 1] = H * 2.0 * P[k] / (k + 1)


@njit(cache=True)
def _coeffs_stage2(p0, u0, g1, g2, H, n, P, U, T, A, B, D):
    P[0] = p0
    U[0] = u0
    T[0] = 0.0
    for k in range(n):
        a = 0.0
        for j in range(k + 1):
            a += P[j] * P[k - j]
        A[k] = a
        b = 0.0
        d = 0.0
        for j in range(k + 1):
            b += A[j] * A[k - j]
            d += A[j] * P[k - j]
        B[k] = b
        D[k] = d
        P[k + 1] = H * (-U[k] - g2 * d) / (k + 1)
        U[k + 1] = H * 2.0 * (g1 * b) / (k + 1)
        T[k + 1] = H * 2.0 * P[k] / (k + 1)


@njit(cache=True)
def _horner(c, n, h):
    s = c[n]
    for k in range(n - 1, -1, -1):
        s = s * h + c[k]
    return s


@njit(cache=True)
def _horner_d(c, n, h):
    s = n * c[n]
    for k in range(n - 1, 0, -1):
        s = s * h + k * c[k]
    return s


#: The last ``_TAIL`` coefficients estimate the radius of convergence.  With g2 = 0 the series
#: are lacunary (p has only the powers 1 + 5j, u only 5j), so fewer than five could all vanish.
_TAIL = 5


@njit(cache=True)
def _radius(c, n, h0):
    """Radius-of-convergence estimate of series ``c`` relative to its own size over a step h0."""
    size = 0.0
    hk = 1.0
    for j in range(n - _TAIL + 1):
        v = abs(c[j]) * hk
        if v > size:
            size = v
        hk *= h0
    if size == 0.0:
        return np.inf
    rho = np.inf
    for k in range(n - _TAIL + 1, n + 1):
        ck = abs(c[k])
        if ck > 0.0:
            r = (size / ck) ** (1.0 / k)
            if r < rho:
                rho = r
    return rho


@njit(cache=True)
def _step_size(P, U, n, eps):
    """Step whose truncation error is ~eps relative to each component's size (Jorba-Zou).

    Coefficients are those of the series in sigma/H; the step is returned in units of H and is
    ``inf`` when the tail vanishes (H far below the radius of convergence).
    """
    # first guess from the combined norm, then refine each component against its own size
    norm = max(abs(P[0]), abs(U[0]))
    if norm == 0.0:
        norm = 1.0
    rho = np.inf
    for k in range(n - _TAIL + 1, n + 1):
        m = max(abs(P[k]), abs(U[k]))
        if m > 0.0:
            r = (norm / m) ** (1.0 / k)
            if r < rho:
                rho = r
    fac = eps ** (1.0 / (n + 1)) * np.exp(-0.7 / (n - 1))
    h0 = rho * fac
    if not np.isfinite(h0):
        return h0
    for _ in range(2):
        h = min(_radius(P, n, h0), _radius(U, n, h0)) * fac
        if not np.isfinite(h):
            return h0
        h0 = h
    return h0


@njit(cache=True)
def _root(c, n, h):
    """Root in (0, h] of Taylor polynomial ``c``, ``c(0) > 0 >= c(h)``: safeguarded Newton."""
    lo = 0.0
    hi = h
    flo = c[0]
    fhi = _horner(c, n, h)
    x = lo + (hi - lo) * flo / (flo - fhi)
    for _ in range(200):
        f = _horner(c, n, x)
        if f > 0.0:
            lo = x
        elif f < 0.0:
            hi = x
        else:
            return x
        df = _horner_d(c, n, x)
        xn = x - f / df if df != 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 4e-16 * abs(x) or hi - lo <= 4e-16 * hi:
            return xn
        x = xn
    return x


@njit(cache=True)
def _record(P, U, T, n, H, h, sigma0, tau0, stage, xs, ws, rec, nrec):
    """Store the step's Taylor polynomials at Gauss nodes: sigma, weight, tau, p, u, stage."""
    for j in range(xs.size):
        if nrec >= rec.shape[0]:
            return nrec
        sj = h * xs[j]
        rec[nrec, 0] = sigma0 + H * sj
        rec[nrec, 1] = H * h * ws[j]
        rec[nrec, 2] = tau0 + _horner(T, n, sj)
        rec[nrec, 3] = _horner(P, n, sj)
        rec[nrec, 4] = _horner(U, n, sj)
        rec[nrec, 5] = stage
        nrec += 1
    return nrec


@njit(cache=True)
def _stage(stage, p, u, g1, g2, eps, n, max_steps, work, xs, ws, rec, nrec):
    """Integrate stage 1 (Eq. 8, until u = 0) or stage 2 (Eq. 9, until p = 0) from (p, u).

    Each step expands in sigma/H with H the previous step, so the Taylor coefficients stay of
    the size of the solution whatever the scales of g1, g2 (no under- or overflow of c_k H^k).
    Returns (p, u, sigma, tau) at the event, the steps taken, the status and the number of
    trajectory rows recorded into ``rec`` (Gauss nodes ``xs`` in (0, 1), weights ``ws``).
    """
    P, U, T, A, B, C = work[0], work[1], work[2], work[3], work[4], work[5]
    tau = 0.0
    sigma = 0.0
    # natural sigma scale: stage 1 from p ~ sigma, stage 2 from the rates at p = p_m, u = 0
    if stage == 1:
        H = min(g1 ** -0.2, g2 ** (-1.0 / 3.0)) if g2 > 0.0 else g1 ** -0.2
    else:
        H = (g1 * p**3) ** -0.5
        if g2 > 0.0:
            H = min(H, 1.0 / (g2 * p * p))
    for steps in range(1, max_steps + 1):
        for _ in range(40):
            if stage == 1:
                _coeffs_stage1(p, u, g1, g2, H, n, P, U, T, A, B, C)
            else:
                _coeffs_stage2(p, u, g1, g2, H, n, P, U, T, A, B, C)
            h = _step_size(P, U, n, eps)
            if 0.05 <= h <= 20.0:
                break
            if h > 0.0 and np.isfinite(h):
                H *= h
            elif h > 0.0:
                H *= 1e4  # the tail vanished entirely: H far inside the radius
            else:
                H *= 1e-4  # overflow or NaN in the tail: H far beyond the radius
        ev = U if stage == 1 else P  # stage 1 ends at u = 0, stage 2 at p = 0
        if not (h > 0.0 and np.isfinite(h)):
            return p, u, sigma, tau, steps, _NOSTEP, nrec
        for _ in range(64):  # guard: a step past the series' reach is halved, never taken
            if np.isfinite(_horner(P, n, h)) and np.isfinite(_horner(U, n, h)):
                break
            h *= 0.5
        else:
            return p, u, sigma, tau, steps, _NOSTEP, nrec
        if _horner(ev, n, h) <= 0.0:
            h = _root(ev, n, h)
            if rec.shape[0] > 0:
                nrec = _record(P, U, T, n, H, h, sigma, tau, stage, xs, ws, rec, nrec)
            pe = 0.0 if stage == 2 else _horner(P, n, h)
            ue = 0.0 if stage == 1 else _horner(U, n, h)
            return pe, ue, sigma + H * h, tau + _horner(T, n, h), steps, _OK, nrec
        if rec.shape[0] > 0:
            nrec = _record(P, U, T, n, H, h, sigma, tau, stage, xs, ws, rec, nrec)
        p = _horner(P, n, h)
        u = _horner(U, n, h)
        tau += _horner(T, n, h)
        sigma += H * h
        H *= h
    return p, u, sigma, tau, max_steps, _MAXSTEPS, nrec


@njit(cache=True)
def _solve_one(g1, g2, eps, n, max_steps, xs, ws, rec):
    """Both stages for one (g1 > 0, g2 >= 0).

    Returns tau_m, y_m, tau_i, u_end, steps, status, rows recorded into ``rec``.
    """
    work = np.empty((6, n + 1))
    # stage 1, Eq. (8): p = sqrt(y), from p = 0, u = 1 to u = 0
    pm, _, _, tau_m, st1, stat, nrec = _stage(1, 0.0, 1.0, g1, g2, eps, n, max_steps,
                                              work, xs, ws, rec, 0)
    if stat != _OK:
        return tau_m, pm * pm, np.nan, np.nan, st1, stat, nrec
    # stage 2, Eq. (9): p = sqrt(y_e), from p = sqrt(y_m), u = 0 to p = 0
    if rec.shape[0] > 0:  # stage-2 rows carry tau from tau_m on
        rec2 = rec[nrec:]
    else:
        rec2 = rec
    _, ue, _, dtau, st2, stat, n2 = _stage(2, pm, 0.0, g1, g2, eps, n, max_steps,
                                           work, xs, ws, rec2, 0)
    for j in range(n2):
        rec2[j, 2] += tau_m
    return tau_m, pm * pm, tau_m + dtau, ue, st1 + st2, stat, nrec + n2


# --- many points at once: the same method in SIMD lanes ------------------------------------
#
# solve_impact integrates NL points in lockstep, one per lane of the vector kernels of
# viscoimpact.simd.  Both stages are one polynomial system with per-lane coefficients,
#
#     P' = ph U + pf (A * P),   U' = ue (A * W),   W = wa A + wu U,   T' = t P,   A = P * P,
#
# stage 1: ph = H, pf = 0, ue = g1 H, wa = -2, wu = -3 g2/g1 (du/dsigma = -g1 p^2 (2 p^2 +
# 3 (g2/g1) u)); stage 2: ph = -H, pf = -g2 H, ue = g1 H, wa = 2, wu = 0; t = 2H in both
# (g1 is factored out of U' so that nothing overflows for g1 up to the largest double).  Each
# lane carries its own point, stage, state and expansion scale H; a lane whose point is done
# takes the next point of the batch, so lanes never wait for each other.  Step sizes, events
# and roots are those of _stage: the step rule is evaluated by simd.vstep (the same
# Jorba-Zou rule, with the size refined once), events and Newton roots per lane on the step
# polynomial.  Every lane does the same floating-point operations whatever its neighbours,
# so a point's result does not depend on the batch (tests/test_solver_lanes.py checks it).

@njit(cache=True, error_model="numpy", fastmath={"contract"})
def _horner3(P, U, T, n, ln, h):
    """Lane ln's P, U, T polynomials at h (three interleaved Horner chains)."""
    p = P[n, ln]
    u = U[n, ln]
    t = T[n, ln]
    for k in range(n - 1, -1, -1):
        p = p * h + P[k, ln]
        u = u * h + U[k, ln]
        t = t * h + T[k, ln]
    return p, u, t


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def _root_lane(C, n, ln, h):
    """Root in (0, h] of lane ln's polynomial, ``C(0) > 0 >= C(h)``: safeguarded Newton (as
    _root)."""
    lo = 0.0
    hi = h
    flo = C[0, ln]
    fhi = C[n, ln]
    for k in range(n - 1, -1, -1):
        fhi = fhi * h + C[k, ln]
    x = lo + (hi - lo) * flo / (flo - fhi)
    for _ in range(200):
        f = C[n, ln]
        df = 0.0
        for k in range(n - 1, -1, -1):
            df = df * x + f
            f = f * x + C[k, ln]
        if f > 0.0:
            lo = x
        elif f < 0.0:
            hi = x
        else:
            return x
        xn = x - f / df if df != 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 4e-16 * abs(x) or hi - lo <= 4e-16 * hi:
            return xn
        x = xn
    return x


@njit(cache=True, error_model="numpy")
def _lanes(g1s, g2s, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, nl):
    """Solve points g1s[i] > 0, g2s[i] >= 0 in ``nl`` SIMD lanes; outputs as _solve_one's."""
    literally(nl)
    _lanes_ws(g1s, g2s, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, nl,
              np.empty((n + 1, nl)), np.empty((n + 1, nl)), np.empty((n + 1, nl)),
              np.empty((n + 1, nl)), np.empty((n + 1, nl)), np.empty((6, nl)),
              np.empty((4, nl)), np.empty(LANE_FLOATS * nl), np.empty(LANE_INTS * nl, np.int64))


@njit(cache=True, error_model="numpy")
def _lanes_ws(g1s, g2s, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, nl,
              P, U, T, A, W, S, V, lf, li):
    """:func:`_lanes` in work space the caller gives: the Taylor series ``P, U, T, A, W``
    (``(n + 1, nl)``), ``S`` (6, nl), ``V`` (4, nl), per-lane state ``lf``, ``li`` (nl times
    LANE_FLOATS, LANE_INTS).  It allocates nothing, so it also runs where numba's runtime is
    absent (:mod:`viscoimpact.native`)."""
    literally(nl)
    m = g1s.size
    for X in (P, U, T, A, W):
        X[:] = 0.0
    S[:] = 0.0
    V[:] = 0.0
    lf[:] = 0.0
    # per lane: point, stage, state, scale, parameters, results of stage 1, counters
    p = lf[0:nl]
    u = lf[nl:2 * nl]
    tau = lf[2 * nl:3 * nl]
    H = lf[3 * nl:4 * nl]
    g1 = lf[4 * nl:5 * nl]
    g2 = lf[5 * nl:6 * nl]
    wu1 = lf[6 * nl:7 * nl]
    tm = lf[7 * nl:8 * nl]
    pm = lf[8 * nl:9 * nl]
    H[:] = 1.0
    g1[:] = 1.0
    idx = li[0:nl]
    stage = li[nl:2 * nl]
    nstep = li[2 * nl:3 * nl]
    nst = li[3 * nl:4 * nl]  # steps in the current stage
    retry = li[4 * nl:5 * nl]
    idx[:] = -1
    stage[:] = 1
    nstep[:] = 0
    nst[:] = 0
    retry[:] = 0
    shift = math.log2(eps) / (n + 1) - 0.7 / (n - 1) / math.log(2.0)
    nxt = 0
    active = 0
    for ln in range(nl):
        if nxt < m:
            _lane_load(ln, nxt, g1s, g2s, idx, stage, p, u, tau, H, g1, g2, wu1, nstep, nst, retry)
            nxt += 1
            active += 1
    while active > 0:
        two = False
        for ln in range(nl):
            h = H[ln]
            if stage[ln] == 1:
                S[0, ln] = h
                S[1, ln] = 0.0
                S[2, ln] = -2.0
                S[3, ln] = wu1[ln]
            else:
                S[0, ln] = -h
                S[1, ln] = -g2[ln] * h
                S[2, ln] = 2.0
                S[3, ln] = 0.0
                two = True
            S[4, ln] = g1[ln] * h
            S[5, ln] = 2.0 * h
            P[0, ln] = p[ln]
            U[0, ln] = u[ln]
            T[0, ln] = 0.0
        vtaylor(P, U, T, A, W, S, n, two, nl)
        vstep(V, 0, P, U, n, shift, nl)
        vhorner(V, 1, P, n, V, 0, nl)
        vhorner(V, 2, U, n, V, 0, nl)
        vhorner(V, 3, T, n, V, 0, nl)
        for ln in range(nl):
            i = idx[ln]
            if i < 0:
                continue
            h = V[0, ln]
            ph = V[1, ln]
            uh = V[2, ln]
            if not (0.05 <= h <= 20.0 and np.isfinite(ph) and np.isfinite(uh)):
                # H far from the step: rescale and redo the coefficients (as _stage)
                retry[ln] += 1
                if h > 20.0:
                    H[ln] *= min(h, 1e4)
                elif h < 0.05:
                    H[ln] *= max(h, 1e-4)
                else:
                    H[ln] *= 0.5 * h  # the series overflow within the step
                if retry[ln] > _MAX_RETRIES:
                    status[i] = _NOSTEP
                else:
                    continue
            else:
                retry[ln] = 0
                nstep[ln] += 1
                nst[ln] += 1
                ev = uh if stage[ln] == 1 else ph  # stage 1 ends at u = 0, stage 2 at p = 0
                if ev > 0.0:
                    if nst[ln] < max_steps:
                        p[ln] = ph
                        u[ln] = uh
                        tau[ln] += V[3, ln]
                        H[ln] *= h
                        continue
                    status[i] = _MAXSTEPS
                elif stage[ln] == 1:
                    h = _root_lane(U, n, ln, h)
                    pe, _, te = _horner3(P, U, T, n, ln, h)
                    tm[ln] = tau[ln] + te
                    pm[ln] = pe
                    # stage 2 from p = p_m, u = 0, at its natural sigma scale
                    stage[ln] = 2
                    nst[ln] = 0
                    p[ln] = pe
                    u[ln] = 0.0
                    tau[ln] = 0.0
                    hh = 1.0 / math.sqrt(g1[ln] * pe * pe * pe)
                    if g2[ln] > 0.0:
                        hh = min(hh, 1.0 / (g2[ln] * pe * pe))
                    H[ln] = hh
                    continue
                else:
                    h = _root_lane(P, n, ln, h)
                    _, ue, te = _horner3(P, U, T, n, ln, h)
                    status[i] = _OK
                    tau_i[i] = tm[ln] + tau[ln] + te
                    u_end[i] = ue
            # point i is done (solved or given up): record it, take the next one
            tau_m[i] = tm[ln] if stage[ln] == 2 else tau[ln]
            y_m[i] = pm[ln] * pm[ln] if stage[ln] == 2 else p[ln] * p[ln]
            if status[i] != _OK:
                tau_i[i] = np.nan
                u_end[i] = np.nan
            steps[i] = nstep[ln]
            if nxt < m:
                _lane_load(ln, nxt, g1s, g2s, idx, stage, p, u, tau, H, g1, g2, wu1, nstep, nst,
                           retry)
                nxt += 1
            else:
                idx[ln] = -1
                stage[ln] = 1
                p[ln] = 0.0
                u[ln] = 0.0
                active -= 1


@njit(cache=True)
def _lane_load(ln, i, g1s, g2s, idx, stage, p, u, tau, H, g1, g2, wu1, nstep, nst, retry):
    """Start point i in lane ln: stage 1 from p = 0, u = 1 at its natural sigma scale."""
    a = g1s[i]
    b = g2s[i]
    idx[ln] = i
    stage[ln] = 1
    p[ln] = 0.0
    u[ln] = 1.0
    tau[ln] = 0.0
    H[ln] = min(a**-0.2, b ** (-1.0 / 3.0)) if b > 0.0 else a**-0.2
    g1[ln] = a
    g2[ln] = b
    wu1[ln] = -3.0 * (b / a)
    nstep[ln] = 0
    nst[ln] = 0
    retry[ln] = 0


@njit(cache=True, parallel=True)
def _solve_batch(g1, g2, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, threads):
    """All points, in chunks of at least _CHUNK points, one per thread, NL lanes each."""
    m = g1.size
    chunk = max(_CHUNK, -(-m // threads))
    nchunks = -(-m // chunk)
    for c in prange(nchunks):
        a = c * chunk
        b = min(m, a + chunk)
        if b - a < _SMALL_BATCH:
            _lanes(g1[a:b], g2[a:b], eps, n, max_steps, tau_m[a:b], y_m[a:b], tau_i[a:b],
                   u_end[a:b], steps[a:b], status[a:b], NL_SMALL)
        else:
            _lanes(g1[a:b], g2[a:b], eps, n, max_steps, tau_m[a:b], y_m[a:b], tau_i[a:b],
                   u_end[a:b], steps[a:b], status[a:b], NL)
