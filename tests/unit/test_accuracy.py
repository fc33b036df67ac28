"""The double-precision solver against the independent 30-digit reference, viscoimpact.reference
(re-exported by tests/reference.py).

The reference itself is checked first: against Hertz's closed forms (g2 = 0), the stage-1 first
integral and the stage-2 energy balance, its own convergence in precision (dps 30 vs 40), the
exact scaling law of Eqs. (8)-(9) (paper, after Eq. 9), the paper's small- and large-viscosity
asymptotics (Eqs. 11-12), and a re-solution of one case with mpmath's own ODE integrator.
"""

from __future__ import annotations

import numpy as np
import pytest
from mpmath import mp, mpf
from reference import _horner, _puiseux, reference_impact

from viscoimpact import solve_impact

# the 30-digit reference fixture takes ~10 s: make test, not make test-unit
pytestmark = pytest.mark.slow

S_VALUES = [1e-6, 1e-4, 1e-2, 0.3, 1.0, 10.0, 1e2, 1e4, 1e6]
G1_VALUES = [1e-3, 1.0, 50.0]
QUANTITIES = ("tau_m", "y_m", "tau_i", "K")
#: required relative accuracy of the solver, per quantity
TOLERANCE = {"tau_m": 1e-8, "y_m": 1e-8, "tau_i": 1e-10, "K": 1e-10}


def _hertz(g1: mpf) -> dict:
    """Elastic impact (g2 = 0), Panovko [1]: K = 1, tau_m = tau_i / 2."""
    tau_i = (mpf(4) / 5) ** (mpf(3) / 5) * mp.beta(mpf(2) / 5, mpf(1) / 2) * g1 ** (-mpf(2) / 5)
    return {"tau_m": tau_i / 2, "y_m": (5 / (4 * g1)) ** (mpf(2) / 5), "tau_i": tau_i, "K": mpf(1)}


#: extra (g1, s) points, log-uniform, fixed seed: between the grid's values
_RNG = np.random.default_rng(20240611)
RANDOM_POINTS = [(10 ** _RNG.uniform(-4, 3), 10 ** _RNG.uniform(-6, 6)) for _ in range(12)]


@pytest.fixture(scope="module")
def cases():
    """(g1, g2, reference) over the grid of s = g2/g1^{3/5} and g1 plus the random points,
    computed once per module (about 0.1-0.35 s each)."""
    points = [(g1, s) for g1 in G1_VALUES for s in S_VALUES] + RANDOM_POINTS
    out = []
    for g1, s in points:
        g2 = s * g1**0.6
        out.append((g1, g2, reference_impact(g1, g2, diagnostics=True)))
    return out


def test_solver_against_reference(cases):
    g1 = np.array([c[0] for c in cases])
    g2 = np.array([c[1] for c in cases])
    r = solve_impact(g1, g2)
    lines = []
    worst = {}
    with mp.workdps(30):
        for q in QUANTITIES:
            vals = zip(getattr(r, q), cases, strict=True)
            err = np.array([float(abs(mpf(float(v)) / c[2][q] - 1)) for v, c in vals])
            j = int(np.argmax(err))
            worst[q] = err[j]
            lines.append(
                f"{q}: max rel err {err[j]:.2e} at g1={g1[j]:g}, s={r.s[j]:.3g}; "
                f"s<=1: {err[r.s <= 1.01].max():.2e}, s>1: {err[r.s > 1.01].max():.2e}"
            )
    report = "\n".join(lines)
    print("\nsolver vs 30-digit reference\n" + report)
    bad = [q for q in QUANTITIES if not worst[q] <= TOLERANCE[q]]
    assert not bad, f"tolerance exceeded for {bad}:\n{report}"


def test_reference_first_integral_and_energy(cases):
    with mp.workdps(30):
        for g1, g2, ref in cases:
            g1m, g2m = mpf(g1), mpf(g2)
            # Eq. (8): u + g2 y^{3/2} + g1 int y^{3/2} dtau = 1, at u = 0
            fi = g2m * ref["y_m"] ** mpf(1.5) + g1m * ref["I1"] - 1
            assert abs(fi) < mpf(10) ** -27, (g1, g2, fi)
            # Eq. (9): K = (4/5) g1 y_m^{5/2} - 2 g1 g2 int y_e^3 dtau (cancels at large s)
            e0 = mpf(4) / 5 * g1m * ref["y_m"] ** mpf(2.5)
            assert abs(e0 - 2 * g1m * g2m * ref["J2"] - ref["K"]) < mpf(10) ** -27 * e0


@pytest.mark.parametrize("g1", [1e-3, 1.0, 50.0])
def test_reference_hertz(g1):
    ref = reference_impact(g1, 0.0)
    with mp.workdps(30):
        exact = _hertz(mpf(g1))
        for q in QUANTITIES:
            assert abs(ref[q] / exact[q] - 1) < mpf(10) ** -27, (q, ref[q], exact[q])


@pytest.mark.parametrize("s", [1.0, 1e6])
def test_reference_converged_in_precision(s):
    lo = reference_impact(1.0, s, dps=30)
    hi = reference_impact(1.0, s, dps=40)
    with mp.workdps(40):
        for q in QUANTITIES:
            assert abs(lo[q] / hi[q] - 1) < mpf(10) ** -25, (q, lo[q], hi[q])


@pytest.mark.parametrize("s", [0.3, 1e4])
def test_reference_scaling_law(s):
    """tau, y -> g1^{-2/5} tau', g1^{-2/5} y' maps (g1, g2) onto (1, g2/g1^{3/5}) (paper, after
    Eq. 9); g1 = 32 makes g1^{3/5} = 8 and g1^{2/5} = 4 exact in floating point."""
    one = reference_impact(1.0, s)
    big = reference_impact(32.0, 8 * s)
    with mp.workdps(30):
        for q in QUANTITIES:
            v = big[q] * (4 if q != "K" else 1)
            assert abs(v / one[q] - 1) < mpf(10) ** -25, (q, v, one[q])


def test_reference_small_viscosity_asymptotics():
    """Paper, text before Eq. (11): 1 - K ~ 3 (4/5)^{2/5} B(3/2, 3/5) s, tau_i ~ Hertz."""
    s = 1e-6
    ref = reference_impact(1.0, s)
    with mp.workdps(30):
        slope = 3 * (mpf(4) / 5) ** (mpf(2) / 5) * mp.beta(mpf(3) / 2, mpf(3) / 5)
        assert abs((1 - ref["K"]) / (slope * s) - 1) < 5 * s
        assert abs(ref["tau_i"] / _hertz(mpf(1))["tau_i"] - 1) < s


def test_reference_large_viscosity_asymptotics():
    """Paper, Eq. (12) and the stage-1 formulas before it, in the variables g2^{2/3} tau."""
    g2 = 1e6  # s = 1e6 at g1 = 1: mu = 1e-10
    ref = reference_impact(1.0, g2)
    with mp.workdps(30):
        mu = 1 / mpf(g2) ** (mpf(5) / 3)
        c = mpf(g2) ** (mpf(2) / 3)
        tm, ym, ti = ref["tau_m"] * c, ref["y_m"] * c, ref["tau_i"] * c
        r3 = mp.sqrt(3)
        tm_a = 6 / (9 - 4 * mu) * (mp.log(9 * r3 / (2 * mu)) - mp.pi * r3 / 6)
        ym_a = (1 + 14 * mu / 9) * mp.exp(-2 * mu * tm / 3) - 8 * mu / 9 * mp.exp(-mu * tm / 3)
        third = mpf(1) / 3
        ti_a = tm + (4 * mp.pi / (3 * r3) - 2 * mu**third / ym ** (mpf(1) / 6)) / (mu * ym) ** third
        assert abs(tm / tm_a - 1) < 10 * mu * mp.log(1 / mu)
        assert abs(ym / ym_a - 1) < 10 * mu**2
        assert abs(ti / ti_a - 1) < 10 * mu ** (2 * third)
        assert abs(ref["K"] / (mu * ym) ** 2 - 1) < 10 * mu ** (2 * third)


def _odefun_impact(g1: float, g2: float, dps: int = 20) -> dict:
    """The same problem with mpmath's own ODE integrator (mpmath.odefun) and findroot.

    Only the start (t = sqrt(tau) <= 0.3, summed Puiseux series) is shared with the reference;
    the fixed t0 and the findroot guesses are meant for g1, g2 of order one.
    """
    with mp.workdps(dps):
        g1, g2 = mpf(g1), mpf(g2)
        us, ws, _ = _puiseux(g1, g2, 90)
        t0 = mpf("0.3")
        tau0 = t0**2
        f1 = mp.odefun(
            lambda x, z: [z[1], -g1 * z[0] ** 1.5 - 1.5 * g2 * mp.sqrt(z[0]) * z[1]],
            tau0,
            [tau0 * _horner(ws, t0), _horner(us, t0)],
        )
        tau_m = mp.findroot(lambda x: f1(x)[1], 0.9 * _hertz(g1)["tau_m"])
        y_m = f1(tau_m)[0]
        f2 = mp.odefun(
            lambda x, z: [-z[1] - g2 * z[0] ** 1.5, g1 * z[0] ** 1.5], tau_m, [y_m, mpf(0)]
        )
        tau_sw = mp.findroot(lambda x: f2(x)[0] - y_m / 4, tau_m + 0.5 * _hertz(g1)["tau_m"])
        ye_sw, u_sw = f2(tau_sw)
        p_sw = mp.sqrt(ye_sw)
        # last part in q = p_sw - p (odefun integrates forwards): dtau/dq = 2p/D, du/dq = ...
        f3 = mp.odefun(
            lambda q, z: [
                2 * (p_sw - q) / (z[1] + g2 * (p_sw - q) ** 3),
                2 * g1 * (p_sw - q) ** 4 / (z[1] + g2 * (p_sw - q) ** 3),
            ],
            0,
            [tau_sw, u_sw],
        )
        tau_i, u_e = f3(p_sw)
        return {"tau_m": tau_m, "y_m": y_m, "tau_i": tau_i, "K": u_e**2}


def test_reference_against_mpmath_odefun():
    alt = _odefun_impact(1.0, 1.0)
    ref = reference_impact(1.0, 1.0, dps=20)
    with mp.workdps(20):
        for q in QUANTITIES:
            assert abs(alt[q] / ref[q] - 1) < mpf(10) ** -17, (q, alt[q], ref[q])


@pytest.mark.parametrize("s", [1e-7, 1e-6, 1e-5])
def test_solver_small_viscosity_energy(s):
    """Solver's own output: 1 - K is the viscous work along the Hertz path (paper, Eq. 11)."""
    r = solve_impact(1.0, s)
    slope = 3 * (4 / 5) ** 0.4 * float(mp.beta(1.5, 0.6))
    assert abs((1 - float(r.K)) / (slope * s) - 1) < 5 * s + 1e-8
