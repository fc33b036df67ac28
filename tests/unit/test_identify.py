"""Restitution-only inversions and raw measurement forms (viscoimpact.measurements.identify,
read_impacts with heights and bounce intervals).

Checked against: synthetic impacts from the forward model (forward_impacts: the solver itself,
not the interpolant the fit uses) recovered to rounding; what is not identifiable named;
heights and intervals against U0 = sqrt(2 g h0), e = sqrt(h1/h0), U = g dt/2, e = dt'/dt.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from viscoimpact.measurements import identify as idf
from viscoimpact.measurements.invert import paper_br_law
from viscoimpact.measurements.read import Impacts, MeasurementsError, read_impacts
from viscoimpact.measurements.synthetic import forward_impacts

BR = paper_br_law()
D = np.repeat([0.00635, 0.0254], 3)
U = np.tile([0.05, 0.3, 1.5], 2)


@pytest.fixture(scope="module")
def br_impacts():
    return forward_impacts(BR["T"], BR["q"], BR["C"], D, 7800.0, U, 0.5)


def _imp(t, K):
    n = K.size
    return Impacts("x.csv", np.arange(n) + 2, D, np.full(n, 7800.0), U, t, K, "K",
                   np.zeros(n, bool))


@pytest.mark.slow
def test_round_trips_spectrum(br_impacts):
    t, K = br_impacts
    none = np.full(K.size, np.nan)
    one = np.where(np.arange(K.size) == 2, t, np.nan)
    # K only: q and T C^(2/5); T and C refused by name
    f = idf.fit_restitution(_imp(none, K), 0.5)
    assert f.values["q"] == pytest.approx(BR["q"], rel=1e-8)
    assert f.values["T_C25"] == pytest.approx(BR["T"] * BR["C"] ** 0.4, rel=1e-8)
    assert "T_s" not in f.values and f.plan.not_identifiable == ("T", "C")
    assert "modulus_Pa" in f.plan.reason and "contact_time_s" in f.plan.reason
    # one contact time (a mixed file) or the modulus: all three
    for imp, mod in ((_imp(one, K), None), (_imp(none, K), BR["C"])):
        f = idf.fit_restitution(imp, 0.5, modulus=mod)
        assert f.values["T_s"] == pytest.approx(BR["T"], rel=1e-7)
        assert f.values["C_Pa"] == pytest.approx(BR["C"], rel=1e-7)


@pytest.mark.slow
def test_round_trip_constant_and_errors_cover_truth():
    from viscoimpact.scales import impact

    G, eta = 1.0e6, 60.0
    r = impact(G, eta, D / 2, U, 0.5, rho=7800.0)
    rng = np.random.default_rng(3)
    hits, n = 0, 40
    for _ in range(n):
        K = np.asarray(r.K) * np.exp(0.01 * rng.standard_normal(U.size))
        f = idf.fit_restitution(_imp(np.full(U.size, np.nan), K), 0.5, "constant")
        P, se = f.values["P_eta_over_G35"], f.stderr["P_eta_over_G35"]
        hits += abs(P - eta / G**0.6) < 2.6 * se   # 95 % with t(5 dof)
    assert hits >= 0.85 * n
    f = idf.fit_restitution(_imp(np.asarray(r.t_i), np.asarray(r.K)), 0.5, "constant")
    assert f.values["G_i_Pa"] == pytest.approx(G, rel=1e-6)
    assert f.values["eta_i_Pa_s"] == pytest.approx(eta, rel=1e-6)
    assert f.plan.not_identifiable == ()


def test_refused_when_too_few_distinct_speeds():
    K = np.full(6, 0.5)
    imp = Impacts("x.csv", np.arange(6) + 2, np.full(6, 0.01), np.full(6, 7800.0),
                  np.full(6, 1.0), np.full(6, np.nan), K, "K", np.zeros(6, bool))
    with pytest.raises(MeasurementsError, match=r"x.csv:2-7: the spectrum law needs .*>= 2 "
                                                r"distinct X"):
        idf.plan(imp)


def _csv(tmp_path, text):
    p = tmp_path / "m.csv"
    p.write_text(text)
    return p


def test_heights_and_bounces_against_their_formulas(tmp_path):
    g = 9.81
    p = _csv(tmp_path, "ball_diameter_m,ball_density_kg_m3,drop_height_m,rebound_height_m\n"
                       "0.01,7800,0.5,0.2\n0.01,7800,0.1,0.05\n")
    imp = read_impacts(p, g)
    np.testing.assert_allclose(imp.speed_m_s, np.sqrt(2 * g * np.array([0.5, 0.1])))
    np.testing.assert_allclose(imp.K, [0.4, 0.5])
    assert np.isnan(imp.contact_time_s).all()
    p = _csv(tmp_path, "ball_diameter_m,ball_density_kg_m3,bounce_interval_s\n"
                       "0.01,7800,0.6\n0.01,7800,0.5\n0.01,7800,0.45\n")
    imp = read_impacts(p, g)
    np.testing.assert_allclose(imp.speed_m_s, [g * 0.3, g * 0.25])
    np.testing.assert_allclose(np.sqrt(imp.K), [0.5 / 0.6, 0.45 / 0.5])
    assert list(imp.line) == [3, 4]


def test_mixed_contact_times_allowed(tmp_path):
    p = _csv(tmp_path, "ball_diameter_m,ball_density_kg_m3,speed_m_s,contact_time_s,K\n"
                       "0.01,7800,1,0.001,0.5\n0.01,7800,2,,0.4\n")
    imp = read_impacts(p)
    assert list(imp.has_time) == [True, False] and not imp.all_times


H = "ball_diameter_m,ball_density_kg_m3,"


@pytest.mark.parametrize(("text", "where"), [
    (H + "drop_height_m,rebound_height_m\n0.01,7800,0.5,0.2\n0.01,7800,0.1,0.2\n",
     r"m.csv:3: column 'rebound_height_m': the rebound height 0.2 m exceeds"),
    (H + "bounce_interval_s\n0.01,7800,0.5\n0.01,7800,0.6\n",
     r"m.csv:3: column 'bounce_interval_s': the interval grows"),
    (H + "bounce_interval_s\n0.01,7800,0.5\n",
     r"m.csv:2: column 'bounce_interval_s': one interval gives no impact"),
    (H + "bounce_interval_s\n0.01,7800,0.5\n0.02,7800,0.4\n",
     r"m.csv:3: column 'ball_diameter_m': the bounce intervals of a file are one throw"),
    (H + "drop_height_m\n0.01,7800,0.5\n", r"column 'rebound_height_m': missing"),
    (H + "speed_m_s,K,drop_height_m,rebound_height_m\n", r"column 'drop_height_m': a file"),
    (H + "drop_height_m,rebound_height_m,e\n", r"column 'e': not with drop/rebound"),
    (H + "bounce_interval_s,contact_time_s\n", r"column 'contact_time_s': not with bounce"),
    (H + "drop_height_m,rebound_height_m\n0.01,7800,-1,0.2\n",
     r"m.csv:2: column 'drop_height_m': must be > 0"),
    (H + "K\n", r"column 'speed_m_s': missing from the header"),
])
def test_raw_forms_bad_input_names_line_and_column(tmp_path, text, where):
    with pytest.raises(MeasurementsError, match=where):
        read_impacts(_csv(tmp_path, text))


def test_shear_modulus_of_young():
    assert idf.shear_modulus(3.0e6, "young", 0.5) == pytest.approx(1.0e6)
    with pytest.raises(MeasurementsError, match="modulus_kind"):
        idf.shear_modulus(1.0, "bulk", 0.5)
    assert math.isfinite(idf.shear_modulus(1.0, "shear", 0.3))


def test_shipped_restitution_examples_regenerate(tmp_path):
    """The shipped e-only, drop-height and bounce files are what the generator writes (BR files
    by the full hereditary model, the NR one by Eqs. 8-9), byte for byte."""
    from viscoimpact.measurements.read import EXAMPLES_DIR
    from viscoimpact.measurements.synthetic import regenerate_restitution_examples

    fresh = regenerate_restitution_examples(tmp_path)
    for p in fresh.values():
        assert p.read_bytes() == (EXAMPLES_DIR / p.name).read_bytes(), p.name
    assert "full hereditary model" in fresh["restitution"].read_text()
    assert "full hereditary model" in fresh["heights"].read_text()
