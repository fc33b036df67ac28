"""Figs. 3 and 4 datasets against independent routes: the solver directly, the dimensional
solve, closed forms, round trips through the solver."""

import numpy as np
import pytest

from viscoimpact import materials as mt
from viscoimpact import scales as sc
from viscoimpact import solve_impact
from viscoimpact.energy import (
    dissipated_energy,
    dissipated_energy_to_tolerance,
    small_s_slope_closed_form,
)
from viscoimpact.replication.fig3 import fig3_dataset
from viscoimpact.replication.fig4 import br_spectrum_dataset, fig4_dataset
from viscoimpact.spectrum import fig4a_viscoelastic
from viscoimpact.universal import MODELS, k_of_beta_exact

NU = 0.5


@pytest.fixture(scope="module")
def data():
    return mt.load_materials()


@pytest.fixture(scope="module")
def fig3(data):
    return fig3_dataset(data, mt.read_ed_csv(), NU, np.geomspace(1e-3, 300.0, 15), 1e-6)


@pytest.fixture(scope="module")
def br(data):
    return br_spectrum_dataset(data, NU, np.geomspace(5e-4, 5e-2, 9), 2e-3)


@pytest.fixture(scope="module")
def fig4(data):
    return fig4_dataset(data, NU, 7.8e3, np.geomspace(5e-4, 5e-2, 9), 1e-3, n_x=7)


def test_every_variable_has_long_name_and_units(fig3, br, fig4):
    for ds in (fig3, br, fig4):
        for name, v in ds.variables.items():
            assert isinstance(v.attrs.get("long_name"), str) and v.attrs["long_name"], name
            assert isinstance(v.attrs.get("units"), str), name
        for key in ("paper", "equations", "solver", "tolerance"):
            assert ds.attrs[key], key


def test_full_solver_line_within_its_recorded_bound(fig3):
    # the cheapest-model line against the solver itself at the same physical parameters
    for k in range(fig3.sizes["sample"]):
        Ed = dissipated_energy(float(fig3["eta_i"][k]), fig3["U0"].values,
                               float(fig3["density"][k]), float(fig3["shear_modulus"][k]), NU,
                               float(fig3["radius"][k]))
        err = np.abs(fig3["Ed_full"][k].values / Ed - 1)
        assert np.all(err <= fig3["bound_Ed_full"][k].values * (1 + 1e-6) + 1e-14)
    assert np.all(fig3["bound_Ed_full"].values <= 1e-6)


@pytest.mark.slow  # solver-served points
@pytest.mark.parametrize("tol", [0.3, 1e-2, 1e-6, 1e-13])
def test_energy_to_tolerance_meets_it(tol):
    # E_d ~ 1 - K: the tolerance is on E_d, so slow impacts (K near 1) need K far tighter
    U0 = np.geomspace(1e-4, 300.0, 25)
    args = (1.1e3, U0, 1.2e3, 1.39e9, NU, 4.9e-3)
    r = dissipated_energy_to_tolerance(*args, tol)
    err = np.abs(r["Ed"] / dissipated_energy(*args) - 1)
    assert np.all(err <= r["bound_Ed"] * (1 + 1e-6) + 1e-14)
    used = {MODELS[c] for c in np.unique(r["model"])}
    if tol == 0.3:
        assert "eq11" in used  # the slowest impacts by the linear law
    if tol == 1e-13:  # below what even the solver guarantees: the solver, with its own bound
        assert used == {"solver"}
    else:
        assert np.all(r["bound_Ed"] <= tol)


def test_eq13_is_the_low_speed_limit_of_the_full_solver(fig3):
    err = fig3["eq13_rel_error"].values
    assert np.all(err > 0) and np.all(np.diff(err, axis=1) > 0)  # grows with U0 (s ~ U0^0.2)
    # Eq. (13) is 1 - K = c1 s: its error over the solver's is (1-K(s))/(c1 s) - 1 at s
    s = fig3["s_full"].values[:, 0]
    direct = small_s_slope_closed_form() * s / (1 - solve_impact(1.0, s).K) - 1
    np.testing.assert_allclose(err[:, 0], direct, rtol=1e-3)


def test_inverted_viscosity_reproduces_the_energy(fig3):
    # eta_i from Eq. (13) puts Eq. (13) on line III (PMMA); the full-solver eta_i of each point
    # gives back its E_d through the solver
    k = int(np.flatnonzero(fig3["sample_material"].values == "PMMA")[0])
    np.testing.assert_allclose(fig3["Ed_eq13"][k], fig3["Ed_law_III"], rtol=1e-12)
    ps = fig3["point_sample"].values
    Ed = dissipated_energy(fig3["point_eta_full"].values, fig3["point_U0"].values,
                           fig3["density"].values[ps], fig3["shear_modulus"].values[ps], NU,
                           fig3["radius"].values[ps])
    np.testing.assert_allclose(Ed, fig3["point_Ed"].values, rtol=1e-9)


def test_durations_equal_the_dimensional_solve(fig3):
    ps = fig3["point_sample"].values
    for i in (0, 9, 23):
        k = ps[i]
        d = sc.impact(float(fig3["shear_modulus"][k]), float(fig3["eta_i"][k]),
                      float(fig3["radius"][k]), float(fig3["point_U0"][i]), NU,
                      rho=float(fig3["density"][k]))
        assert float(fig3["point_t_i"][i]) == pytest.approx(float(d.t_i), rel=1e-9)
    assert float(fig3["t_i_U0_exponent"]) == pytest.approx(-0.2, abs=1e-12)


def test_solver_constants(fig3):
    assert float(fig3["c1"]) == pytest.approx(fig3["c1"].attrs["closed_form"], rel=1e-9)
    assert float(fig3["tau_i_elastic"]) == pytest.approx(sc.HERTZ_TAU_I, rel=1e-13)


def test_br_two_routes_agree(br):
    for a, b in (("G_closed", "G_numeric"), ("eta_closed", "eta_numeric"),
                 ("H_closed", "H_numeric")):
        np.testing.assert_allclose(br[b], br[a], rtol=1e-9)
        np.testing.assert_allclose(br[b + "_at"], br[a + "_at"], rtol=1e-9)
    np.testing.assert_allclose(br["exponent_numeric"], float(br["exponent_closed"]), rtol=1e-9)
    # eta_i = beta G_i t_i (definition of beta) holds for the closed forms
    np.testing.assert_allclose(br["eta_closed"], br["beta"] * br["G_closed"] * br["t"],
                               rtol=1e-12)


def test_br_matches_the_paper_numbers(br):
    np.testing.assert_array_equal(np.round(br["G_ratio_at"].values, 1),
                                  br["G_ratio_reported_at"].values)
    np.testing.assert_array_equal(np.round(br["eta_closed_at"].values, -2),
                                  br["eta_reported_at"].values)
    assert round(float(br["H_chord_slope"]), 2) == float(br["H_slope_reported"])


def test_br_curve_against_the_solver(fig4):
    K = k_of_beta_exact(fig4["beta"].values)
    assert np.all(np.abs(fig4["K_BR"].values / K - 1) <= fig4["bound_BR"].values * (1 + 1e-6))


def test_fig4a_curve_through_a_direct_dimensional_solve(data, fig4):
    # a 2.54 cm steel ball at the speed that puts it on the curve at t_i = t[4]
    t = float(fig4["t"][4])
    X = float(fig4["X_viscoelastic"][4])
    R = 1.27e-2
    M = float(sc.sphere_mass(R, 7.8e3))
    U0 = M**2 / (R * X**5)
    G, C = float(fig4["G_i"][4]), float(fig4["C"])
    assert G > C
    eta = G * t * float(fig4["beta"][4])
    d = sc.impact(G, eta, R, U0, NU, M=M, G0=1e6)
    assert float(d.t_i) == pytest.approx(t, rel=1e-9)
    assert float(d.K) == pytest.approx(float(fig4["K_BR"][4]), rel=1e-3)


def test_curve_durations_at_the_ends_of_the_experiments(data, fig4):
    p = {k: float(fig4[k]) for k in ("C",)}
    T, q = 1.517e-3, 0.362
    X = fig4a_viscoelastic(fig4["t_curve_at_X_range"].values, T, q, p["C"], NU)
    np.testing.assert_allclose(X, [fig4["X_min"].min(), fig4["X_max"].max()], rtol=1e-9)
    # X = (M^2/(R U0))^(1/5) of the balls, by hand for the smallest at 1.7 m/s
    R = 0.32e-2
    M = 4 / 3 * np.pi * 7.8e3 * R**3
    assert float(fig4["X_min"][0]) == pytest.approx((M**2 / (R * 1.7)) ** 0.2, rel=1e-12)
    # the Hertz line is a straight line through the origin
    ratio = fig4["t_hertz"].values / fig4["X"].values
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-12)


def test_nr_lines_from_the_solver_with_eq11_only_where_valid(fig4):
    """The NR lines of Fig. 4b are K(beta) at beta = (eta_i/G_i)/t_i, checked against the
    solver itself; Eq. (11) is drawn exactly where it is within 10 % of the solver (no point of
    the drawn part further off, every dropped point further off), and its edge K is the
    paper's 'K >= 0.7' region (0.718 measured)."""
    lam = fig4["nr_eta_over_G"].values
    t = fig4["t"].values
    beta = lam[:, None] / t[None, :]
    K = k_of_beta_exact(beta.ravel()).reshape(beta.shape)
    np.testing.assert_allclose(fig4["K_NR"].values, K, rtol=2e-3)
    k11 = 1 - 11.136 * beta
    err = np.abs(k11 / K - 1)
    drawn = np.isfinite(fig4["K_NR_eq11"].values)
    assert drawn.any() and (~drawn).any()
    assert np.all(err[drawn] <= 0.1 + 1e-9) and np.all(err[~drawn] > 0.1 - 1e-3)
    np.testing.assert_allclose(fig4["K_NR_eq11"].values[drawn], k11[drawn], rtol=1e-4)
    assert float(fig4["eq11_K_min"]) == pytest.approx(0.718, abs=1e-3)
    np.testing.assert_allclose(fig4["t_eq11_min"].values, lam / float(fig4["eq11_beta_max"]))
