"""Eq. (13), its coefficient, the E_d fits and the viscosities quoted for PMMA and PS."""

import numpy as np
import pytest
from scipy.special import beta as B
from scipy.stats import linregress

from viscoimpact import energy as en
from viscoimpact import materials as mt
from viscoimpact import solve_impact
from viscoimpact.scales import HERTZ_TAU_I, similarity_parameter
from viscoimpact.universal import s_of_k

PMMA = dict(rho=1.2e3, G=1.39e9, R=9.8e-3 / 2)
PS = dict(rho=1.46e3, G=1.26e9)


def test_small_s_slope_from_solver_matches_closed_form_and_print():
    c1 = en.small_s_slope()
    assert c1 == pytest.approx(3 * 0.8**0.4 * B(1.5, 0.6), rel=1e-9)
    assert round(c1, 3) == 3.460  # printed "3,460"
    assert en.small_s_slope(s0=1e-5, levels=3, ratio=10.0) == pytest.approx(c1, rel=1e-7)


def test_eq13_coefficient():
    coeff = en.eq13_coefficient()
    assert round(coeff, 3) == 1.444  # printed "1,444"
    closed = 1.5 * 0.8**0.4 * B(1.5, 0.6) * (2 / np.pi) ** 0.4
    assert coeff == pytest.approx(closed, rel=1e-9)


def test_eq11_coefficient_is_c1_times_hertz_duration():
    assert en.eq11_coefficient() == pytest.approx(en.eq11_coefficient_closed_form(), rel=1e-9)
    assert en.eq11_coefficient_closed_form() == pytest.approx(
        en.small_s_slope_closed_form() * HERTZ_TAU_I, rel=1e-13)
    assert round(en.eq11_coefficient(), 3) == 11.136


def test_eq13_is_the_small_viscosity_limit_of_the_solver():
    U0 = np.array([35.0, 200.0])
    rel = []
    for eta in (1e-2, 1e-1, 1.0):
        full = en.dissipated_energy(eta, U0, PMMA["rho"], PMMA["G"], 0.5, PMMA["R"])
        low = en.dissipated_energy_low_viscosity(eta, U0, PMMA["rho"], PMMA["G"], 0.5, PMMA["R"])
        rel.append(np.abs(full / low - 1))
    rel = np.array(rel)
    assert np.all(rel[-1] < 1e-3)
    np.testing.assert_allclose(rel[1] / rel[0], 10.0, rtol=1e-3)  # error linear in eta (in s)


def test_eq13_is_dimensionally_consistent():
    # SI vs CGS input; E_d in cm^2/s^2 is 1e4 times J/kg
    si = en.dissipated_energy_low_viscosity(1.1e3, 100.0, 1.2e3, 1.39e9, 0.5, 4.9e-3)
    cgs = en.dissipated_energy_low_viscosity(1.1e4, 1e4, 1.2, 1.39e10, 0.5, 0.49)
    assert cgs == pytest.approx(1e4 * si, rel=1e-13)


def test_eq13_matches_similarity_parameter_route():
    U0 = np.geomspace(35, 200, 5)
    s = similarity_parameter(PMMA["G"], 1.1e3, PMMA["R"], U0, 0.5, rho=PMMA["rho"])
    Ed = en.small_s_slope_closed_form() * s * U0**2 / 2
    np.testing.assert_allclose(
        en.dissipated_energy_low_viscosity(1.1e3, U0, PMMA["rho"], PMMA["G"], 0.5, PMMA["R"]),
        Ed, rtol=1e-9)


def test_fit_power_law_against_linregress():
    rng = np.random.default_rng(3)
    U = np.geomspace(35, 200, 12)
    Ed = 0.05 * U**2.3 * np.exp(rng.normal(0, 0.05, U.size))
    f = en.fit_power_law(U, Ed)
    r = linregress(np.log(U), np.log(Ed))
    assert f.n == pytest.approx(r.slope, rel=1e-12)
    assert f.c == pytest.approx(np.exp(r.intercept), rel=1e-12)
    assert f.n_stderr == pytest.approx(r.stderr, rel=1e-10)
    assert f.c_stderr / f.c == pytest.approx(r.intercept_stderr, rel=1e-10)
    g = en.fit_power_law(U, 0.07 * U**2.2, exponent=2.2)
    assert g.c == pytest.approx(0.07, rel=1e-13) and g.c_stderr < 1e-12


def test_fits_recover_the_published_formulas():
    t = mt.read_ed_csv()
    for mat, c, n in (("PMMA", 0.0439, 2.35), ("PS", 0.146, 2.18)):
        s = t.select(mat)
        f = en.fit_power_law(s.speed_m_s, s.Ed_J_kg)
        assert f.c == pytest.approx(c, rel=1e-4)
        assert f.n == pytest.approx(n, abs=1e-5)
        g = en.fit_power_law(s.speed_m_s, s.Ed_J_kg, exponent=2.2)
        # exact power-law data: ln c_fixed = ln c + (n - 2.2) <ln U0>
        assert g.c == pytest.approx(c * np.exp((n - 2.2) * np.mean(np.log(s.speed_m_s))),
                                    rel=1e-5)


def test_pmma_viscosity_reproduced_with_nu_half():
    d = mt.load_materials()
    c3 = d["materials"]["PMMA"]["Ed_fit_law_III"]["value"]["c"]
    eta = en.viscosity_from_coefficient(c3, PMMA["rho"], PMMA["G"], 0.5, PMMA["R"])
    assert round(float(eta), -2) == 1.1e3  # printed "1.1e3 Pa s"
    s = mt.read_ed_csv().select("PMMA")
    cfit = en.fit_power_law(s.speed_m_s, s.Ed_J_kg, exponent=2.2).c
    eta_fit = en.viscosity_from_coefficient(cfit, PMMA["rho"], PMMA["G"], 0.5, PMMA["R"])
    assert round(float(eta_fit), -2) == 1.1e3
    # a glassy-polymer nu of 0.35 gives 1.2e3: the paper's number needs 0.46 <= nu <= 0.5
    eta35 = en.viscosity_from_coefficient(c3, PMMA["rho"], PMMA["G"], 0.35, PMMA["R"])
    assert round(float(eta35), -2) == 1.2e3
    lo, hi = en.poisson_ratio_for_viscosity(np.array([1.15e3, 1.05e3]), c3, PMMA["rho"],
                                            PMMA["G"], PMMA["R"])
    assert 0.45 < lo < 0.47 and hi > 0.5


def test_poisson_ratio_inversion_round_trip():
    eta = en.viscosity_from_coefficient(0.09, 1e3, 1e9, 0.37, 5e-3)
    assert en.poisson_ratio_for_viscosity(eta, 0.09, 1e3, 1e9, 5e-3) == pytest.approx(0.37)


def test_ps_viscosity_not_reproduced():
    # the printed PS fit, pooled over 9.85 and 8.09 mm, gives 1.5e3-1.8e3 Pa s, not ~1e3;
    # no Poisson ratio <= 0.5 brings it to 1e3
    s = mt.read_ed_csv().select("PS", 9.85)
    c = en.fit_power_law(s.speed_m_s, s.Ed_J_kg, exponent=2.2).c
    for dmm in (9.85, 8.09):
        eta = en.viscosity_from_coefficient(c, PS["rho"], PS["G"], 0.5, dmm / 2e3)
        assert 1.4e3 < eta < 1.9e3
        assert en.poisson_ratio_for_viscosity(1e3, c, PS["rho"], PS["G"], dmm / 2e3) > 0.75


def test_full_solver_viscosity_round_trip_and_eq13_outside_validity():
    U0 = np.array([35.0, 200.0])
    Ed = en.dissipated_energy(1.1e3, U0, PMMA["rho"], PMMA["G"], 0.5, PMMA["R"])
    eta = en.viscosity_full_solver(Ed, U0, PMMA["rho"], PMMA["G"], 0.5, PMMA["R"])
    np.testing.assert_allclose(eta, 1.1e3, rtol=1e-9)
    # the PMMA data lose 30-56 % of the energy: K = 0.44-0.70, where Eq. (13) overestimates
    # the loss by > 10 %, so the full solver needs a larger eta than Eq. (13)
    s = mt.read_ed_csv().select("PMMA")
    K = 1 - 2 * s.Ed_J_kg / s.speed_m_s**2
    assert K.min() > 0.4 and K.max() < 0.71
    eta_full = en.viscosity_full_solver(s.Ed_J_kg, s.speed_m_s, PMMA["rho"], PMMA["G"], 0.5,
                                        PMMA["R"])
    eta_13 = s.Ed_J_kg / en.dissipated_energy_low_viscosity(1.0, s.speed_m_s, PMMA["rho"],
                                                            PMMA["G"], 0.5, PMMA["R"])
    assert np.all(eta_full > 1.1 * eta_13)


def test_linear_law_accuracy_claim():
    # "with an accuracy of the order of 10%, the approximation of small beta is applicable
    # with K >= 0.7": Eq. (11) vs the solver at K = 0.7
    s = float(s_of_k(0.7))
    r = solve_impact(1.0, s)
    K11 = 1 - en.eq11_coefficient() * r.beta
    assert 0.05 < abs(K11 / r.K - 1) < 0.15
    err13 = en.eq13_relative_error(np.array([1e-3, s]))
    assert abs(err13[0]) < 3e-3 and err13[1] < -0.1


def test_eq13_viscosity_table():
    rows = en.eq13_viscosities(nu=0.5)
    assert {(r["material"], r["diameter_mm"], r["c_source"]) for r in rows} == {
        ("PMMA", 9.8, "fixed-exponent fit"), ("PMMA", 9.8, "law III"),
        ("PS", 9.85, "fixed-exponent fit"), ("PS", 8.09, "fixed-exponent fit")}
    for r in rows:
        assert r["nu"] == 0.5
        if r["material"] == "PMMA":
            assert round(r["eta_i"], -2) == r["eta_i_paper"] == 1.1e3
