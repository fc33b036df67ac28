"""Independent arbitrary-precision reference for the impact problem, Eqs. (8)-(9).

``reference_impact(g1, g2, dps)`` returns ``tau_m, y_m, tau_i, K`` as mpmath ``mpf`` values.

Why it is independent of ``viscoimpact.model``
----------------------------------------------
The solver integrates *polynomial* systems in ``p = sqrt(y)`` against a stretched time
``dtau = 2 p dsigma`` in double precision and finds both events as roots of a step polynomial.
This module instead integrates Eqs. (8)-(9) in the paper's own variables and, near each event,
makes the event variable the *independent* variable, so that no root is ever searched for:

1. stage 1, start -- Puiseux series in ``t = sqrt(tau)``: with ``y = t^2 w(t)``, Eq. (8) gives
   ``w + t w'/2 = u`` and ``du/dt = -2 g1 t^4 w^{3/2} - 3 g2 t^2 w^{1/2} u``, ``u(0) = w(0) = 1``,
   whose coefficients follow from a triangular recurrence (``sqrt`` of a series by
   ``s^2 = w``).  It is summed at ``t0`` where the tail is below the tolerance.
2. stage 1, bulk -- Eq. (8) itself on ``(y, u)`` in ``tau``; ``y^{1/2}`` and ``y^{3/2}`` are
   expanded as series (``r^2 = y``, ``y^{3/2} = y r``), not removed by a change of variables.
3. stage 1, end -- once ``u`` is small, ``u`` is the independent variable:
   ``dtau/du = 1/f``, ``dy/du = u/f``, ``f = -y^{1/2} (g1 y + (3/2) g2 u)``, integrated to
   ``u = 0`` exactly, which gives ``tau_m`` and ``y_m``.
4. stage 2, bulk -- Eq. (9) on ``(y_e, u)`` in ``tau`` while ``y_e > y_m/4``.
5. stage 2, end -- ``p = sqrt(y_e)`` is the independent variable:
   ``dtau/dp = -2p/(u + g2 p^3)``, ``du/dp = -2 g1 p^4/(u + g2 p^3)`` (analytic at ``p = 0``),
   integrated to ``p = 0`` exactly, which gives ``tau_i`` and ``K = u^2``.

Every piece is a Taylor-series method in mpmath arithmetic at ``dps + 15`` working digits, order
``N = -ln(eps)/2 + 1`` with local tolerance ``eps = 10^-(dps+5)`` and the step from the last two
coefficients of every component relative to that component's own size over the step (so that
``u ~ 1e-10`` at large viscosity keeps its relative accuracy).  Accuracy: the tests check that
``dps = 30`` and ``dps = 40`` agree to better than 1e-25 relative, that ``g2 = 0`` reproduces
Hertz's closed forms to ~1e-28, and that the stage-1 first integral
``u + g2 y^{3/2} + g1 int y^{3/2} dtau = 1`` holds at ``u = 0`` and the stage-2 energy balance
``u^2/2 + (2/5) g1 y_e^{5/2} + g1 g2 int y_e^3 dtau = (2/5) g1 y_m^{5/2}`` at ``y_e = 0``, both
integrals being carried along as extra components (``diagnostics=True``).
Runtime: roughly 0.1-0.4 s per (g1, g2) at ``dps = 30`` and 1.5 times that at ``dps = 40``
(more steps at large ``s = g2/g1^{3/5}``, where the stages are multi-scale).
"""

from __future__ import annotations

import math

from mpmath import mp, mpf

MAX_STEPS = 5000


def _conv(a: list, b: list, k: int) -> mpf:
    """Coefficient k of the product of series a and b (Cauchy product)."""
    return mp.fdot(a[: k + 1], b[k::-1])


def _sqrt_next(y: list, r: list, k: int) -> mpf:
    """Coefficient k of r = sqrt(y), from r^2 = y (r[0] must be set)."""
    if k == 0:
        return mp.sqrt(y[0])
    s = mp.fdot(r[1:k], r[k - 1 : 0 : -1]) if k > 1 else mpf(0)
    return (y[k] - s) / (2 * r[0])


def _series(n: int, *heads) -> list[list]:
    """One series of order n per constant term in ``heads`` (its other coefficients 0)."""
    return [[h] + [mpf(0)] * n for h in heads]


def _horner(c: list, h: mpf) -> mpf:
    s = mpf(0)
    for ck in reversed(c):
        s = s * h + ck
    return s


def _step_size(comps: list[list], eps: mpf) -> mpf:
    """Step after which the last two terms of every series are <= eps times that series' size."""
    n = len(comps[0]) - 1
    norm = max(abs(c[0]) for c in comps) or mpf(1)
    h = mp.inf
    for c in comps:
        for k in (n - 1, n):
            if c[k]:
                h = min(h, (eps * norm / abs(c[k])) ** (mpf(1) / k))
    for _ in range(2):
        hn = mp.inf
        for c in comps:
            size = max(abs(c[j]) * h**j for j in range(n - 1))
            for k in (n - 1, n):
                if c[k] and size:
                    hn = min(hn, (eps * size / abs(c[k])) ** (mpf(1) / k))
        h = hn if hn != mp.inf else h
    if not mp.isfinite(h) or h <= 0:
        raise RuntimeError(f"no usable Taylor step (h = {h})")
    return h


# --- Taylor coefficients of the five formulations ---------------------------------------------


def _puiseux(g1: mpf, g2: mpf, m: int) -> tuple[list, list, list]:
    """Series in t = sqrt(tau) of u, w = y/t^2 and I = int_0^tau y^{3/2} dtau (stage 1 start)."""
    # s = sqrt(w), ws = w^{3/2}, su = w^{1/2} u
    u, w, s, ws, su = _series(m, mpf(1), mpf(1), mpf(0), mpf(0), mpf(0))
    for k in range(m):
        s[k] = _sqrt_next(w, s, k)
        ws[k] = _conv(w, s, k)
        su[k] = _conv(s, u, k)
        # (k+1) u_{k+1} = -2 g1 [w^{3/2}]_{k-4} - 3 g2 [w^{1/2} u]_{k-2}
        a = -2 * g1 * ws[k - 4] if k >= 4 else mpf(0)
        b = -3 * g2 * su[k - 2] if k >= 2 else mpf(0)
        u[k + 1] = (a + b) / (k + 1)
        w[k + 1] = 2 * u[k + 1] / (k + 3)
    # I(t) = 2 int_0^t t'^4 w^{3/2} dt' = sum_j 2 ws_j t^{j+5} / (j+5)
    (i_ser,) = _series(m, mpf(0))
    for j in range(m - 4):
        i_ser[j + 5] = 2 * ws[j] / (j + 5)
    return u, w, i_ser


def _coeffs_stage1_tau(y0, u0, i0, g1, g2, n):
    """Eq. (8) in tau on (y, u), plus I' = y^{3/2}."""
    y, u, ii, r = _series(n, y0, u0, i0, mpf(0))
    for k in range(n):
        r[k] = _sqrt_next(y, r, k)
        w = _conv(y, r, k)  # y^{3/2}
        v = _conv(r, u, k)  # y^{1/2} u
        y[k + 1] = u[k] / (k + 1)
        u[k + 1] = (-g1 * w - mpf(3) / 2 * g2 * v) / (k + 1)
        ii[k + 1] = w / (k + 1)
    return y, u, ii


def _coeffs_stage1_u(u0, tau0, y0, i0, g1, g2, n):
    """Stage 1 with u independent: tau' = 1/f, y' = u/f, I' = y^{3/2}/f."""
    tau, y, ii = _series(n, tau0, y0, i0)
    useries = [u0, mpf(1)] + [mpf(0)] * (n - 1)
    # a = g1 y + (3/2) g2 u, f = -r a, q = 1/f, yr = y^{3/2}
    r, a, f, q, yr = _series(n, *[mpf(0)] * 5)
    for k in range(n):
        r[k] = _sqrt_next(y, r, k)
        a[k] = g1 * y[k] + mpf(3) / 2 * g2 * useries[k]
        f[k] = -_conv(r, a, k)
        if k == 0:
            q[0] = 1 / f[0]
        else:
            q[k] = -mp.fdot(f[1 : k + 1], q[k - 1 :: -1]) / f[0]
        yr[k] = _conv(y, r, k)
        tau[k + 1] = q[k] / (k + 1)
        y[k + 1] = (u0 * q[k] + (q[k - 1] if k else 0)) / (k + 1)
        ii[k + 1] = _conv(yr, q, k) / (k + 1)
    return tau, y, ii


def _coeffs_stage2_tau(ye0, u0, j0, g1, g2, n):
    """Eq. (9) in tau on (y_e, u), plus J' = y_e^3."""
    ye, u, jj, r, w = _series(n, ye0, u0, j0, mpf(0), mpf(0))  # w = y_e^{3/2}
    for k in range(n):
        r[k] = _sqrt_next(ye, r, k)
        w[k] = _conv(ye, r, k)
        ye[k + 1] = (-u[k] - g2 * w[k]) / (k + 1)
        u[k + 1] = g1 * w[k] / (k + 1)
        jj[k + 1] = _conv(w, w, k) / (k + 1)
    return ye, u, jj


def _binom_powers(p0: mpf, e: int) -> list:
    """Taylor coefficients of (p0 + h)^e in h."""
    return [math.comb(e, j) * p0 ** (e - j) for j in range(e + 1)]


def _coeffs_stage2_p(p0, tau0, u0, j0, g1, g2, n):
    """Stage 2, p = sqrt(y_e) independent: tau' = -2p/D, u' = -2 g1 p^4/D, D = u + g2 p^3,
    plus J' = y_e^3 dtau/dp = -2 p^7/D."""
    tau, u, jj = _series(n, tau0, u0, j0)
    p3 = _binom_powers(p0, 3) + [mpf(0)] * n
    p4 = _binom_powers(p0, 4)
    p7 = _binom_powers(p0, 7)
    d, q = _series(n, mpf(0), mpf(0))  # q = 1/D
    for k in range(n):
        d[k] = u[k] + g2 * p3[k]
        if k == 0:
            q[0] = 1 / d[0]
        else:
            q[k] = -mp.fdot(d[1 : k + 1], q[k - 1 :: -1]) / d[0]
        pq = p0 * q[k] + (q[k - 1] if k else 0)
        p4q = mp.fdot(p4[: min(k, 4) + 1], q[k::-1][: min(k, 4) + 1])
        p7q = mp.fdot(p7[: min(k, 7) + 1], q[k::-1][: min(k, 7) + 1])
        tau[k + 1] = -2 * pq / (k + 1)
        u[k + 1] = -2 * g1 * p4q / (k + 1)
        jj[k + 1] = -2 * p7q / (k + 1)
    return tau, u, jj


# --- the driver --------------------------------------------------------------------------------


def _band_step(series: list, h: mpf, lo_val: mpf, hi_val: mpf) -> mpf:
    """A step in (0, h] after which the decreasing series lands in [lo_val, hi_val]."""
    lo, hi = mpf(0), h
    for _ in range(200):
        mid = (lo + hi) / 2
        v = _horner(series, mid)
        if v > hi_val:
            lo = mid
        elif v < lo_val:
            hi = mid
        else:
            return mid
    raise RuntimeError("band search failed")


def _stage1(g1: mpf, g2: mpf, eps: mpf, n: int,
            max_steps: int = MAX_STEPS) -> tuple[mpf, mpf, mpf, int]:
    """Stage 1 (Eq. 8) to u = 0 exactly, at the working precision: a Puiseux series in
    t = sqrt(tau) off the square root at impact, Taylor steps in tau while u is large, then u as
    the independent variable down to u = 0.  Returns tau_m, y_m, the integral of y^{3/2} dtau
    and the steps taken (shared with the Kelvin-Voigt reference, whose loading is the same)."""
    steps = 0
    m = 3 * n
    us, ws, i_ser = _puiseux(g1, g2, m)
    t0 = mp.inf
    for c in (us, ws):
        for k in range(m - 8, m + 1):
            if c[k]:
                t0 = min(t0, (eps / abs(c[k])) ** (mpf(1) / k))
    t0 = t0 / 2
    tau = t0**2
    y = tau * _horner(ws, t0)
    u = _horner(us, t0)
    i1 = _horner(i_ser, t0)
    while True:  # in tau until u <= theta (then u is a good independent variable)
        theta = min(mpf(1) / 2, 2 * g1 * y / (3 * g2)) if g2 > 0 else mpf(1) / 2
        if u <= theta:
            break
        steps = _counted(steps, "stage 1 (tau)", max_steps)
        h, (y, u, i1) = _tau_step(_coeffs_stage1_tau(y, u, i1, g1, g2, n), 1, theta / 2, theta,
                                  eps)
        tau += h
    while u > 0:  # u independent, down to u = 0 exactly
        steps = _counted(steps, "stage 1 (u)", max_steps)
        u, (tau, y, i1) = _end_step(_coeffs_stage1_u(u, tau, y, i1, g1, g2, n), u, eps)
    return tau, y, i1, steps


def _counted(steps: int, stage: str, max_steps: int = MAX_STEPS) -> int:
    """``steps + 1``; RuntimeError if that is beyond ``max_steps``."""
    if steps + 1 > max_steps:
        raise RuntimeError(f"{stage} did not finish")
    return steps + 1


def _tau_step(coeffs: list[list], watch: int, lo: mpf, hi: mpf, eps: mpf) -> tuple:
    """A Taylor step in tau: its size h, shortened where the falling component ``watch``
    would drop below ``lo`` so that it lands in [lo, hi], and the components after it."""
    h = _step_size(coeffs, eps)
    if _horner(coeffs[watch], h) < lo:
        h = _band_step(coeffs[watch], h, lo, hi)
    return h, [_horner(c, h) for c in coeffs]


def _end_step(coeffs: list[list], x: mpf, eps: mpf) -> tuple:
    """A Taylor step down the independent variable ``x`` towards 0, ending on 0 exactly:
    the new x and the components there."""
    h = min(_step_size(coeffs, eps), x)
    if h >= x * (1 - mpf(10) ** -(mp.dps - 5)):
        h = x
    return x - h if h != x else mpf(0), [_horner(c, -h) for c in coeffs]


def reference_impact(g1: float, g2: float, dps: int = 30, diagnostics: bool = False) -> dict:
    """Solve Eqs. (8)-(9) to ~``dps`` digits for one ``g1 > 0, g2 >= 0`` (see module docstring).

    Returns ``dict(tau_m, y_m, tau_i, K)`` of mpf.  With ``diagnostics`` also ``I1``, the
    stage-1 integral of ``y^{3/2} dtau`` (first integral of Eq. 8: ``g2 y_m^{3/2} + g1 I1 = 1``),
    ``J2``, the stage-2 integral of ``y_e^3 dtau`` (energy balance of Eq. 9:
    ``K = (4/5) g1 y_m^{5/2} - 2 g1 g2 J2``), and ``steps``, the number of Taylor steps.
    """
    with mp.workdps(dps + 15):
        g1 = mpf(g1)
        g2 = mpf(g2)
        if not g1 > 0 or g2 < 0:
            raise ValueError("reference_impact needs g1 > 0 and g2 >= 0")
        eps = mpf(10) ** -(dps + 5)
        n = int(math.ceil(-math.log(float(eps)) / 2)) + 1

        # 1.-3. stage 1: Puiseux start, then tau, then u as independent variable
        tau, y, i1, steps = _stage1(g1, g2, eps, n)
        tau_m, y_m = tau, y

        # 4. stage 2 in tau until y_e <= y_m / 4
        ye, u, j2 = y_m, mpf(0), mpf(0)
        while ye > y_m / 4:
            steps = _counted(steps, "stage 2 (tau)")
            h, (ye, u, j2) = _tau_step(_coeffs_stage2_tau(ye, u, j2, g1, g2, n), 0, y_m / 16,
                                       y_m / 4, eps)
            tau += h

        # 5. stage 2 with p = sqrt(y_e) independent, down to p = 0 exactly
        p = mp.sqrt(ye)
        while p > 0:
            steps = _counted(steps, "stage 2 (p)")
            p, (tau, u, j2) = _end_step(_coeffs_stage2_p(p, tau, u, j2, g1, g2, n), p, eps)
        tau_i, k_rest = tau, u * u

    with mp.workdps(dps):
        out = {"tau_m": +tau_m, "y_m": +y_m, "tau_i": +tau_i, "K": +k_rest}
        if diagnostics:
            out["I1"] = +i1
            out["J2"] = +j2
            out["steps"] = steps
    return out
