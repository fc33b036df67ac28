"""Eq. (10) (BR spectrum), the NR estimates from Eq. (11) and the Fig. 4 curves."""

import numpy as np
import pytest

from viscoimpact import scales as sc
from viscoimpact import solve_impact, universal
from viscoimpact import spectrum as sp
from viscoimpact.energy import eq11_coefficient
from viscoimpact.universal import INTERP_RTOL

T, Q = 1.517e-3, 0.362
E_BR = 1.4e6
GE = E_BR / 3  # shear "minute" modulus of incompressible BR (nu = 0.5)
C = 0.87 * GE
T_ENDS = np.array([2e-3, 2e-2])


def _beta(t):
    return (T / t) ** Q


def test_closed_forms_equal_quadrature_and_ode():
    t = np.geomspace(1e-5, 1.0, 7)
    G = sp.relaxation_modulus(t, T, Q, C)
    np.testing.assert_allclose(sp.modulus_by_quadrature(t, _beta, C, lambda x: -Q), G,
                               rtol=1e-12)
    np.testing.assert_allclose(sp.modulus_by_quadrature(t, _beta, C), G, rtol=1e-9)
    Gref = float(sp.relaxation_modulus(1e-3, T, Q, C))
    np.testing.assert_allclose(sp.modulus_by_ode(t, _beta, Gref, 1e-3), G, rtol=1e-9)
    np.testing.assert_allclose(sp.spectrum_from_modulus(t, G, _beta), sp.spectrum(t, T, Q, C),
                               rtol=1e-9)
    np.testing.assert_allclose(_beta(t) * G * t, sp.effective_viscosity(t, T, Q, C), rtol=1e-13)


def _dlog_fd(f, t, h=1e-6):
    return (f(t * np.exp(h)) - f(t * np.exp(-h))) / (2 * h)  # t df/dt


def test_derived_eq10_satisfies_the_defining_relations():
    # -t dG/dt = H = d eta/dt and eta = beta G t, by finite differences
    t = np.geomspace(1e-4, 1e-1, 6)
    H = sp.spectrum(t, T, Q, C)
    np.testing.assert_allclose(-_dlog_fd(lambda x: sp.relaxation_modulus(x, T, Q, C), t), H,
                               rtol=1e-7)
    np.testing.assert_allclose(_dlog_fd(lambda x: sp.effective_viscosity(x, T, Q, C), t) / t,
                               H, rtol=1e-7)


def test_printed_eq10_exponent_fails_the_relations():
    t = np.geomspace(1e-4, 1e-1, 6)
    Gp = sp.relaxation_modulus_printed(t, T, Q, C)
    etap = sp.effective_viscosity_printed(t, T, Q, C)
    assert np.max(np.abs(_beta(t) * Gp * t / etap - 1)) > 0.1
    mism = -_dlog_fd(lambda x: sp.relaxation_modulus_printed(x, T, Q, C), t) / (
        _dlog_fd(lambda x: sp.effective_viscosity_printed(x, T, Q, C), t) / t)
    assert np.max(np.abs(mism - 1)) > 0.1


def test_br_modulus_ratio_matches_print():
    # "the ratio G(t_i)/G_e drops from 2.7 to 1.6"
    r = sp.relaxation_modulus(T_ENDS, T, Q, C) / GE
    np.testing.assert_array_equal(np.round(r, 1), [2.7, 1.6])
    rp = sp.relaxation_modulus_printed(T_ENDS, T, Q, C) / GE
    assert np.all(np.abs(rp - [2.7, 1.6]) > 0.4)  # printed exponent 1-q: 1.31, 1.07


def test_br_viscosity_matches_print_only_with_shear_minute_modulus():
    # "viscosity increases from 2.3e3 to 5.7e3 Pa s": G_e = E/3
    eta = sp.effective_viscosity(T_ENDS, T, Q, C)
    np.testing.assert_array_equal(np.round(eta, -2), [2.3e3, 5.7e3])
    eta_tensile = sp.effective_viscosity(T_ENDS, T, Q, 0.87 * E_BR)
    assert np.all(eta_tensile > 2.5 * np.array([2.3e3, 5.7e3]))
    eta_printed = sp.effective_viscosity_printed(T_ENDS, T, Q, C)
    assert np.all(np.abs(eta_printed / [2.3e3, 5.7e3] - 1) > 0.4)


def test_br_spectrum_slope():
    # "the negative slope of H(lambda) in logarithmic coordinates is 0.47"
    chord = -sp.spectrum_chord_log_slope(2e-3, 2e-2, T, Q)
    assert round(float(chord), 2) == 0.47
    local = -sp.spectrum_local_log_slope(T_ENDS, T, Q)
    assert local[0] > 0.49 and local[1] < 0.445
    t47 = sp.time_of_local_slope(0.47, T, Q)
    assert 2e-3 < t47 < 2e-2
    lnH = lambda x: np.log(sp.spectrum(np.exp(x), T, Q, C))  # noqa: E731
    x = np.log(t47)
    assert -(lnH(x + 1e-6) - lnH(x - 1e-6)) / 2e-6 == pytest.approx(0.47, rel=1e-8)
    np.testing.assert_allclose(
        sp.spectrum_local_log_slope(T_ENDS, T, Q),
        [(lnH(np.log(t) + 1e-6) - lnH(np.log(t) - 1e-6)) / 2e-6 for t in T_ENDS], rtol=1e-7)


def test_s_of_beta_inverts_the_solver():
    beta = np.array([1e-6, 1e-3, 0.3, 1.0, 30.0])
    s = universal.s_of_beta(beta)
    np.testing.assert_allclose(solve_impact(1.0, s).beta, beta, rtol=2 * INTERP_RTOL)
    assert s[0] == pytest.approx(sc.HERTZ_TAU_I * beta[0], rel=1e-5)
    K = universal.k_of_beta(beta[:2])
    rel = np.abs((1 - K) / (eq11_coefficient() * beta[:2]) - 1)
    assert rel[0] < 1e-5 and rel[1] < 1e-2  # Eq. (11), with an O(beta) correction


def test_nr_viscosity_and_spectrum_estimates():
    # "eta_i/G_i ~ (4.3-4.9)e-5 s, then eta_i ~ 50 Pa s, H(t_i) ~ 2.5e4 Pa"
    lam = np.array([4.3e-5, 4.9e-5])
    eta_dense = lam * 2.9e6 / 3  # shear minute modulus of the denser NR network
    assert np.all(np.abs(eta_dense / 50 - 1) < 0.2)
    for G in (0.9e6 / 3, 2.9e6):  # the softer NR, and the tensile modulus taken as G
        assert np.all(np.abs(lam * G / 50 - 1) > 0.6)
    eta, H = sp.linear_law_estimates(lam, 2.9e6 / 3, 2e-3)
    np.testing.assert_allclose(eta, eta_dense, rtol=1e-15)
    assert np.all(np.abs(H / 2.5e4 - 1) < 0.2)
    t_H = 50 / 2.5e4
    assert t_H == pytest.approx(2e-3)
    assert np.all((eta_dense / 2.5e4 > 1e-3) & (eta_dense / 2.5e4 < 2e-3))


def test_nr_linear_law_round_trip():
    t = np.geomspace(1e-3, 2e-2, 4)
    K = sp.linear_law_restitution(t, 4.6e-5)
    np.testing.assert_allclose(sp.linear_law_ratio(K, t), 4.6e-5, rtol=1e-13)
    np.testing.assert_allclose(1 - K, 11.1356 * 4.6e-5 / t, rtol=1e-4)


def _experimental_X_range():
    d = np.array([0.64, 0.87, 1.27, 2.54, 3.81, 5.08]) * 1e-2  # Fig. 4b legend, cm
    R = d / 2
    M = sc.sphere_mass(R, 7.8e3)
    X = sc.mass_speed_variable(M[:, None], R[:, None], np.array([0.03, 1.7])[None, :])
    return X.min(), X.max()


def test_fig4a_curve_within_experiment_and_below_hertz_with_shear_modulus():
    t = np.geomspace(1e-3, 2e-2, 9)
    X = sp.fig4a_viscoelastic(t, T, Q, C, 0.5)
    lo, hi = _experimental_X_range()
    assert lo < X.min() and X.max() < hi
    assert np.all(np.diff(X) > 0)
    # "For BR the calculated [Hertz] values are higher than the experimental ones ... with
    # increasing duration the difference becomes smaller": true for G = E/3 ...
    ratio = sc.hertz_duration(GE, X, 0.5) / t
    assert np.all(ratio > 1) and np.all(np.diff(ratio) < 0)
    # ... but not if the legend's G = 1.4e6 Pa were the shear modulus: the line crosses
    ratio_legend = sc.hertz_duration(E_BR, X, 0.5) / t
    assert ratio_legend[0] > 1 > ratio_legend[-1]


def test_fig4a_point_equals_direct_dimensional_solve():
    # a ball of 2.54 cm whose speed puts it on the Eq. (14) curve at t_i = 5 ms
    t = 5e-3
    X = float(sp.fig4a_viscoelastic(t, T, Q, C, 0.5)[()])
    R = 1.27e-2
    M = float(sc.sphere_mass(R, 7.8e3))
    U0 = M**2 / (R * X**5)
    G = float(sp.relaxation_modulus(t, T, Q, C))
    eta = float(sp.effective_viscosity(t, T, Q, C))
    d = sc.impact(G, eta, R, U0, 0.5, M=M, G0=1e6)
    assert float(d.t_i) == pytest.approx(t, rel=1e-10)
    assert float(d.beta) == pytest.approx(_beta(t), rel=1e-10)
    assert float(d.K) == pytest.approx(float(sp.fig4b_viscoelastic(t, T, Q)[()]), rel=1e-9)


def test_fig4b_curves():
    t = np.geomspace(1e-3, 2e-2, 6)
    K = sp.fig4b_viscoelastic(t, T, Q)
    assert np.all((K > 0) & (K < 0.1)) and np.all(np.diff(K) > 0)
    Knr = sp.linear_law_restitution(t, np.array([[4.3e-5], [4.9e-5]]))
    assert Knr.shape == (2, 6) and np.all(np.diff(Knr, axis=1) > 0)
    assert np.all(Knr[0] > Knr[1])
