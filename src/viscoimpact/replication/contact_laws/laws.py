"""The contact laws as force laws, their integrator, and the closed forms of the linear
spring-dashpot and the Hunt-Crossley family (:mod:`viscoimpact.replication.contact_laws`)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.integrate import IntegrationWarning, quad, solve_ivp
from scipy.optimize import brentq

from .core import _RTOL, _STICK, _positive, _restitution

# a generic integrator for F = sum c d^{i/4} v^j
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ForceLaw:
    """A normal force law ``F = sum_k coef_k d^{i_k/4} v^{j_k}`` (N) on a mass ``M`` (kg); the
    first term is the elastic one (``j = 0``), ``d`` the overlap (m), ``v`` its rate (m/s)."""

    M: float
    terms: tuple[tuple[float, int, int], ...]
    name: str = ""


def linear_law(M: float, k: float, c: float) -> ForceLaw:
    """F = k d + c v (N): Hooke spring and dashpot."""
    return ForceLaw(M, ((k, 4, 0), (c, 0, 1)), "linear")


def hertz_tsuji_law(M: float, k: float, e: float) -> ForceLaw:
    """F = k d^{3/2} + sqrt(5) |b| sqrt(M k) d^{1/4} v, b = ln e / sqrt(ln^2 e + pi^2): the
    Hertz law with the constant-e damping of LAMMPS coeff_restitution, LIGGGHTS, Yade, Chrono,
    MercuryDPM (module docstring)."""
    lb = np.log(e)
    g = np.sqrt(5.0) * abs(lb) / np.sqrt(lb * lb + np.pi**2) * np.sqrt(M * k)
    return ForceLaw(M, ((k, 6, 0), (g, 1, 1)), "hertz_tsuji")


def hertz_hc_law(M: float, k: float, c: float) -> ForceLaw:
    """F = k d^{3/2} + c d^{3/2} v: the Hunt-Crossley family, c = chi k / v0."""
    return ForceLaw(M, ((k, 6, 0), (c, 6, 1)), "hertz_hc")


def kelvin_voigt_law(M: float, k: float, A: float) -> ForceLaw:
    """F = k (d^{3/2} + A (3/2) d^{1/2} v): Brilliantov et al. (1996)."""
    return ForceLaw(M, ((k, 6, 0), (1.5 * k * A, 2, 1)), "kelvin_voigt")


def linear_hc_law(M: float, k: float, d: float) -> ForceLaw:
    """F = k x (1 + d v): Drake's point contact (linear spring, Hunt-Crossley dissipation)."""
    return ForceLaw(M, ((k, 4, 0), (k * d, 4, 1)), "linear_hc")


def integrate_law(law: ForceLaw, U: float, no_tension: bool = False,
                  rtol: float = _RTOL) -> tuple[float, float]:
    """Restitution coefficient and contact time (s) of ``law`` for an impact at ``U`` (m/s).

    The motion ``M d'' = -F(d, d')``, ``d(0) = 0``, ``d'(0) = U`` is integrated in
    ``p = d^{1/4}`` with ``dt = 4 p^3 dsigma`` (``dp/dsigma = v``, ``dv/dsigma = -4 p^3 F/M``,
    polynomial for every term ``d^{i/4} v^j``) after scaling by ``U`` and the length at which
    the elastic term balances ``M U^2``; scipy DOP853, relative tolerance ``rtol``.  The
    contact ends at ``d = 0`` or, with ``no_tension``, where the force vanishes (the particle
    then leaves freely).  Returns ``(e, t_c)``.
    """
    U = _positive("U", U)
    M = _positive("law.M", law.M)
    if not law.terms or law.terms[0][2] != 0:
        raise ValueError("law.terms must start with the elastic term (j = 0)")
    cs, i_s, _ = law.terms[0]
    cs = _positive("elastic coefficient", cs) / M
    L = (U * U / cs) ** (1.0 / (i_s / 4.0 + 1.0))
    T = L / U
    hat = [(c / M * L ** (i / 4.0 + 1.0) * U ** (j - 2), i, j) for c, i, j in law.terms]
    i0 = min(i for _, i, _ in hat)

    def force(p, u):
        return sum(c * p**i * u**j for c, i, j in hat)

    def rhs(_s, y):
        p, u, _t = y
        w = 4.0 * p**3
        return [u, -w * force(p, u), w]

    def ev_p(_s, y):
        return y[0]

    def ev_f(_s, y):
        p, u = y[0], y[1]
        return sum(c * p ** (i - i0) * u**j for c, i, j in hat)

    ev_p.terminal = True
    ev_p.direction = -1
    ev_f.terminal = True
    ev_f.direction = -1
    events = [ev_p, ev_f] if no_tension else [ev_p]
    sol = solve_ivp(rhs, (0.0, 1e6), [0.0, 1.0, 0.0], method="DOP853", rtol=rtol,
                    atol=rtol * 1e-3, events=events)
    if sol.status != 1:
        raise RuntimeError(f"integrate_law: no end of contact found for {law.name} at U={U!r} "
                           f"({sol.message})")
    _p, u, t = sol.y[:, -1]
    return float(-u), float(t * T)


# --------------------------------------------------------------------------------------------
# closed forms: linear spring-dashpot and the Hunt-Crossley family
# --------------------------------------------------------------------------------------------

def hertz_const_e_restitution(e_input: float, no_tension: bool = False) -> float:
    """Realised e of the Hertz constant-e law (:func:`hertz_tsuji_law`) entered with
    ``e_input``: that of the linear oscillator with the same damping ratio
    ``zeta(e_input)``, i.e. ``e_input`` itself when the force may pull and Schwager & Poschel's
    clipped value (:func:`linear_response`) when it may not.  Antypov & Elliott (EPL 94, 50004,
    2011) map the damped Hertzian spring of this law onto the linear one; the tests confirm the
    equality to 1e-10 by integrating both laws, with and without clipping."""
    z = damping_ratio(e_input)
    return linear_response(z, 1.0, no_tension)[0]


def damping_ratio(e: float) -> float:
    """zeta = -ln e / sqrt(pi^2 + ln^2 e), the damping ratio of a linear oscillator that
    returns ``e`` when its force may pull (LAMMPS hooke coeff_restitution, Yade ViscElMat)."""
    lb = np.log(_restitution("e", e))
    return -lb / np.sqrt(np.pi**2 + lb * lb)


def linear_response(zeta: float, omega0: float, no_tension: bool = False) -> tuple[float, float]:
    """(e, t_c) of ``d'' + 2 zeta omega0 d' + omega0^2 d = 0`` started at d = 0 (underdamped,
    0 <= zeta < 1).  Contact to ``d = 0``: ``omega t_c = pi``, ``e = exp(-zeta omega0 t_c)``;
    ``no_tension`` (force ``omega0^2 d + 2 zeta omega0 d'`` clipped): the contact ends where the
    force vanishes, ``omega t_c = pi - atan2(2 b omega, omega^2 - b^2)``, ``b = zeta omega0``,
    ``e = exp(-b t_c)`` (Schwager & Poschel 2007; Yade get_en_from_cn)."""
    if not (0.0 <= zeta < 1.0):
        raise ValueError(f"zeta must be in [0, 1) (underdamped); got {zeta!r}")
    omega0 = _positive("omega0", omega0)
    b = zeta * omega0
    w = omega0 * np.sqrt(1.0 - zeta * zeta)
    phase = np.pi - (np.arctan2(2.0 * b * w, w * w - b * b) if no_tension else 0.0)
    tc = phase / w
    return float(np.exp(-b * tc)), float(tc)


def _f(x: float) -> float:
    return x - np.log1p(x)


def _psi(y: float) -> float:
    """(y - ln(1+y))/y^2, by its series for small y."""
    if abs(y) < 1e-3:
        return 0.5 - y / 3 + y * y / 4 - y**3 / 5 + y**4 / 6 - y**5 / 7
    return (y - np.log1p(y)) / (y * y)


def _hc_end(x0: float) -> tuple[float, float]:
    """(e, z) of the Hunt-Crossley family at ``x0``, with ``z = 1 - e x0`` (> 0) computed
    without cancellation; see :func:`hc_restitution`."""
    x0 = float(x0)
    if not (np.isfinite(x0) and x0 >= 0):
        raise ValueError(f"x0 must be finite and >= 0; got {x0!r}")
    if x0 == 0.0:
        return 1.0, 1.0
    if x0 < 0.05:
        n = np.arange(2, 60)
        sign = (-1.0) ** n

        def h(e):
            return float(np.sum(x0 ** (n - 2) * (e**n - sign) / n))

        e = brentq(h, 0.0, 1.0, xtol=1e-16, rtol=1e-15)
        return e, 1.0 - e * x0
    # with z = 1 + x_e = 1 - e x0 > 0: z - 1 - ln z = f(x0), solved for ln z (z underflows
    # towards the sticking limit e -> 1/x0 of large x0)
    F = _f(x0)

    def g(lz):
        return np.expm1(lz) - lz - F

    lz = brentq(g, -(F + 2.0), 0.0, xtol=1e-300, rtol=1e-15)
    return float(-np.expm1(lz) / x0), float(np.exp(lz))


def hc_restitution(x0: float) -> float:
    """e of ``F = k d^n (1 + a v)`` for ``x0 = a U`` (any spring exponent n): the root in
    (0, min(1, 1/x0)) of ``f(-e x0) = f(x0)``, ``f(x) = x - ln(1 + x)``, from the first integral
    ``int v dv/(1 + a v) = -(k/M) int d^n dd`` between ``d = 0`` at impact and at separation.
    Small ``x0``: the series ``sum_n x0^{n-2} (e^n - (-1)^n)/n`` of f's difference; otherwise
    solved for ``ln(1 - e x0)``, accurate up to the sticking limit ``e -> 1/x0``."""
    return _hc_end(x0)[0]


def chi_exact(e: float) -> float:
    """The exact ``x0 = chi`` at which ``hc_restitution(x0) = e``: the root in (0, 1/e) of
    ``ln(1 + x) - ln(1 - e x) = (1 + e) x`` (tends to Hunt & Crossley's 3(1-e)/2 as e -> 1)."""
    e = _restitution("e", e)

    def g(x):
        return np.log1p(x) - np.log1p(-e * x) - (1.0 + e) * x

    lo = 1e-6 * (1.0 - e)
    while g(lo) >= 0:  # tiny x: g ~ x^2 (e^2 - 1)/2 < 0
        lo *= 0.1

    # in ln z, z = 1 - e x (z underflows as e -> 0, where x -> 1/e)
    def h(lz):
        x = -np.expm1(lz) / e
        return np.log1p(x) - (1.0 + e) * x - lz

    lz = brentq(h, -(1.0 + e) / e - 2.0, np.log1p(-e * lo), xtol=1e-300, rtol=1e-15)
    return float(-np.expm1(lz) / e)


def hc_contact_time(x0: float, n: float = 1.5) -> float:
    """Dimensionless contact time of ``F = k d^n (1 + a v)``, ``x0 = a U``, in the unit
    ``T = L/U``, ``L = (M U^2/k)^{1/(n+1)}``: with ``w = v/U``,
    ``t = int_{-e}^{1} dw / (d(w)^n (1 + x0 w))``, ``d^{n+1} = (n+1) (F(1) - F(w))``,
    ``F(w) = int_0^w s ds/(1 + x0 s)``; the endpoint singularities ``|w - w_end|^{-n/(n+1)}``
    are left to the weight of scipy's QAWS (``quad(..., weight='alg')``).  ``x0 = 0``: Hertz,
    ``(4/5)^{3/5} B(2/5, 1/2)`` for n = 3/2, ``pi`` for n = 1.  Near the sticking limit
    (``1 - x0 e < 1e-12``: the speed nears ``-1/a``, where the force vanishes while the
    overlap has not) the time grows without bound and ``inf`` is returned."""
    e, c = _hc_end(x0)
    if c < _STICK:
        return np.inf
    a = n / (n + 1.0)

    def ratio(w):
        # (F(1) - F(w)) / ((1 - w)(w + e)), from whichever end is nearer (no cancellation)
        if w + e < 1.0 - w:
            y = x0 * (w + e) / c
            return (e - _psi(y) * (w + e) / c) / (c * (1.0 - w))
        q = 1.0 + x0 * w
        y = x0 * (1.0 - w) / q
        return (w + _psi(y) * (1.0 - w) / q) / (q * (w + e))

    def g(w):
        return ((n + 1.0) * ratio(w)) ** (-a) / (1.0 + x0 * w)

    # each end's singularity goes to the QAWS weight of its own piece; 1/(1 + x0 w) peaks at
    # the lower end when c = 1 - x0 e is small (near sticking), which bisection resolves
    m = 0.5 * (1.0 - e)
    opts = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 400}
    with warnings.catch_warnings():
        # QAWS flags roundoff only near sticking (x0 ~ 20: still 3e-9 against integrate_law)
        warnings.simplefilter("ignore", IntegrationWarning)
        lo, _ = quad(lambda w: g(w) * (1.0 - w) ** -a, -e, m, weight="alg", wvar=(-a, 0.0),
                     **opts)
        hi, _ = quad(lambda w: g(w) * (w + e) ** -a, m, 1.0, weight="alg", wvar=(0.0, -a),
                     **opts)
    return float(lo + hi)

