"""The numba kernel of :mod:`viscoimpact.model`: the Taylor method of Eqs. (8)-(9) in SIMD lanes
(``_lanes_ws``; the method is described in :mod:`viscoimpact.model`), and the pieces it is made
of, which :mod:`viscoimpact.kelvin_voigt` reuses on one lane: the Taylor coefficients
(:func:`viscoimpact.simd.vtaylor`), the Jorba-Zou step rule (:func:`viscoimpact.simd.vstep`),
Horner's rule (:func:`viscoimpact.simd.vhorner` on all lanes, :func:`_horner_lane` on one, the
same fused operations) and the event root (:func:`_root_lane`).  :func:`_solve_batch` runs
the lanes on many points, :func:`_solve_traced` on one point, recording the trajectory.

They read :mod:`viscoimpact.model.constants` at compile time.  numba's cache follows the
edits of this file only: after changing a constant there, remove the ``__pycache__`` beside
it (the native object of :mod:`viscoimpact.model.native` hashes both files and is rebuilt by
itself).
"""

from __future__ import annotations

import math

import numpy as np
from numba import literally, njit, prange

from .._numba_cache import listen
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

listen()  # a notice on stderr when these kernels compile (not when numba's cache serves)


# --- the Taylor method in SIMD lanes ----------------------------------------------------------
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
# takes the next point of the batch, so lanes never wait for each other.  The step rule is
# simd.vstep (Jorba-Zou, the size refined once), the events Newton roots per lane on the step
# polynomial (_root_lane).  Every lane does the same floating-point operations whatever its
# neighbours, so a point's result does not depend on the batch (tests/test_solver_lanes.py
# checks it), and trajectory's samples (one point, _solve_traced) lie on the steps of
# solve_impact's solution of the same point.
@njit(cache=True, error_model="numpy", fastmath={"contract"})
def _horner_lane(C, n, ln, h):
    """Lane ln's polynomial ``sum_k C[k, ln] h^k`` (the fused operations of simd.vhorner)."""
    s = C[n, ln]
    for k in range(n - 1, -1, -1):
        s = s * h + C[k, ln]
    return s


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def _record_lane(P, U, T, n, ln, H, h, sigma0, tau0, stage, xs, ws, rec, nrec):
    """Store lane ln's step at the Gauss nodes ``xs`` (weights ``ws``) of (0, h): rows sigma,
    weight in sigma, tau, p, u, stage; returns the rows filled."""
    for j in range(xs.size):
        if nrec >= rec.shape[0]:
            return nrec
        sj = h * xs[j]
        rec[nrec, 0] = sigma0 + H * sj
        rec[nrec, 1] = H * h * ws[j]
        rec[nrec, 2] = tau0 + _horner_lane(T, n, ln, sj)
        rec[nrec, 3] = _horner_lane(P, n, ln, sj)
        rec[nrec, 4] = _horner_lane(U, n, ln, sj)
        rec[nrec, 5] = stage
        nrec += 1
    return nrec


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def _root_lane(C, n, ln, h):
    """Root in (0, h] of lane ln's polynomial, ``C(0) > 0 >= C(h)``: safeguarded Newton on the
    polynomial (value and derivative in one Horner pass), to a few ulp."""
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
def _lanes(g1s, g2s, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, nl, xs, ws,
           rec):
    """Solve points g1s[i] > 0, g2s[i] >= 0 in ``nl`` SIMD lanes: tau_m, y_m, tau_i, u_end,
    steps (accepted, both stages), status; the trajectory rows into ``rec`` (see _lanes_ws).
    Returns the rows recorded."""
    literally(nl)
    return _lanes_ws(g1s, g2s, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, nl,
                     np.empty((n + 1, nl)), np.empty((n + 1, nl)), np.empty((n + 1, nl)),
                     np.empty((n + 1, nl)), np.empty((n + 1, nl)), np.empty((6, nl)),
                     np.empty((4, nl)), np.empty(LANE_FLOATS * nl),
                     np.empty(LANE_INTS * nl, np.int64), xs, ws, rec)


@njit(cache=True, error_model="numpy")
def _lanes_ws(g1s, g2s, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status, nl,
              P, U, T, A, W, S, V, lf, li, xs, ws, rec):
    """:func:`_lanes` in work space the caller gives: the Taylor series ``P, U, T, A, W``
    (``(n + 1, nl)``), ``S`` (6, nl), ``V`` (4, nl), per-lane state ``lf``, ``li`` (nl times
    LANE_FLOATS, LANE_INTS).  It allocates nothing, so it also runs where numba's runtime is
    absent (:mod:`viscoimpact.native`).

    With ``rec`` of more than 0 rows (and a single point) every step is sampled into it at the
    Gauss nodes ``xs`` of (0, 1) with weights ``ws`` (:func:`_record_lane`; sigma restarts at
    0 in stage 2, tau runs on from tau_m); returns the rows recorded."""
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
    sig = lf[9 * nl:10 * nl]  # sigma in the stage (the trajectory's)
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
    nrec = 0
    trace = rec.shape[0] > 0
    for ln in range(nl):
        if nxt < m:
            _lane_load(ln, nxt, g1s, g2s, idx, stage, p, u, tau, sig, H, g1, g2, wu1, nstep, nst,
                       retry)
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
                # H far from the step: rescale and redo the coefficients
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
                if trace:
                    t0 = tau[ln] if stage[ln] == 1 else tm[ln] + tau[ln]
                    hr = h if ev > 0.0 else _root_lane(U if stage[ln] == 1 else P, n, ln, h)
                    nrec = _record_lane(P, U, T, n, ln, H[ln], hr, sig[ln], t0, stage[ln], xs,
                                        ws, rec, nrec)
                if ev > 0.0:
                    if nst[ln] < max_steps:
                        p[ln] = ph
                        u[ln] = uh
                        tau[ln] += V[3, ln]
                        sig[ln] += H[ln] * h
                        H[ln] *= h
                        continue
                    status[i] = _MAXSTEPS
                elif stage[ln] == 1:
                    h = _root_lane(U, n, ln, h)
                    pe = _horner_lane(P, n, ln, h)
                    te = _horner_lane(T, n, ln, h)
                    tm[ln] = tau[ln] + te
                    pm[ln] = pe
                    # stage 2 from p = p_m, u = 0, at its natural sigma scale
                    stage[ln] = 2
                    nst[ln] = 0
                    p[ln] = pe
                    u[ln] = 0.0
                    tau[ln] = 0.0
                    sig[ln] = 0.0
                    hh = 1.0 / math.sqrt(g1[ln] * pe * pe * pe)
                    if g2[ln] > 0.0:
                        hh = min(hh, 1.0 / (g2[ln] * pe * pe))
                    H[ln] = hh
                    continue
                else:
                    h = _root_lane(P, n, ln, h)
                    ue = _horner_lane(U, n, ln, h)
                    te = _horner_lane(T, n, ln, h)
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
                _lane_load(ln, nxt, g1s, g2s, idx, stage, p, u, tau, sig, H, g1, g2, wu1, nstep,
                           nst, retry)
                nxt += 1
            else:
                idx[ln] = -1
                stage[ln] = 1
                p[ln] = 0.0
                u[ln] = 0.0
                active -= 1
    return nrec


@njit(cache=True)
def _lane_load(ln, i, g1s, g2s, idx, stage, p, u, tau, sig, H, g1, g2, wu1, nstep, nst, retry):
    """Start point i in lane ln: stage 1 from p = 0, u = 1 at its natural sigma scale."""
    a = g1s[i]
    b = g2s[i]
    idx[ln] = i
    stage[ln] = 1
    p[ln] = 0.0
    u[ln] = 1.0
    tau[ln] = 0.0
    sig[ln] = 0.0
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
        none = np.empty(0)
        rec = np.empty((0, 6))
        if b - a < _SMALL_BATCH:
            _lanes(g1[a:b], g2[a:b], eps, n, max_steps, tau_m[a:b], y_m[a:b], tau_i[a:b],
                   u_end[a:b], steps[a:b], status[a:b], NL_SMALL, none, none, rec)
        else:
            _lanes(g1[a:b], g2[a:b], eps, n, max_steps, tau_m[a:b], y_m[a:b], tau_i[a:b],
                   u_end[a:b], steps[a:b], status[a:b], NL, none, none, rec)


@njit(cache=True)
def _solve_traced(g1, g2, eps, n, max_steps, out, steps, status, xs, ws, rec):
    """One point (``g1``, ``g2`` arrays of size 1) in the small-batch lanes, its steps sampled
    into ``rec`` (see _lanes_ws); ``out`` rows tau_m, y_m, tau_i, u_end.  Returns the rows."""
    return _lanes(g1, g2, eps, n, max_steps, out[0], out[1], out[2], out[3], steps, status,
                  NL_SMALL, xs, ws, rec)
