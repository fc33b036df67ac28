"""Dimensional mapping (after Eq. 9) and Eq. (14) against independent checks."""

import numpy as np
import pytest
from scipy.special import beta as B

from viscoimpact import scales as sc
from viscoimpact import solve_impact

# a PMMA-like sphere and a steel ball on BR, SI
PMMA = dict(G_i=1.39e9, eta_i=1.1e3, R=4.9e-3, U0=np.array([35.0, 100.0, 200.0]), nu=0.5)
BALL_R = 1.27e-2
BALL_M = 7.8e3 * 4 / 3 * np.pi * BALL_R**3


def test_sphere_shape_factor_is_one():
    assert sc.shape_factor(sc.sphere_mass(0.01, 1200.0), 0.01, 1200.0) == pytest.approx(1.0)
    np.testing.assert_allclose(
        sc.omega(50.0, 1e9, 0.01, 0.4, rho=1200.0),
        sc.omega(50.0, 1e9, 0.01, 0.4, M=sc.sphere_mass(0.01, 1200.0)), rtol=1e-15)


def test_scales_turn_eqs_1_4_into_eq_8():
    # M dU/dt = -F, dh/dt = U, h = a^2/R, F = 8 G a^3/(3R(1-nu)) become Eq. (8) iff
    # F0 t0 = M U0, h0 = U0 t0, h0 = a0^2/R and F0 = 8 G0 a0^3/(3 R (1-nu))
    for G0 in (3e5, 2e9):
        s = sc.scales(G0, BALL_R, 0.7, 0.5, M=BALL_M)
        assert s.F0 * s.t0 == pytest.approx(BALL_M * 0.7, rel=1e-14)
        assert s.h0 == pytest.approx(0.7 * s.t0, rel=1e-14)
        assert s.h0 == pytest.approx(s.a0**2 / BALL_R, rel=1e-14)
        assert s.F0 == pytest.approx(8 * G0 * s.a0**3 / (3 * BALL_R * 0.5), rel=1e-14)


def test_similarity_parameter_is_g2_over_g1_3_5_for_any_G0():
    s = sc.similarity_parameter(**PMMA, rho=1200.0)
    for G0 in (1e7, 1.39e9, 5e10):
        g1, g2 = sc.dimensionless_moduli(PMMA["G_i"], PMMA["eta_i"],
                                         sc.scales(G0, PMMA["R"], PMMA["U0"], 0.5, rho=1200.0))
        np.testing.assert_allclose(g2 / g1**0.6, s, rtol=1e-13)


def test_paper_modulus_scale_gives_g1_plus_g2_one():
    for eta in (1e-3, 1.1e3, 1e7):
        kw = dict(PMMA, eta_i=eta)
        G0 = sc.paper_modulus_scale(**kw, rho=1200.0)
        g1, g2 = sc.dimensionless_moduli(kw["G_i"], eta,
                                         sc.scales(G0, kw["R"], kw["U0"], 0.5, rho=1200.0))
        np.testing.assert_allclose(g1 + g2, 1.0, rtol=1e-14)


def test_eq14_equals_direct_dimensional_solve():
    # route 1: Eq. (14) with tau_i(1, s); route 2: solver at physical (g1, g2), t_i = t0 tau_i
    t14 = sc.impact_duration(**PMMA, rho=1200.0)
    for G0 in (None, 1e7, 1.39e9, 4e10):
        d = sc.impact(**PMMA, rho=1200.0, G0=G0)
        np.testing.assert_allclose(d.t_i, t14, rtol=1e-11)
    t14b = sc.impact_duration(5e5, 2e3, BALL_R, np.array([0.05, 1.7]), 0.5, M=BALL_M)
    d = sc.impact(5e5, 2e3, BALL_R, np.array([0.05, 1.7]), 0.5, M=BALL_M)
    np.testing.assert_allclose(d.t_i, t14b, rtol=1e-11)
    np.testing.assert_allclose(d.beta, d.g2 / (d.g1 * d.t_i / d.scales.t0), rtol=1e-13)


def test_t_i_is_t0_g1_to_minus_2_5_tau_i_1_s():
    d = sc.impact(**PMMA, rho=1200.0, G0=7e8)
    tau1 = solve_impact(1.0, d.s).tau_i
    np.testing.assert_allclose(d.t_i, d.scales.t0 * d.g1**-0.4 * tau1, rtol=1e-11)


def test_hertz_duration_matches_textbook_constant():
    # Hertz (Johnson, Contact Mechanics, Sec. 11.4): t = 2 (2/5) B(2/5,1/2) delta*/V with
    # delta* = (15 M V^2 / (16 E* R^{1/2}))^{2/5}; a rigid barrier has E* = 2G/(1-nu)
    G, nu, M, R, V = 4.7e5, 0.5, BALL_M, BALL_R, np.array([0.03, 0.3, 1.7])
    Estar = 2 * G / (1 - nu)
    delta = (15 * M * V**2 / (16 * Estar * np.sqrt(R))) ** 0.4
    t_textbook = 2 * 0.4 * B(0.4, 0.5) * delta / V
    np.testing.assert_allclose(sc.hertz_duration(G, sc.mass_speed_variable(M, R, V), nu),
                               t_textbook, rtol=1e-13)
    np.testing.assert_allclose(sc.impact(G, 0.0, R, V, nu, M=M).t_i, t_textbook, rtol=1e-12)
    assert sc.HERTZ_TAU_I * (3 / 4) ** 0.4 == pytest.approx(2.868, abs=5e-4)


def _printed_t_i(G_i, R, U0, nu, rho, tau1):
    """t_i as printed before Eq. (11): U0 (not U0^2) inside the bracket."""
    return (np.pi * (1 - nu) * rho * U0 / (2 * G_i)) ** 0.4 * R / U0 * tau1


def _derived_t_i(G_i, R, U0, nu, rho, tau1):
    return (np.pi * (1 - nu) * rho * U0**2 / (2 * G_i)) ** 0.4 * R / U0 * tau1


def test_printed_t_i_formula_is_not_dimensionally_consistent():
    # the same impact in SI and in CGS (dyn/cm^2, g/cm^3, cm, cm/s) must take the same seconds
    tau1 = sc.HERTZ_TAU_I
    si = dict(G_i=1.39e9, R=4.9e-3, U0=100.0, nu=0.5, rho=1200.0)
    cgs = dict(G_i=1.39e10, R=0.49, U0=1e4, nu=0.5, rho=1.2)
    assert _derived_t_i(**si, tau1=tau1) == pytest.approx(_derived_t_i(**cgs, tau1=tau1),
                                                          rel=1e-13)
    assert _printed_t_i(**si, tau1=tau1) / _printed_t_i(**cgs, tau1=tau1) > 1.5
    d = sc.impact(si["G_i"], 0.0, si["R"], si["U0"], 0.5, rho=1200.0)
    assert float(d.t_i) == pytest.approx(_derived_t_i(**si, tau1=tau1), rel=1e-12)


def test_eq14_scaling_in_speed_and_mass():
    # Hertz: t_i ~ U0^{-1/5} M^{2/5} R^{-1/5} G^{-2/5}
    t = sc.hertz_duration(1e6, sc.mass_speed_variable(np.array([1.0, 32.0]), 2.0, 3.0), 0.5)
    assert t[1] / t[0] == pytest.approx(4.0, rel=1e-14)
    t = sc.hertz_duration(np.array([1.0, 32.0]), 1.0, 0.5)
    assert t[0] / t[1] == pytest.approx(4.0, rel=1e-14)
    X = sc.mass_speed_variable(BALL_M, BALL_R, 0.3)
    tau1 = 2.7
    t = sc.eq14_duration(tau1, 6e5, X, 0.5)
    assert sc.eq14_mass_speed(tau1, 6e5, t, 0.5) == pytest.approx(X, rel=1e-15)


def test_exactly_one_of_rho_or_mass():
    with pytest.raises(ValueError, match="exactly one"):
        sc.impact_duration(**PMMA)
    with pytest.raises(ValueError, match="exactly one"):
        sc.omega(1.0, 1.0, 1.0, 0.5, rho=1.0, M=1.0)


def test_okuda_choi_dynamic_head():
    # printed: rho U0^2/2G <= 0.02 for U0 <= 200 m/s. Holds for PMMA; for PS only with a
    # handbook density ~1.05e3 (the printed 1.46e3 gives 0.023)
    assert sc.dynamic_head(1.2e3, 200.0, 1.39e9) <= 0.02
    assert sc.dynamic_head(1.46e3, 200.0, 1.26e9) == pytest.approx(0.0232, abs=5e-5)
    assert sc.dynamic_head(1.05e3, 200.0, 1.26e9) <= 0.02


def test_okuda_choi_durations_order():
    # printed duration range 2e-5..1e-4 s; the elastic (Hertz) value at 35-200 m/s is ~2e-5 s
    for G, rho, R in ((1.39e9, 1.2e3, 4.9e-3), (1.26e9, 1.46e3, 4.925e-3)):
        M = sc.sphere_mass(R, rho)
        t = sc.hertz_duration(G, sc.mass_speed_variable(M, R, np.array([35.0, 200.0])), 0.5)
        assert np.all((t > 1.5e-5) & (t < 1e-4))
