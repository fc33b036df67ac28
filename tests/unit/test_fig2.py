"""The universal curve K(beta) of Fig. 2: scaling invariance, monotonicity, asymptote validity."""

import numpy as np
import pytest

from viscoimpact import solve_impact
from viscoimpact.asymptotics import k_large_beta, k_small_beta
from viscoimpact.replication.fig2 import asymptote_validity, k_beta_dataset
from viscoimpact.universal import s_of_beta


def test_scaling_invariance():
    # (g1, g2) -> (1, g2/g1^{3/5}): K and tau_i g1^{2/5} unchanged (text after Eq. 9); the
    # solver integrates the unscaled system, so this is a real check
    g1 = np.array([1e-6, 1e-3, 0.2, 1.0, 30.0, 1e5])
    for s in (1e-4, 0.5, 20.0, 1e4):
        r = solve_impact(g1, s * g1**0.6)
        r1 = solve_impact(1.0, s)
        np.testing.assert_allclose(r.K, r1.K, rtol=1e-11)
        np.testing.assert_allclose(r.tau_i * g1**0.4, r1.tau_i, rtol=1e-11)
        np.testing.assert_allclose(r.beta, r1.beta, rtol=1e-11)


def test_s_of_beta_roundtrip():
    b = np.logspace(-5, 4, 19)
    r = solve_impact(1.0, s_of_beta(b))
    np.testing.assert_allclose(r.beta, b, rtol=1e-13)


def test_dataset_contents():
    ds = k_beta_dataset(1e-4, 1e3, 15)
    assert np.all(np.diff(ds.beta.values) > 0)
    assert np.all(np.diff(ds.K.values) < 0)
    for v in ds.variables.values():
        assert v.attrs["long_name"] and "units" in v.attrs
    for key in ("paper", "equations", "solver", "solver_rtol", "package_version"):
        assert key in ds.attrs
    np.testing.assert_allclose(ds.K_small_beta.values, k_small_beta(ds.beta.values))


@pytest.mark.slow  # root-finding on the solver
def test_validity_edges_are_where_the_error_hits_tolerance():
    ds = k_beta_dataset(1e-4, 1e3, 31)
    tol = 0.1
    df = asymptote_validity(ds, tol).set_index("asymptote")
    b_small = df.loc["small_beta", "beta_max"]
    b_large = df.loc["large_beta", "beta_min"]
    k_s, k_l = solve_impact(1.0, s_of_beta(np.array([b_small, b_large]))).K
    assert abs(k_small_beta(b_small) - k_s) / k_s == pytest.approx(tol, rel=1e-6)
    assert abs(k_large_beta(b_large) - k_l) / k_l == pytest.approx(tol, rel=1e-6)
    # inside the ranges the error is below tolerance, outside above
    for f, b_in, b_out in ((k_small_beta, 0.5 * b_small, 1.5 * b_small),
                           (k_large_beta, 2 * b_large, 0.7 * b_large)):
        k_in, k_out = solve_impact(1.0, s_of_beta(np.array([b_in, b_out]))).K
        assert abs(f(b_in) - k_in) / k_in < tol < abs(f(b_out) - k_out) / k_out
    assert df.loc["small_beta", "K_min"] == pytest.approx(k_s)


@pytest.mark.slow  # root-finding on the solver
def test_served_curve_meets_its_bounds():
    # the cheapest-model path (universal.k_to_tolerance) against the solver's own K
    ds = k_beta_dataset(1e-5, 1e4, 25, served_tolerance=1e-3)
    err = np.abs(ds["K_served"].values / ds["K"].values - 1)
    assert np.all(err <= ds["K_bound"].values * (1 + 1e-9) + 1e-15)
    assert {0, 1, 2} <= set(ds["served_by"].values.tolist())
