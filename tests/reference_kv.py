"""Independent arbitrary-precision reference for the Kelvin-Voigt Hertz impact.

``reference_kv(g1, g2, end, dps)`` solves ``du/dtau = -g1 y^{3/2} - (3/2) g2 y^{1/2} u``,
``dy/dtau = u`` from ``u = 1, y = 0`` until the force vanishes (``end="force"``) or ``y = 0``
(``end="contact"``), and returns ``tau_m, y_m, tau_c, y_end, u_end, K`` as mpmath numbers.

Independent of ``viscoimpact.kelvin_voigt`` (which integrates a polynomial system in
``p = sqrt(y)`` against ``dtau = 2 p dsigma`` in double precision and finds the end events as
roots of step polynomials): the loading to ``u = 0`` is that of tests/reference.py (Puiseux
series in ``sqrt(tau)``, then Eq. (8) in ``tau`` with ``y^{1/2}`` expanded as a series, then
``u`` as the independent variable down to ``u = 0`` exactly), and the unloading is

* Eq. (8) in ``tau`` on ``(y, u)`` until the ratio ``r = w/(g1 y)`` of the force per unit
  ``y^{1/2}``, ``w = g1 y + (3/2) g2 u``, to its elastic part drops into [1/4, 1/2]; then
  ``w`` itself is the independent variable down to ``w = 0`` exactly (``end="force"``)::

      dtau/dw = 1/D, dy/dw = u/D, du/dw = -y^{1/2} w / D,  D = g1 u - (3/2) g2 y^{1/2} w < 0;

* or (``end="contact"``) Eq. (8) in ``tau`` until ``y`` is in [y_m/16, y_m/4], then
  ``p = sqrt(y)`` is the independent variable down to ``p = 0`` exactly::

      dtau/dp = 2 p/u,   du/dp = -2 g1 p^4/u - 3 g2 p^2   (u < 0 after u = 0).

No root is searched for.  Two integrals ride along as checks (``diagnostics=True``):
``I = int y^{3/2} dtau`` (first integral ``u + g2 y^{3/2} + g1 I = 1``) and the dissipated
work of the unloading ``W = (3/2) g2 int y^{1/2} u^2 dtau`` from ``u = 0`` on (energy
``u^2/2 + (2/5) g1 y^{5/2} + W = (2/5) g1 y_m^{5/2}``).
The unloading after ``u = 0`` is stiff at large ``s = g2/g1^{3/5}`` for ``end="contact"``
(overdamped creep back); keep that case to ``s <~ 10``.
"""

from __future__ import annotations

import math

from mpmath import mp, mpf

from viscoimpact.reference import _band_step, _conv, _horner, _sqrt_next, _stage1, _step_size

MAX_STEPS = 20000


def _inverse_next(d: list, q: list, k: int) -> mpf:
    """Coefficient k of q = 1/d (q[0..k-1] set)."""
    if k == 0:
        return 1 / d[0]
    return -mp.fdot(d[1 : k + 1], q[k - 1 :: -1]) / d[0]


def _coeffs_unload_tau(y0, u0, i0, w0, g1, g2, n):
    """Eq. (8) in tau on (y, u) with I' = y^{3/2}, W' = (3/2) g2 y^{1/2} u^2."""
    y = [y0] + [mpf(0)] * n
    u = [u0] + [mpf(0)] * n
    ii = [i0] + [mpf(0)] * n
    ww = [w0] + [mpf(0)] * n
    r = [mpf(0)] * (n + 1)
    ru = [mpf(0)] * (n + 1)
    for k in range(n):
        r[k] = _sqrt_next(y, r, k)
        yr = _conv(y, r, k)
        ru[k] = _conv(r, u, k)
        y[k + 1] = u[k] / (k + 1)
        u[k + 1] = (-g1 * yr - mpf(3) / 2 * g2 * ru[k]) / (k + 1)
        ii[k + 1] = yr / (k + 1)
        ww[k + 1] = mpf(3) / 2 * g2 * _conv(ru, u, k) / (k + 1)
    return y, u, ii, ww


def _coeffs_force_w(w0, tau0, y0, u0, i0, wd0, g1, g2, n):
    """Series in (w - w0) of tau, y, u, I, W with w = g1 y + (3/2) g2 u independent."""
    tau = [tau0] + [mpf(0)] * n
    y = [y0] + [mpf(0)] * n
    u = [u0] + [mpf(0)] * n
    ii = [i0] + [mpf(0)] * n
    wd = [wd0] + [mpf(0)] * n
    r = [mpf(0)] * (n + 1)  # sqrt(y)
    rw = [mpf(0)] * (n + 1)  # sqrt(y) w
    d = [mpf(0)] * (n + 1)  # D
    q = [mpf(0)] * (n + 1)  # 1/D
    uq = [mpf(0)] * (n + 1)
    yr = [mpf(0)] * (n + 1)  # y^{3/2}
    ruu = [mpf(0)] * (n + 1)  # sqrt(y) u^2
    ru = [mpf(0)] * (n + 1)
    for k in range(n):
        r[k] = _sqrt_next(y, r, k)
        rw[k] = r[k] * w0 + (r[k - 1] if k else 0)
        d[k] = g1 * u[k] - mpf(3) / 2 * g2 * rw[k]
        q[k] = _inverse_next(d, q, k)
        uq[k] = _conv(u, q, k)
        yr[k] = _conv(y, r, k)
        ru[k] = _conv(r, u, k)
        ruu[k] = _conv(ru, u, k)
        tau[k + 1] = q[k] / (k + 1)
        y[k + 1] = uq[k] / (k + 1)
        u[k + 1] = -_conv(rw, q, k) / (k + 1)
        ii[k + 1] = _conv(yr, q, k) / (k + 1)
        wd[k + 1] = mpf(3) / 2 * g2 * _conv(ruu, q, k) / (k + 1)
    return tau, y, u, ii, wd


def _binom_powers(p0: mpf, e: int, n: int) -> list:
    """Taylor coefficients of (p0 + h)^e in h, padded to n + 1."""
    c = [math.comb(e, j) * p0 ** (e - j) for j in range(e + 1)]
    return (c + [mpf(0)] * (n + 1))[: n + 1]


def _coeffs_contact_p(p0, tau0, u0, i0, wd0, g1, g2, n):
    """Series in (p - p0) of tau, u, I, W with p = sqrt(y) independent."""
    tau = [tau0] + [mpf(0)] * n
    u = [u0] + [mpf(0)] * n
    ii = [i0] + [mpf(0)] * n
    wd = [wd0] + [mpf(0)] * n
    p1 = _binom_powers(p0, 1, n)
    p2 = _binom_powers(p0, 2, n)
    p4 = _binom_powers(p0, 4, n)
    q = [mpf(0)] * (n + 1)  # 1/u
    for k in range(n):
        q[k] = _inverse_next(u, q, k)
        tau[k + 1] = 2 * _conv(p1, q, k) / (k + 1)
        p4q = _conv(p4, q, k)
        u[k + 1] = (-2 * g1 * p4q - 3 * g2 * p2[k]) / (k + 1)
        ii[k + 1] = 2 * p4q / (k + 1)
        wd[k + 1] = 3 * g2 * _conv(p2, u, k) / (k + 1)
    return tau, u, ii, wd


def _band_ratio(ys, us, g1, g2, h, lo, hi):
    """Step in (0, h] after which r = 1 + (3/2) g2 u / (g1 y) (decreasing) lies in [lo, hi]."""
    a, b = mpf(0), h
    for _ in range(300):
        mid = (a + b) / 2
        r = 1 + mpf(3) / 2 * g2 * _horner(us, mid) / (g1 * _horner(ys, mid))
        if r > hi:
            a = mid
        elif r < lo:
            b = mid
        else:
            return mid
    raise RuntimeError("ratio band search failed")


def _loading(g1, g2, eps, n):
    """Stage 1 of viscoimpact.reference to u = 0: returns tau_m, y_m, I, steps."""
    return _stage1(g1, g2, eps, n, MAX_STEPS)


def reference_kv(g1: float, g2: float, end: str = "force", dps: int = 30,
                 diagnostics: bool = False) -> dict:
    """Kelvin-Voigt impact to ~``dps`` digits for one ``g1 > 0, g2 > 0`` (module docstring)."""
    if end not in ("force", "contact"):
        raise ValueError(f"end must be 'force' or 'contact'; got {end!r}")
    with mp.workdps(dps + 15):
        g1 = mpf(g1)
        g2 = mpf(g2)
        if not (g1 > 0 and g2 > 0):
            raise ValueError("reference_kv needs g1 > 0 and g2 > 0")
        eps = mpf(10) ** -(dps + 5)
        n = int(math.ceil(-math.log(float(eps)) / 2)) + 1
        tau, y, i1, steps = _loading(g1, g2, eps, n)
        tau_m, y_m = tau, y
        u, wd = mpf(0), mpf(0)

        if end == "force":
            # Eq. (8) in tau until r = w/(g1 y) is in [1/4, 1/2]
            while 1 + mpf(3) / 2 * g2 * u / (g1 * y) > mpf(1) / 2:
                steps += 1
                if steps > MAX_STEPS:
                    raise RuntimeError("unloading (tau) did not finish")
                ys, uss, iis, wds = _coeffs_unload_tau(y, u, i1, wd, g1, g2, n)
                h = _step_size([ys, uss, iis, wds], eps)
                if 1 + mpf(3) / 2 * g2 * _horner(uss, h) / (g1 * _horner(ys, h)) < mpf(1) / 4:
                    h = _band_ratio(ys, uss, g1, g2, h, mpf(1) / 4, mpf(1) / 2)
                tau += h
                y, u, i1, wd = (_horner(ys, h), _horner(uss, h), _horner(iis, h),
                                _horner(wds, h))
            # w independent down to w = 0 exactly
            w = g1 * y + mpf(3) / 2 * g2 * u
            while w > 0:
                steps += 1
                if steps > MAX_STEPS:
                    raise RuntimeError("unloading (w) did not finish")
                ts, ys, uss, iis, wds = _coeffs_force_w(w, tau, y, u, i1, wd, g1, g2, n)
                h = min(_step_size([ts, ys, uss, iis, wds], eps), w)
                if h >= w * (1 - mpf(10) ** -(dps + 10)):
                    h = w
                tau, y, u, i1, wd = (_horner(ts, -h), _horner(ys, -h), _horner(uss, -h),
                                     _horner(iis, -h), _horner(wds, -h))
                w = w - h if h != w else mpf(0)
            y_end = y
        else:
            while y > y_m / 4:
                steps += 1
                if steps > MAX_STEPS:
                    raise RuntimeError("unloading (tau) did not finish")
                ys, uss, iis, wds = _coeffs_unload_tau(y, u, i1, wd, g1, g2, n)
                h = _step_size([ys, uss, iis, wds], eps)
                if _horner(ys, h) < y_m / 16:
                    h = _band_step(ys, h, y_m / 16, y_m / 4)
                tau += h
                y, u, i1, wd = (_horner(ys, h), _horner(uss, h), _horner(iis, h),
                                _horner(wds, h))
            p = mp.sqrt(y)
            while p > 0:
                steps += 1
                if steps > MAX_STEPS:
                    raise RuntimeError("unloading (p) did not finish")
                ts, uss, iis, wds = _coeffs_contact_p(p, tau, u, i1, wd, g1, g2, n)
                h = min(_step_size([ts, uss, iis, wds], eps), p)
                if h >= p * (1 - mpf(10) ** -(dps + 10)):
                    h = p
                tau, u, i1, wd = (_horner(ts, -h), _horner(uss, -h), _horner(iis, -h),
                                  _horner(wds, -h))
                p = p - h if h != p else mpf(0)
            y, y_end = mpf(0), mpf(0)
        tau_c, u_end = tau, u

    with mp.workdps(dps):
        out = {"tau_m": +tau_m, "y_m": +y_m, "tau_c": +tau_c, "y_end": +y_end,
               "u_end": +u_end, "K": +(u_end * u_end)}
        if diagnostics:
            with mp.workdps(dps + 15):
                first = u_end + g2 * y_end ** mpf(1.5) + g1 * i1 - 1
                energy = (u_end**2 / 2 + mpf(2) / 5 * g1 * (y_end ** mpf(2.5) - y_m ** mpf(2.5))
                          + wd)
            out["first_integral"] = +first
            out["energy"] = +energy
            out["steps"] = steps
    return out
