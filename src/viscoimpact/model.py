"""The two-stage impact solver of Eqs. (8)-(9).

Dimensionless problem (paper, Eqs. 8-9), u the speed, y the displacement, y_e = x^2 the squared
contact radius:

* stage 1 (loading, ``0 <= tau <= tau_m``), Eq. (8)::

      du/dtau = -g1 y^{3/2} - (3/2) g2 y^{1/2} u,   dy/dtau = u,   u(0) = 1, y(0) = 0,

  ending at ``u = 0`` (``tau = tau_m``, ``y = y_m``);
* stage 2 (unloading, ``tau > tau_m``), Eq. (9)::

      du/dtau = g1 y_e^{3/2},   dy_e/dtau = -u - g2 y_e^{3/2},   u(tau_m) = 0, y_e(tau_m) = y_m,

  ending at detachment ``y_e = 0`` (``tau = tau_i``); the restitution coefficient is
  ``K = u^2`` there and ``beta = g2 / (g1 tau_i)``.

How the singular ends are handled
---------------------------------
The right-hand sides carry ``y^{1/2}`` at ``tau = 0`` and ``y_e^{3/2}`` at detachment, which drop
the order of any Runge-Kutta method and let steps wander into ``y < 0``.  With the contact radius
``p = sqrt(y)`` (stage 1) or ``p = sqrt(y_e)`` (stage 2) and the new time ``dtau = 2 p dsigma``
both stages become *polynomial* systems, regular at both ends::

    stage 1:  dp/dsigma = u,            du/dsigma = -2 g1 p^4 - 3 g2 p^2 u,   dtau/dsigma = 2 p
    stage 2:  dp/dsigma = -u - g2 p^3,  du/dsigma = 2 g1 p^4,                 dtau/dsigma = 2 p

starting from ``p = 0, u = 1`` (stage 1) and ``p = sqrt(y_m), u = 0`` (stage 2).  They are
integrated by the Taylor-series method: the Taylor coefficients of a polynomial right-hand side
follow exactly from Cauchy-product recurrences, so there are no method coefficients to get wrong,
the order is high (``ORDER``) and each step carries its own polynomial dense output.  The step
size follows Jorba & Zou (Exp. Math. 14, 2005) from the last five coefficients of every
component (five, because with g2 = 0 the series are lacunary with period 5), each relative to
its own size in the step, so that even ``u ~ 1e-10`` at large viscosity keeps full relative
accuracy.  Both events are roots of a step's Taylor polynomial (``u(sigma) = 0`` and
``p(sigma) = 0``, each monotone in its stage), found by safeguarded Newton iteration on that
polynomial, so the solver lands *on* each event rather than interpolating across it.

Many points at once
-------------------
:func:`solve_impact` runs this method on ``NL`` points in lockstep, one per SIMD lane
(:mod:`viscoimpact.simd` emits the row arithmetic as LLVM vector instructions): both stages are
written as one polynomial system with per-lane coefficients, every lane keeps its own point,
stage, state and expansion scale, and a lane whose point is done takes the next one, so no
lane waits for another.  The step rule is the same Jorba-Zou rule (sizes refined once, its
logarithms to ~1e-3, well inside its safety factor), the events the same polynomial roots.  A
point's result does not depend on the batch it is solved in: every lane performs the same
floating-point operations.  :func:`trajectory` (and :mod:`viscoimpact.kelvin_voigt`) use the
scalar kernels (``_stage``).  Every loop is bounded: a point that finds no step size or takes
more than ``MAX_STEPS`` steps in a stage raises RuntimeError.

Limits: ``g2 = 0`` is Hertz's elastic impact (``K = 1``); ``g1 = 0`` has no elastic force: the
particle creeps to rest and never rebounds (``K = 0``, ``tau_m = tau_i = inf``,
``y_m = g2^{-2/3}`` from the first integral ``u = 1 - g2 y^{3/2}``, ``beta = inf``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import get_num_threads, literally, njit, prange

from .simd import vhorner, vstep, vtaylor

#: Taylor order of the integrator (fewest operations per solve at double precision, measured).
ORDER = 24
#: Default local relative tolerance of a Taylor step (the global error it yields is measured
#: against an independent 30-digit reference in the tests: <= 1e-12 relative in K and tau_i).
DEFAULT_RTOL = 1e-15
#: Largest s = g2/g1^{3/5} accepted (K ~ s^{-10/3} < 1e-100 beyond; Eq. 12 is exact there).
S_MAX = 1e30
#: Bound on the number of Taylor steps per stage: no input can hang the solver.
MAX_STEPS = 20000

#: how the solver works, for the provenance attributes of the results
SOLVER = (
    f"viscoimpact.solve_impact: Taylor series of order {ORDER} in the contact radius "
    "p = sqrt(y) and time dtau = 2 p dsigma (polynomial right-hand sides), Jorba-Zou step "
    "control per component, 16 points in SIMD lanes, events u = 0 and y_e = 0 as roots of the "
    "step polynomial"
)

_OK, _MAXSTEPS, _BADROOT, _NOSTEP = 0, 1, 2, 3
_STATUS = {
    _OK: "ok",
    _MAXSTEPS: f"more than MAX_STEPS = {MAX_STEPS} steps in a stage",
    _BADROOT: "no event root",
    _NOSTEP: "no step size: the Taylor series overflow at every scale tried",
}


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

#: lanes of the SIMD kernel for large batches, and for batches smaller than _SMALL_BATCH
NL, NL_SMALL = 16, 4
_SMALL_BATCH = 2 * NL
#: points per parallel chunk (at least; each chunk has its own lanes)
_CHUNK = 256
#: consecutive rescalings of H without a step before a point is given up (_NOSTEP)
_MAX_RETRIES = 60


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
    m = g1s.size
    P = np.zeros((n + 1, nl))
    U = np.zeros((n + 1, nl))
    T = np.zeros((n + 1, nl))
    A = np.zeros((n + 1, nl))
    W = np.zeros((n + 1, nl))
    S = np.zeros((6, nl))  # rows simd.S_PH .. simd.S_T, then:
    V = np.zeros((4, nl))  # h, p(h), u(h), tau(h)
    # per lane: point, stage, state, scale, parameters, results of stage 1, counters
    idx = np.full(nl, -1, np.int64)
    stage = np.ones(nl, np.int64)
    p = np.zeros(nl)
    u = np.zeros(nl)
    tau = np.zeros(nl)
    H = np.ones(nl)
    g1 = np.ones(nl)
    g2 = np.zeros(nl)
    wu1 = np.zeros(nl)
    tm = np.zeros(nl)
    pm = np.zeros(nl)
    nstep = np.zeros(nl, np.int64)
    nst = np.zeros(nl, np.int64)  # steps in the current stage
    retry = np.zeros(nl, np.int64)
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


@dataclass(frozen=True)
class ImpactResult:
    """Solution of Eqs. (8)-(9) for broadcast (g1, g2); all fields are numpy arrays or floats.

    ``tau_m``, ``y_m``: time and displacement at the end of stage 1 (u = 0);
    ``tau_i``: dimensionless impact duration (y_e = 0); ``u_e``: rebound speed;
    ``K = u_e**2``: restitution coefficient (kinetic-energy ratio); ``beta = g2/(g1 tau_i)``;
    ``s = g2/g1**(3/5)``: the single parameter K depends on; ``steps``: Taylor steps taken.
    """

    g1: np.ndarray
    g2: np.ndarray
    s: np.ndarray
    tau_m: np.ndarray
    y_m: np.ndarray
    tau_i: np.ndarray
    u_e: np.ndarray
    K: np.ndarray
    beta: np.ndarray
    steps: np.ndarray


def _check_array(name: str, x) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{name} must be a real number or array of reals; got {x!r}") from err
    bad = ~np.isfinite(a) | (a < 0)
    if np.any(bad):
        idx = np.flatnonzero(bad.ravel())[0]
        where = "" if a.ndim == 0 else f" (at flat index {idx})"
        raise ValueError(
            f"{name} must be finite and >= 0; got {a.ravel()[idx]!r}{where}"
        )
    return a


def solve_impact(g1, g2, rtol: float = DEFAULT_RTOL) -> ImpactResult:
    """Solve the two-stage impact, Eqs. (8)-(9), for ``g1 = G_i/G_0``, ``g2 = eta_i/(G_0 t_0)``.

    ``g1`` and ``g2`` are floats or arrays, broadcast together.  ``rtol`` is the local relative
    tolerance of a Taylor step (see the module docstring); the default gives a global relative
    error below 1e-12 in K and tau_i for s = g2/g1^{3/5} in [1e-6, 1e6] (tested against an
    independent 30-digit reference).  Returns an :class:`ImpactResult`; scalars in give 0-d
    arrays out.  Raises ValueError for NaN, infinite or negative input, naming the argument.
    """
    a1 = _check_array("g1", g1)
    a2 = _check_array("g2", g2)
    if not (isinstance(rtol, float | int) and 1e-16 <= float(rtol) < 1e-2):
        raise ValueError(f"rtol must be a number in [1e-16, 1e-2); got {rtol!r}")
    b1, b2 = np.broadcast_arrays(a1, a2)
    both0 = (b1 == 0) & (b2 == 0)
    if np.any(both0):
        raise ValueError("g1 and g2 are both zero: no contact force, the particle never stops")
    with np.errstate(divide="ignore", over="ignore"):
        big = (b1 > 0) & (b2 > S_MAX * b1**0.6)
    if np.any(big):
        j = np.flatnonzero(big.ravel())[0]
        raise ValueError(
            f"s = g2/g1^(3/5) must not exceed {S_MAX:g} (K < 1e-100: use Eq. 12); got g1="
            f"{b1.ravel()[j]!r}, g2={b2.ravel()[j]!r}"
        )
    shape = b1.shape
    f1 = np.ascontiguousarray(b1, dtype=float).ravel()
    f2 = np.ascontiguousarray(b2, dtype=float).ravel()
    m = f1.size
    tau_m = np.empty(m)
    y_m = np.empty(m)
    tau_i = np.empty(m)
    u_end = np.empty(m)
    steps = np.zeros(m, dtype=np.int64)
    status = np.zeros(m, dtype=np.int64)
    live = f1 > 0
    idx = np.flatnonzero(live)
    if idx.size:
        out = [np.empty(idx.size) for _ in range(4)]
        st = np.zeros(idx.size, dtype=np.int64)
        stat = np.zeros(idx.size, dtype=np.int64)
        _solve_batch(f1[idx], f2[idx], float(rtol), ORDER, MAX_STEPS, *out, st, stat,
                     get_num_threads())
        tau_m[idx], y_m[idx], tau_i[idx], u_end[idx] = out
        steps[idx] = st
        status[idx] = stat
    dead = ~live  # g1 = 0: purely viscous, stage 1 never ends (u decays to 0 only as tau -> inf)
    tau_m[dead] = np.inf
    tau_i[dead] = np.inf
    u_end[dead] = 0.0
    with np.errstate(divide="ignore"):
        y_m[dead] = f2[dead] ** (-2.0 / 3.0)
    if np.any(status != _OK):
        j = int(np.flatnonzero(status != _OK)[0])
        raise RuntimeError(
            f"solve_impact did not converge for g1={f1[j]!r}, g2={f2[j]!r} "
            f"({_STATUS[int(status[j])]} after {int(steps[j])} steps)"
        )
    K = u_end * u_end
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(f1 > 0, f2 / np.where(f1 > 0, f1, 1.0) ** 0.6, np.inf)
        beta = np.where(f1 > 0, f2 / (np.where(f1 > 0, f1, 1.0) * tau_i), np.inf)

    def r(x):
        return x.reshape(shape)

    return ImpactResult(
        g1=r(f1), g2=r(f2), s=r(s), tau_m=r(tau_m), y_m=r(y_m), tau_i=r(tau_i),
        u_e=r(u_end), K=r(K), beta=r(beta), steps=r(steps),
    )


def trajectory(g1: float, g2: float, nodes: int = 12, rtol: float = DEFAULT_RTOL) -> dict:
    """The solution of Eqs. (8)-(9) along the path, at ``nodes`` Gauss-Legendre points per step.

    Returns arrays over the samples: ``sigma`` (regularised time, dtau = 2 p dsigma) and the
    Gauss ``weight`` in sigma (so ``sum(weight * f)`` integrates f dsigma over the impact to
    the order of the steps), ``tau``, ``x`` = p (contact radius a/a0 = sqrt(y), or sqrt(y_e) in
    stage 2), ``u``, ``y`` (displacement: y = p^2 in stage 1, y = y_e + (g2/g1) u in stage 2,
    Eq. 9), ``stage`` (1 or 2); plus the scalars of :func:`solve_impact`.
    """
    g1 = float(_check_array("g1", g1))
    g2 = float(_check_array("g2", g2))
    if g1 == 0:
        raise ValueError("g1 = 0: stage 1 never ends (no rebound), there is no finite trajectory")
    if not isinstance(nodes, int) or nodes < 1:
        raise ValueError(f"nodes must be a positive integer; got {nodes!r}")
    r = solve_impact(g1, g2, rtol=rtol)
    x, w = np.polynomial.legendre.leggauss(nodes)
    xs, ws = 0.5 * (x + 1.0), 0.5 * w
    # the samples come from the scalar integrator (_stage): count its steps, then record them
    none = np.empty((0, 6))
    first = _solve_one(g1, g2, float(rtol), ORDER, MAX_STEPS, xs, ws, none)
    if first[5] != _OK:
        raise RuntimeError(f"trajectory did not converge for g1={g1!r}, g2={g2!r} "
                           f"({_STATUS[int(first[5])]} after {int(first[4])} steps)")
    rec = np.empty((int(first[4]) * nodes, 6))
    out = _solve_one(g1, g2, float(rtol), ORDER, MAX_STEPS, xs, ws, rec)
    rec = rec[: out[6]]
    stage = rec[:, 5].astype(np.int8)
    p, u = rec[:, 3], rec[:, 4]
    # stage-2 sigma restarts at 0: continue it from the end of stage 1
    s1 = stage == 1
    sigma = rec[:, 0].copy()
    sigma[~s1] += sigma[s1][-1] + 0.5 * rec[s1, 1][-1] if np.any(s1) else 0.0
    y = np.where(s1, p * p, p * p + g2 / g1 * u)
    return {
        "sigma": sigma, "weight": rec[:, 1], "tau": rec[:, 2], "x": p, "u": u, "y": y,
        "stage": stage, "tau_m": float(r.tau_m), "y_m": float(r.y_m),
        "tau_i": float(r.tau_i), "K": float(r.K),
    }
