"""The universal-curve interpolant against the solver at off-node points; model selection."""

import numpy as np
import pytest

from viscoimpact import solve_impact
from viscoimpact.universal import (
    INTERP_RTOL,
    MODELS,
    S_RANGE,
    _interpolants,
    beta_range,
    k_of_beta,
    k_of_s,
    k_to_tolerance,
    s_of_beta,
    s_of_k,
    tau_i_of_s,
)


def _off_node_points():
    rng = np.random.default_rng(20261213)
    s = np.exp(rng.uniform(np.log(S_RANGE[0]), np.log(S_RANGE[1]), 4000))
    p = _interpolants()["lnK"]
    edges = np.exp(p.a + p.h * np.arange(p.coef.shape[0] + 1))  # piece boundaries, worst case
    mids = np.exp(p.a + p.h * (np.arange(p.coef.shape[0]) + 0.5))
    return np.concatenate([s, edges, mids])


def test_interpolant_certified_against_solver():
    s = _off_node_points()
    r = solve_impact(1.0, s)
    err_k = np.max(np.abs(k_of_s(s) / r.K - 1))
    err_t = np.max(np.abs(tau_i_of_s(s) / r.tau_i - 1))
    assert err_k <= INTERP_RTOL, f"max rel err in K {err_k:.2e}"
    assert err_t <= INTERP_RTOL, f"max rel err in tau_i {err_t:.2e}"


def test_inverse_against_solver():
    s = _off_node_points()
    b = solve_impact(1.0, s).beta
    np.testing.assert_allclose(s_of_beta(b), s, rtol=INTERP_RTOL)
    np.testing.assert_allclose(k_of_beta(b), solve_impact(1.0, s).K, rtol=INTERP_RTOL)


def test_no_extrapolation_outside_range():
    s = np.array([0.0, 1e-9, 0.5 * S_RANGE[0], 2 * S_RANGE[1], 1e9])
    r = solve_impact(1.0, s)
    np.testing.assert_array_equal(k_of_s(s), r.K)
    np.testing.assert_array_equal(tau_i_of_s(s), r.tau_i)
    lo, hi = beta_range()
    b = np.array([0.1 * lo, 10 * hi])
    np.testing.assert_allclose(solve_impact(1.0, s_of_beta(b)).beta, b, rtol=1e-12)


@pytest.mark.parametrize("tol", [0.1, 1e-3, 1e-6, 1e-12])
def test_cheapest_model_meets_tolerance(tol):
    b = np.logspace(-6, 5, 45)
    out = k_to_tolerance(b, tol)
    k = solve_impact(1.0, s_of_beta(b)).K
    err = np.abs(out["K"] / k - 1)
    assert np.all(err <= out["bound"] * (1 + 1e-9) + 1e-15)
    assert np.all(out["bound"] <= tol)
    used = {MODELS[c] for c in np.unique(out["model"])}
    if tol >= 1e-3:
        assert {"eq11", "eq12", "interpolant"} <= used
    if tol < INTERP_RTOL:
        assert used == {"solver"}


def test_s_of_k_inverts_the_solver():
    # K from the solver at off-node s, inverted: s recovered to the conditioning of K(s)
    s = _off_node_points()[::10]
    r = solve_impact(1.0, s)
    s_back = s_of_k(r.K)
    # |d ln K/d ln s| >= (1 - K)/2 over the whole curve, so rel. error in s <= 2 INTERP_RTOL/(1-K)
    np.testing.assert_array_less(np.abs(s_back / s - 1), 2 * INTERP_RTOL / (1 - r.K) + 1e-13)
    np.testing.assert_allclose(solve_impact(1.0, s_back).K, r.K, rtol=INTERP_RTOL)


def test_s_of_k_outside_the_interpolant_uses_the_solver():
    s = np.array([1e-8, 0.3 * S_RANGE[0], 5 * S_RANGE[1], 1e9])
    k = solve_impact(1.0, s).K
    # K near 1 carries 1 - K to ~1e-16 only: s is determined to eps/(1 - K)
    np.testing.assert_allclose(s_of_k(k), s, rtol=1e-7)
    np.testing.assert_allclose(solve_impact(1.0, s_of_k(k)).K, k, rtol=1e-13)
    assert s_of_k(1.0) == 0.0
    # K(s) falls from 1 to 0: the Hertz slope 1 - K ~ 3.460 s at small s
    assert s_of_k(1 - 3.4603e-7) == pytest.approx(1e-7, rel=1e-4)


def test_bad_input():
    with pytest.raises(ValueError, match="s must"):
        k_of_s([-1.0])
    with pytest.raises(ValueError, match="beta must"):
        s_of_beta([np.nan])
    with pytest.raises(ValueError, match="tol"):
        k_to_tolerance([1.0], 0.0)
    for bad in (0.0, 1.5, np.nan, -0.2):
        with pytest.raises(ValueError, match="K must"):
            s_of_k([bad])
