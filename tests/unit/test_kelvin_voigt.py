"""Kelvin-Voigt Hertz impact: the double-precision solver against an independent reference
(tests/reference_kv.py), Hertz's closed forms, the exact scaling law, and the DEM literature
(Ramirez et al. 1999 series coefficients; Muller & Poschel 2011 Pade approximants)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import mp, mpf
from reference_kv import reference_kv

from viscoimpact import solve_impact
from viscoimpact.kelvin_voigt import (
    H2_EXACT,
    RAMIREZ_C1,
    RAMIREZ_C2,
    eps_pade,
    pade_series,
    s_of_v_star,
    solve_kelvin_voigt,
    v_star,
)
from viscoimpact.scales import HERTZ_TAU_I

#: required relative accuracy of the solver (the standard of the core solver)
TOL = {"K": 1e-10, "tau_c": 1e-10, "tau_m": 1e-10, "y_end": 1e-8}
#: (g1, s) points: s over 12 decades for end="force"; end="contact" is stiff beyond s ~ 10
_RNG = np.random.default_rng(20240612)
FORCE_POINTS = [(1.0, s) for s in (1e-6, 1e-3, 0.3, 3.0, 100.0, 1e4, 1e6)] + [
    (10 ** _RNG.uniform(-3, 2), 10 ** _RNG.uniform(-5, 5)) for _ in range(3)]
CONTACT_POINTS = [(1.0, s) for s in (1e-6, 1e-2, 1.0, 10.0)] + [
    (10 ** _RNG.uniform(-3, 2), 10 ** _RNG.uniform(-4, 0.5)) for _ in range(2)]
CASES = [("force", g1, s) for g1, s in FORCE_POINTS] + [
    ("contact", g1, s) for g1, s in CONTACT_POINTS]


@pytest.fixture(scope="module")
def references():
    """20-digit reference solutions, computed once (0.1-1.2 s each)."""
    return {(end, g1, s): reference_kv(g1, s * g1**0.6, end, dps=20, diagnostics=True)
            for end, g1, s in CASES}


@pytest.mark.slow  # 20-digit reference
def test_solver_against_reference(references):
    worst = {q: 0.0 for q in TOL}
    lines = []
    for (end, g1, s), ref in references.items():
        r = solve_kelvin_voigt(g1, s * g1**0.6, end=end)
        with mp.workdps(20):
            for q in TOL:
                if q == "y_end" and end == "contact":
                    assert float(r.y_end) == 0.0
                    continue
                exact = ref[q] if q != "tau_m" else ref["tau_m"]
                err = float(abs(mpf(float(getattr(r, q))) / exact - 1))
                worst[q] = max(worst[q], err)
                lines.append(f"{end} g1={g1:.3g} s={s:.3g} {q}: {err:.1e}")
        assert float(ref["u_end"]) < 0 < float(ref["K"]) < 1
    print("\nKelvin-Voigt solver vs 20-digit reference, worst:", worst)
    bad = [q for q in TOL if not worst[q] <= TOL[q]]
    assert not bad, "\n".join(lines)


@pytest.mark.slow  # the 20-digit reference fixture: make test, not make test-unit
def test_reference_invariants(references):
    """The reference's first integral and unloading energy balance hold to ~1e-24."""
    for (_end, g1, _s), ref in references.items():
        with mp.workdps(20):
            assert abs(ref["first_integral"]) < mpf(10) ** -24
            scale = mpf(2) / 5 * g1 * ref["y_m"] ** mpf(2.5)
            assert abs(ref["energy"]) < mpf(10) ** -24 * scale


@pytest.mark.slow  # 20-digit reference
@pytest.mark.parametrize("end, s", [("force", 100.0), ("contact", 1.0)])
def test_reference_converged_in_precision(end, s):
    lo = reference_kv(1.0, s, end, dps=20)
    hi = reference_kv(1.0, s, end, dps=30)
    with mp.workdps(30):
        for q in ("K", "tau_c", "y_end"):
            assert abs(lo[q] - hi[q]) <= mpf(10) ** -17 * abs(hi[q]), (q, lo[q], hi[q])


def test_reference_small_damping_is_hertz():
    ref = reference_kv(1.0, 1e-12, "contact", dps=20)
    assert abs(float(ref["tau_c"]) / HERTZ_TAU_I - 1) < 1e-11
    assert abs(1 - float(ref["K"])) < 1e-11


@pytest.mark.parametrize("end", ["force", "contact"])
@pytest.mark.parametrize("g1", [1e-3, 1.0, 50.0])
def test_hertz_limit(end, g1):
    """g2 = 0: Hertz's impact, K = 1, tau_c = tau_i(1, 0) g1^{-2/5} (Panovko [1])."""
    r = solve_kelvin_voigt(g1, 0.0, end=end)
    assert abs(float(r.K) - 1) < 1e-14
    assert abs(float(r.tau_c) / (HERTZ_TAU_I * g1**-0.4) - 1) < 1e-13
    assert float(r.y_end) == 0.0


@settings(max_examples=30, deadline=None)
@given(st.floats(-3, 3), st.floats(-5, 4), st.sampled_from(["force", "contact"]))
def test_scaling_law(lg1, ls, end):
    """Eq. (8) scaling (paper, after Eq. 9): K(g1, g2) = K(1, s), tau_c = g1^{-2/5} tau_c(1, s)."""
    if end == "contact":
        ls = min(ls, 1.0)
    g1, s = 10.0**lg1, 10.0**ls
    a = solve_kelvin_voigt(g1, s * g1**0.6, end=end)
    b = solve_kelvin_voigt(1.0, s, end=end)
    assert abs(float(a.K / b.K) - 1) < 1e-12
    assert abs(float(a.tau_c * g1**0.4 / b.tau_c) - 1) < 1e-12


def test_loading_is_the_papers_stage_1():
    """Both models share Eq. (8) up to u = 0: same tau_m, y_m as viscoimpact.solve_impact."""
    s = np.logspace(-4, 4, 9)
    a = solve_kelvin_voigt(1.0, s)
    b = solve_impact(1.0, s)
    np.testing.assert_allclose(a.tau_m, b.tau_m, rtol=1e-14)
    np.testing.assert_allclose(a.y_m, b.y_m, rtol=1e-14)


def _series_fit(end, h2):
    """h_4, h_5 of eps = 1 + h2 v*^2 + h4 v*^4 + h5 v*^5 + ... by least squares on the solver
    over v* in [0.01, 0.1] (terms to v*^9)."""
    vs = np.linspace(0.01, 0.1, 40)
    r = solve_kelvin_voigt(1.0, s_of_v_star(vs), end=end)
    y = (r.eps - 1 - h2 * vs**2) / vs**4
    coef = np.polynomial.polynomial.polyfit(vs, y, 5)
    return coef[0], coef[1]


def test_series_h2_exact():
    """Leading coefficient: h_2 = -(4/5)^{2/5} B(3/2, 3/5), the paper's 3.460/2 in v*^2 = 3s/2,
    and Ramirez et al. (1999) C1 = 1.15344; both ends agree at this order."""
    assert abs(H2_EXACT + RAMIREZ_C1) < 1e-5
    vs = np.array([1e-4, 3e-4])
    for end in ("force", "contact"):
        r = solve_kelvin_voigt(1.0, s_of_v_star(vs), end=end)
        np.testing.assert_allclose((r.eps - 1) / vs**2, H2_EXACT, rtol=2e-6)
    # and the paper's own small-viscosity slope: K = 1 - 3.460 s, so eps = 1 - 1.730 s
    assert abs(-2 * H2_EXACT * 1.5 - 3.460) < 5e-4


def test_series_h4_h5_against_literature():
    """h_4: Ramirez et al. (1999) C2 = 0.79826 (attraction allowed, contact to y = 0) and the
    Muller-Poschel Pade series (0.79827); h_5: the end="force" (no attraction) series has
    h_5 = 0.26667 (Pade series), the end="contact" one none."""
    h4c, h5c = _series_fit("contact", H2_EXACT)
    h4f, h5f = _series_fit("force", H2_EXACT)
    pade = pade_series("3/6", 6)
    assert abs(h4c - RAMIREZ_C2) < 3e-5, h4c
    assert abs(h4f - pade[4]) < 3e-5, h4f
    assert abs(h5f - pade[5]) < 3e-4, h5f
    assert abs(h5c) < 3e-4, h5c
    assert abs(pade_series("1/4", 6)[5] - pade[5]) < 1e-5


@pytest.mark.parametrize("which, abs_tol, rel_tol_eps_half", [("3/6", 7e-4, 1e-4),
                                                               ("1/4", 9e-3, 7e-3)])
def test_pade_approximants(which, abs_tol, rel_tol_eps_half):
    """Muller & Poschel (2011) Pade approximants (as coded in Yade and Granulars.jl) against
    the solver, end="force": measured max |error| over v* in [0.01, 20] and the relative error
    where eps >= 0.5.  (The published accuracy claim was not available; these are the measured
    deviations, so the test fails if the solver moves.)"""
    vs = np.logspace(-2, np.log10(20.0), 300)
    r = solve_kelvin_voigt(1.0, s_of_v_star(vs), end="force")
    approx = eps_pade(vs, which)
    assert np.max(np.abs(approx - r.eps)) < abs_tol
    half = r.eps >= 0.5
    assert np.max(np.abs(approx[half] / r.eps[half] - 1)) < rel_tol_eps_half


def test_v_star_mapping():
    """v*^2 = (3/2) s from the DEM force F = rho xi^{3/2} + (3/2) A rho xi^{1/2} xi' with
    beta_SP = (3/2) A (rho/m)^{2/5} (module docstring): check on a dimensional DEM case."""
    rho, m, A, U0 = 3.7e5, 2.3e-3, 4.1e-5, 0.83  # arbitrary SI values
    beta_sp = 1.5 * A * (rho / m) ** 0.4
    vs_dem = np.sqrt(beta_sp) * U0**0.1
    # dimensionless: any t0 works; g1 = (rho/m) U0^{1/2} t0^{5/2}, g2 = A (rho/m) U0^{1/2} t0^{3/2}
    t0 = 1.7e-4
    g1 = rho / m * U0**0.5 * t0**2.5
    g2 = A * rho / m * U0**0.5 * t0**1.5
    assert abs(float(v_star(g2 / g1**0.6)) / vs_dem - 1) < 1e-14
    r = solve_kelvin_voigt(g1, g2)
    assert abs(float(r.v_star) / vs_dem - 1) < 1e-14


def test_bad_input():
    with pytest.raises(ValueError, match="end"):
        solve_kelvin_voigt(1.0, 1.0, end="surface")
    with pytest.raises(ValueError, match="g2"):
        solve_kelvin_voigt(1.0, -1.0)
    with pytest.raises(ValueError, match="g1"):
        solve_kelvin_voigt(0.0, 1.0)
    with pytest.raises(ValueError, match="rtol"):
        solve_kelvin_voigt(1.0, 1.0, rtol=1.0)
    with pytest.raises(ValueError, match="s = g2"):
        solve_kelvin_voigt(1.0, 1e9)
    with pytest.raises(ValueError, match="contact"):
        solve_kelvin_voigt(1.0, 1e3, end="contact")
