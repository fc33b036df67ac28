"""The dimensional API scales.impact: units, closed forms, invariances and its input checks."""

import warnings

import numpy as np
import pytest
from scipy.special import beta as B

from viscoimpact import scales as sc
from viscoimpact.reference import reference_impact

# a steel ball on a rubber (the experiments of Southern & Thomas [11], Fig. 4), SI
STEEL = 7.8e3
BALL = dict(G_i=4.7e5, eta_i=1.5e3, R=1.27e-2, U0=0.3, nu=0.5)


def _omega(G, R, U0, nu, rho):
    """omega of the paper (after Eq. 9) for a homogeneous sphere and G0 = G."""
    return (np.pi * (1 - nu) * rho * U0**2 / (2 * G)) ** 0.4


def _similarity(G, eta, R, U0, nu, rho):
    """s = g2/g1^{3/5} written out for a homogeneous sphere (kappa = 1)."""
    return eta * U0**0.2 * (2 / (np.pi * (1 - nu) * rho)) ** 0.4 / (R * G**0.6)


# --- closed forms ---------------------------------------------------------------------------


@pytest.mark.parametrize("U0", [0.03, 1.7, np.array([0.03, 0.3, 1.7])])
def test_hertz_limit_is_the_closed_form_duration(U0):
    # eta_i = 0: t_i = (4/5)^{3/5} B(2/5, 1/2) t0 with G0 = G (text before Eq. 11), K = e = 1
    G, R, nu = 4.7e5, 5e-3, 0.5
    d = sc.impact(G, 0.0, R, U0, nu, rho=STEEL)
    t0 = _omega(G, R, U0, nu, STEEL) * R / U0
    np.testing.assert_allclose(d.t_i, (4 / 5) ** 0.6 * B(0.4, 0.5) * t0, rtol=1e-12)
    np.testing.assert_allclose(d.K, 1.0, rtol=1e-12)
    np.testing.assert_allclose(d.e, 1.0, rtol=1e-12)
    # stage 1 of an elastic impact is half of it, and the maximal approach is Hertz's
    # h_m = (5/4)^{2/5} omega R (energy: M U0^2/2 = (2/5) F(h_m) h_m, y_m = (5/(4 g1))^{2/5})
    np.testing.assert_allclose(d.t_m, d.t_i / 2, rtol=1e-12)
    np.testing.assert_allclose(d.h_m, 1.25**0.4 * _omega(G, R, U0, nu, STEEL) * R, rtol=1e-12)


def test_hertz_limit_with_the_ball_mass():
    G, R, U0 = 4.7e5, 5e-3, 0.5
    M = 4 / 3 * np.pi * R**3 * STEEL
    d = sc.impact(G, 0.0, R, U0, 0.5, M=M)
    t0 = _omega(G, R, U0, 0.5, STEEL) * R / U0
    assert d.t_i == pytest.approx((4 / 5) ** 0.6 * B(0.4, 0.5) * t0, rel=1e-12)


def test_eq14_and_the_similarity_parameter():
    # Eq. (14): t_i = tau_i(1, s) [3(1-nu)/(8 G_i)]^{2/5} (M^2/(R U0))^{1/5}, with tau_i(1, s)
    # and K(1, s) from the independent 30-digit reference at the s written out from the inputs
    G, eta, R, U0, nu = BALL.values()
    s = _similarity(G, eta, R, U0, nu, STEEL)
    ref = reference_impact(1.0, s, dps=20)
    M = 4 / 3 * np.pi * R**3 * STEEL
    t14 = float(ref["tau_i"]) * (3 * (1 - nu) / (8 * G)) ** 0.4 * (M**2 / (R * U0)) ** 0.2
    d = sc.impact(G, eta, R, U0, nu, rho=STEEL)
    assert d.s == pytest.approx(s, rel=1e-13)
    assert d.t_i == pytest.approx(t14, rel=1e-11)
    assert d.K == pytest.approx(float(ref["K"]), rel=1e-11)
    # g1^{3/5} beta / g2 = 1/tau_i(1, s): beta = eta_i/(G_i t_i) = s/tau_i(1, s)
    assert d.beta == pytest.approx(eta / (G * t14), rel=1e-11)
    assert d.beta == pytest.approx(s / float(ref["tau_i"]), rel=1e-11)


def test_velocity_restitution_and_dynamic_head():
    G, eta, R, U0, nu = BALL.values()
    d = sc.impact(G, eta, R, U0, nu, rho=STEEL)
    assert d.e**2 == pytest.approx(d.K, rel=1e-15)
    assert 0 < d.e < 1
    assert d.dynamic_head == pytest.approx(STEEL * U0**2 / (2 * G), rel=1e-15)
    assert d.small_strain is True
    # with M the density is that of the ball, 3M/(4 pi R^3)
    dm = sc.impact(G, eta, R, U0, nu, M=4 / 3 * np.pi * R**3 * STEEL)
    assert dm.dynamic_head == pytest.approx(d.dynamic_head, rel=1e-14)
    assert dm.e == pytest.approx(d.e, rel=1e-12)


# --- invariances ----------------------------------------------------------------------------


def test_any_modulus_scale_gives_the_same_impact():
    ref = sc.impact(**BALL, rho=STEEL)
    for G0 in (1e3, 4.7e5, 2e6, 1e9):
        d = sc.impact(**BALL, rho=STEEL, G0=G0)
        for f in ("t_i", "t_m", "h_m", "K", "e", "beta", "s", "dynamic_head"):
            assert getattr(d, f) == pytest.approx(getattr(ref, f), rel=1e-11), (G0, f)
        assert d.scales.G0 == G0
        assert d.g1 == pytest.approx(BALL["G_i"] / G0, rel=1e-15)


def test_same_impact_in_cgs_units_takes_the_same_time():
    si = sc.impact(4.7e5, 1.5e3, 1.27e-2, 0.3, 0.5, rho=7.8e3)
    cgs = sc.impact(4.7e6, 1.5e4, 1.27, 30.0, 0.5, rho=7.8)  # dyn/cm^2, P, cm, cm/s, g/cm^3
    assert cgs.t_i == pytest.approx(si.t_i, rel=1e-11)
    assert cgs.h_m == pytest.approx(100 * si.h_m, rel=1e-11)
    assert cgs.K == pytest.approx(si.K, rel=1e-11)


# --- types ----------------------------------------------------------------------------------


@pytest.mark.parametrize("conv", [float, np.float64, np.asarray, int])
def test_scalar_in_float_out(conv):
    d = sc.impact(conv(470000), conv(1500), 0.0127, conv(1), 0.5, rho=conv(7800))
    for f in ("t_i", "t_m", "h_m", "K", "e", "beta", "s", "g1", "g2", "dynamic_head"):
        assert type(getattr(d, f)) is float, f
    assert type(d.small_strain) is bool
    for f in ("G0", "omega", "t0", "h0", "a0", "F0"):
        assert type(getattr(d.scales, f)) is float, f


def test_array_in_array_out_broadcast():
    U0 = np.array([0.1, 0.5, 1.7])
    R = np.array([[5e-3], [2.5e-2]])
    d = sc.impact(4.7e5, 1.5e3, R, U0, 0.5, rho=STEEL)
    for f in ("t_i", "t_m", "h_m", "K", "e", "beta", "s", "g1", "g2", "dynamic_head",
              "small_strain"):
        v = getattr(d, f)
        assert isinstance(v, np.ndarray) and v.shape == (2, 3), f
    assert d.small_strain.dtype == bool
    # each element is the impact of its own (R, U0)
    one = sc.impact(4.7e5, 1.5e3, 2.5e-2, 0.5, 0.5, rho=STEEL)
    assert d.t_i[1, 1] == pytest.approx(one.t_i, rel=1e-12)
    assert d.K[1, 1] == pytest.approx(one.K, rel=1e-12)
    # a list is an array, a one-element array stays an array
    assert sc.impact(4.7e5, 1.5e3, 5e-3, [0.1, 0.5], 0.5, rho=STEEL).t_i.shape == (2,)
    assert sc.impact(4.7e5, 1.5e3, 5e-3, np.array([0.1]), 0.5, rho=STEEL).t_i.shape == (1,)


# --- bad input ------------------------------------------------------------------------------

GOOD = dict(G_i=4.7e5, eta_i=1.5e3, R=1.27e-2, U0=0.3, nu=0.5, rho=STEEL)


@pytest.mark.parametrize("name, value, shown", [
    ("U0", float("nan"), "nan"),
    ("U0", -1.0, "-1.0"),
    ("U0", 0.0, "0.0"),
    ("U0", np.array([1.0, np.inf]), "inf"),
    ("U0", [1.0, "a"], "'a'"),
    ("U0", [[1.0, 2.0], [3.0]], "[[1.0, 2.0], [3.0]]"),
    ("R", -0.01, "-0.01"),
    ("R", 0, "0.0"),
    ("G_i", "1e6", "'1e6'"),
    ("G_i", 0.0, "0.0"),
    ("G_i", None, "None"),
    ("eta_i", -1.0, "-1.0"),
    ("eta_i", True, "True"),
    ("nu", 0.7, "0.7"),
    ("nu", -0.1, "-0.1"),
    ("nu", np.array([0.3, 0.51]), "0.51"),
    ("rho", 1 + 2j, "(1+2j)"),
    ("rho", -7800.0, "-7800.0"),
    ("G0", 0.0, "0.0"),
    ("G0", "big", "'big'"),
])
def test_bad_input_names_the_argument_and_value(monkeypatch, name, value, shown):
    def no_solve(*a, **k):
        raise AssertionError("the solver ran before the input was checked")

    monkeypatch.setattr(sc, "solve_impact", no_solve)
    with pytest.raises(ValueError) as err:
        sc.impact(**{**GOOD, name: value})
    msg = str(err.value)
    assert msg.startswith(f"{name} ("), msg
    assert shown in msg, msg
    assert "g1" not in msg and "g2" not in msg


def test_bad_mass_names_the_mass():
    kw = {k: v for k, v in GOOD.items() if k != "rho"}
    with pytest.raises(ValueError, match=r"^M \(mass M of the ball, kg\) must be finite and > 0"):
        sc.impact(**kw, M=-1.0)
    with pytest.raises(ValueError, match="exactly one"):
        sc.impact(**kw)
    with pytest.raises(ValueError, match="exactly one"):
        sc.impact(**kw, M=1.0, rho=STEEL)


def test_bad_shapes_and_too_viscous():
    with pytest.raises(ValueError, match=r"do not broadcast.*R \(2,\).*U0 \(3,\)"):
        sc.impact(**{**GOOD, "R": [0.01, 0.02], "U0": [0.1, 0.2, 0.3]})
    # s beyond the solver's range is reported in the user's terms, not as g1, g2
    with pytest.raises(ValueError, match=r"eta_i too large.*eta_i = 1e\+40") as err:
        sc.impact(**{**GOOD, "eta_i": 1e40})
    assert "g2" not in str(err.value)


# --- small-strain bound ---------------------------------------------------------------------


def test_warning_beyond_the_small_strain_bound():
    assert sc.SMALL_STRAIN_BOUND == 0.03
    head = STEEL * 1e4**2 / (2 * GOOD["G_i"])
    with pytest.warns(UserWarning, match=r"dynamic head .* = 8\.3e\+05 .*U0 = 10000\.0"):
        d = sc.impact(**{**GOOD, "U0": 1e4})
    assert d.dynamic_head == pytest.approx(head, rel=1e-15)
    assert d.small_strain is False
    with pytest.warns(UserWarning, match="SMALL_STRAIN_BOUND"):
        d = sc.impact(**{**GOOD, "U0": np.array([0.3, 1e4])})
    np.testing.assert_array_equal(d.small_strain, [True, False])


def test_no_warning_in_the_papers_experiments():
    # Southern & Thomas: steel balls at <= 1.7 m/s on BR (G_i >= C = 0.87 E/3);
    # Okuda & Choi: PMMA spheres at <= 200 m/s (the paper: rho U0^2/2G <= 0.02-0.03)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        br = sc.impact(0.87 * 1.4e6 / 3, 5e3, 2.5e-2, 1.7, 0.5, rho=STEEL)
        pmma = sc.impact(1.39e9, 1.1e3, 4.9e-3, 200.0, 0.5, rho=1.2e3)
    assert br.small_strain and br.dynamic_head <= 0.03
    assert pmma.small_strain and pmma.dynamic_head <= 0.02
