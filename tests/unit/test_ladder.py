"""viscoimpact.restitution (the ladder one level up) against the full hereditary model solved
by the independent Radau solver: the level it picks, its values within the bound it states,
the calibration of its indicator of the error of (7) re-derived from the full model, and bad
input named before any work."""

from __future__ import annotations

import math

import numpy as np
import pytest

import viscoimpact as vi
from viscoimpact import ladder
from viscoimpact.hereditary import Prony, solve_hereditary_reference
from viscoimpact.scales import scales, sphere_mass

M, R, U0, NU, GINF = 0.0343, 0.0127, 0.3, 0.5, 4.0e5  # a 2.54 cm steel ball on rubber
T0 = float(scales(GINF, R, U0, NU, M=M).t0)
BR = vi.Eq10Law(T=1.517e-3, q=0.362, C=0.87 * 1.4e6 / 3)


def test_fast_mode_is_served_by_approx7_within_its_bound():
    """lambda = 1e-3 t0: (7) is nearly exact; the ladder serves it, and the Radau solution of
    the full model lies within the stated bound."""
    p = Prony(GINF, [1.0 * GINF], [1e-3 * T0])
    r = vi.restitution(p, M, R, U0, NU, tol=1e-2)
    assert r.level.startswith("approx7:") and r.bound < 1e-2
    ref = solve_hereditary_reference(p, M, R, U0, NU, rtol=1e-10, n_steps=200)
    assert abs(r.K / ref.K - 1) <= r.bound and abs(r.t_i / ref.t_i - 1) <= r.bound
    assert r.e == pytest.approx(math.sqrt(r.K), rel=1e-15)
    assert r.energy_lost == pytest.approx((1 - r.K) * 0.5 * M * U0**2, rel=1e-14)


def test_mode_near_t_i_needs_the_full_model():
    """lambda ~ t_i, G_1 = G_inf: (7) is off by tens of percent; at 1 % the full model
    serves, equal to Radau's within its bound."""
    p = Prony(GINF, [1.0 * GINF], [0.3 * T0])
    r = vi.restitution(p, M, R, U0, NU, tol=1e-2)
    assert r.level == "full" and r.approx7_bound > 1e-2
    ref = solve_hereditary_reference(p, M, R, U0, NU, rtol=1e-10, n_steps=200)
    assert abs(r.K / ref.K - 1) <= r.bound and abs(r.t_i / ref.t_i - 1) <= r.bound
    assert abs(r.K_7 / ref.K - 1) <= r.approx7_bound  # the indicator's bound covers (7)


@pytest.mark.slow
def test_br_at_the_papers_scene_is_served_by_the_full_model():
    """BR (Eq. 10 law) with a 2.54 cm ball at 0.3 m/s: (7) misses K by a factor ~3 (the
    finding), the ladder says so and serves the full model, within 1e-5 of Radau on the same
    Prony series."""
    Mb = float(sphere_mass(0.0127, 7.8e3))
    r = vi.restitution(BR, Mb, 0.0127, 0.3, NU, tol=0.1)
    assert r.level == "full" and r.approx7_bound >= 0.1
    assert 2 < r.K / r.K_7 < 4
    prony = BR.prony(ladder.SPAN_BELOW * r.t_7, ladder.SPAN_ABOVE * r.t_7)
    ref = solve_hereditary_reference(prony, Mb, 0.0127, 0.3, NU, rtol=1e-10, n_steps=200)
    assert abs(r.K / ref.K - 1) < 1e-6 and abs(r.t_i / ref.t_i - 1) < 1e-6
    # the Prony discretisation is within the stated FULL_BOUND: 8 modes per decade, wider span
    fine = BR.prony(1e-2 * ladder.SPAN_BELOW * r.t_7, 1e2 * ladder.SPAN_ABOVE * r.t_7, 8)
    ref6 = vi.solve_hereditary_fast(fine, Mb, 0.0127, 0.3, NU, rtol=1e-10)
    assert abs(r.K / ref6.K - 1) < ladder.FULL_BOUND
    assert abs(r.t_i / ref6.t_i - 1) < ladder.FULL_BOUND


def test_eq10_law_under_approx7_is_eq10():
    """For an Eq. (10) law (7)'s moduli are the closed forms of Eq. (10)."""
    G_i, eta_i = ladder.approx7_moduli(BR)
    t = 2e-3
    assert G_i(t) == pytest.approx(BR.C * (1 + (BR.T / t) ** BR.q) ** ((1 - BR.q) / BR.q))
    assert eta_i(t) == pytest.approx(BR.C * BR.T * (1 + (t / BR.T) ** BR.q)
                                     ** ((1 - BR.q) / BR.q))
    nodash = vi.Eq10Law(BR.T, BR.q, BR.C, dashpot=False)
    assert nodash.eta_i(t) == pytest.approx(eta_i(t) - BR.C * BR.T)


@pytest.mark.slow
def test_calibration_is_reproduced_from_the_full_model():
    """The constants of the indicator re-derived from the full model over the calibration set
    (~40 s): the fit, and a bound that covers every calibration error (capped at 0.3)."""
    cal = ladder.calibration_set()
    c = ladder.calibrate(cal)
    assert c["A"] == pytest.approx(ladder.A7, rel=2e-3)
    assert c["P"] == pytest.approx(ladder.P7, rel=2e-3)
    assert c["safety"] <= ladder.SAFETY
    bound = np.array([ladder.approx7_bound(i) for i in cal["indicator"]])
    assert np.all(bound >= np.minimum(cal["err7"], ladder.TOL_RANGE[1]))


@pytest.mark.parametrize(("material", "kw", "named"), [
    (None, {}, "material must be"),
    (Prony(GINF, [], []), {}, "empty"),
    ("nan_lam", {}, "mode 0"),
    ("neg_G", {}, "mode 1"),
    (BR, {"tol": 1e-6}, "tol must lie"),
    (BR, {"tol": 0.9}, "tol must lie"),
    (BR, {"tol": math.nan}, "tol must lie"),
    (BR, {"M": -1.0}, "M must be"),
    (BR, {"U0": math.inf}, "U0 must be"),
    (BR, {"nu": 0.7}, "nu must be"),
])
def test_bad_input_is_named(material, kw, named):
    if material == "nan_lam":
        material = Prony(GINF, [1.0], [1.0])
        object.__setattr__(material, "lam", np.array([math.nan]))
    elif material == "neg_G":
        material = Prony(GINF, [1.0, 1.0], [1.0, 2.0])
        object.__setattr__(material, "G", np.array([1.0, -2.0]))
    args = {"M": M, "R": R, "U0": U0, "nu": NU, "tol": 1e-2, **kw}
    with pytest.raises(ValueError, match=named):
        vi.restitution(material, args["M"], args["R"], args["U0"], args["nu"], args["tol"])


@pytest.mark.parametrize(("kw", "named"), [({"q": 1.0}, "q must lie in"),
                                           ({"q": 0.0}, "q must lie in"),
                                           ({"T": -1.0}, "T must be"),
                                           ({"C": math.nan}, "C must be")])
def test_bad_eq10_law_is_named(kw, named):
    args = {"T": 1e-3, "q": 0.4, "C": 1e5, **kw}
    with pytest.raises(ValueError, match=named):
        vi.Eq10Law(**args)
