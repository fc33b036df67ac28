"""Eqs. (11)-(12) against closed forms, the paper's printed constants, and the solver."""

import numpy as np
import pytest
from scipy.special import gamma

from viscoimpact import solve_impact
from viscoimpact.asymptotics import (
    BETA_MIN_LARGE,
    COEFF_3460,
    SLOPE_11136,
    TAU_I_ELASTIC,
    k_large_beta,
    k_small_beta,
    large_beta_mu,
    mu_of_beta_large,
)


def test_constants_against_each_other_and_the_print():
    # two independent closed forms of the slope of Eq. (11): 3.460 * tau_i(1,0) = 11.136
    assert COEFF_3460 * TAU_I_ELASTIC == pytest.approx(SLOPE_11136, rel=1e-14)
    # B(x, y) through Gamma, not scipy.special.beta
    tau = (4 / 5) ** 0.6 * gamma(0.4) * gamma(0.5) / gamma(0.9)
    assert TAU_I_ELASTIC == pytest.approx(tau, rel=1e-14)
    assert round(COEFF_3460, 3) == 3.460
    assert round(SLOPE_11136, 3) == 11.136


def test_small_beta_slope_from_solver():
    # (1 - K)/beta -> 11.136 as beta -> 0, the gap closing linearly in beta
    s = np.logspace(-6, -3, 7)
    r = solve_impact(1.0, s)
    gap = np.abs((1 - r.K) / r.beta - SLOPE_11136)
    assert gap[0] < 1e-4
    slope = np.polyfit(np.log(r.beta), np.log(gap), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.02)
    # the s form: 1 - K = 3.460 s + O(s^2)
    np.testing.assert_allclose((1 - r.K[:3]) / s[:3], COEFF_3460, rtol=1e-4)


def test_small_beta_formula():
    assert k_small_beta(0.01) == pytest.approx(1 - 0.11136, abs=1e-5)
    assert np.isnan(k_small_beta(0.2))


@pytest.mark.parametrize(
    ("key", "rate"),
    [("K", 2 / 3), ("tau_i", 2 / 3)],
)
def test_solver_approaches_eq12_at_rate(key, rate):
    # relative error of Eq. (12) against the solver run at (g1, g2) = (mu, 1), i.e. in the
    # tilde variables, shrinks like mu^{2/3} (next term of the inner stage-2 expansion)
    mu = np.logspace(-10, -4, 7)
    r = solve_impact(mu, 1.0)
    err = np.abs(large_beta_mu(mu)[key] / getattr(r, key) - 1)
    assert np.all(np.diff(err) > 0)
    slope = np.polyfit(np.log(mu), np.log(err), 1)[0]
    assert slope == pytest.approx(rate, abs=0.05)
    assert np.all(err < 5 * mu ** rate)


def test_stage1_of_eq12():
    # tau_m error ~ mu ln(1/mu), y_m error smaller still
    mu = np.logspace(-9, -4, 6)
    r = solve_impact(mu, 1.0)
    a = large_beta_mu(mu)
    err_t = np.abs(a["tau_m"] / r.tau_m - 1)
    assert np.all(err_t < 2 * mu * np.log(1 / mu))
    assert np.all(np.abs(a["y_m"] / r.y_m - 1) < 10 * mu**1.5)


def test_eq12_parametric_inverse():
    b = np.array([BETA_MIN_LARGE * 1.01, 3.0, 50.0, 1e4])
    mu = mu_of_beta_large(b)
    np.testing.assert_allclose(large_beta_mu(mu)["beta"], b, rtol=1e-12)
    assert np.isnan(k_large_beta(0.5 * BETA_MIN_LARGE))
