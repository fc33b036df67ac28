"""The round trip of issue 23 item 5 on the pyvisco material: its measured DMTA master curve
(../shared/data/dma, NREL pyvisco's example; skipped when absent) read into a shear Prony
series by the materials reader is the truth; impacts of steel balls synthesised from it by the
full hereditary model with 1 % noise are inverted (invert_prony), and the recovered relaxation
modulus G(t) and loss modulus G''(1/tau) (H smoothed over about a decade) are checked against
the truth's closed forms, with the band, inside the window the inversion reports (G(t)'s
averaging kernels: over the whole window, and at a smaller penalty too); then jointly with the
truth's master curve, beyond the impacts' window."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from viscoimpact.hereditary import Prony
from viscoimpact.loss_tangent import dynamic_moduli

DMA = Path(os.environ.get("VISCOIMPACT_DMA", str(Path(__file__).resolve().parents[3]
                                                  / "shared" / "data" / "dma")))
MASTER = DMA / "freq_user_master.csv"
if not MASTER.is_file():
    MASTER = Path("/work/shared/data/dma/freq_user_master.csv")
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not MASTER.is_file(), reason="pyvisco example not in "
                                 "../shared/data/dma")]
#: the band's floor: 1 % of the modulus (the band is that of the resolved spectrum and does
#: not carry the smoothing bias, ~0.5 % here)
FLOOR = 0.01


def _within(got, sd, truth):
    """|got - truth| <= 3 sd + FLOOR truth, elementwise."""
    return np.abs(got - truth) <= 3 * sd + FLOOR * np.abs(truth)


def _relaxation_truth(p: Prony, t):
    # the closed form, not Prony.modulus (the code under test uses that)
    return p.g_inf + np.sum(p.G * np.exp(-np.asarray(t)[:, None] / p.lam), axis=1)


def _loss_with_band(fit, omega):
    """G''(omega) of the fit (Pa) and its 1-sd band from the weights' covariance."""
    wl = omega[:, None] * fit.lam[None, :]
    a = np.concatenate([wl / (1 + wl**2), np.zeros((omega.size, 1)), omega[:, None]], axis=1)
    x = np.concatenate([fit.G, [fit.G_inf, fit.eta]])
    return a @ x, np.sqrt(np.einsum("ij,jk,ik->i", a, fit.cov, a))


@pytest.fixture(scope="module")
def impacts_trip():
    from viscoimpact.replication.br_prony import pyvisco_round_trip

    return pyvisco_round_trip(MASTER)


def test_scenes_are_elastic_impacts_on_the_materials_structure(impacts_trip):
    d, truth = impacts_trip["data"], impacts_trip["truth"]
    # Hertz's peak pressure, by hand from G(t_i): below a glassy polymer's onset of yield
    G = _relaxation_truth(truth, d["t_true"])
    M = 7.8e3 * 4 / 3 * np.pi * (d["diameter"] / 2) ** 3
    Es = 2 * G / (1 - 0.5)
    delta = (15 * M * d["speed"] ** 2 / (16 * Es * np.sqrt(d["diameter"] / 2))) ** 0.4
    p0 = 2 * Es * np.sqrt(d["diameter"] / 2 * delta) / (np.pi * d["diameter"] / 2)
    np.testing.assert_allclose(d["p0"], p0, rtol=1e-12)
    assert p0.max() < 150e6
    # the impacts last where the spectrum has structure: G falls by > 2 over their range
    t = d["t_true"]
    assert 2e-5 < t.min() and t.max() < 2e-3 and t.max() / t.min() > 30
    g = _relaxation_truth(truth, np.array([t.min() / 10, t.max()]))
    assert g[0] / g[1] > 2


def test_round_trip_inside_the_window(impacts_trip):
    f, truth, d = impacts_trip["fit"], impacts_trip["truth"], impacts_trip["data"]
    lo, hi = f.window
    t_lo, t_hi = d["t_i"].min(), d["t_i"].max()
    assert lo < 0.3 * t_lo and hi > t_hi / 3  # the window brackets the data's scale
    # inside the window up to half the longest impact: G(t) and G''(1/t) within the band
    tt = np.geomspace(lo, t_hi / 2, 11)
    g, sd = f.relaxation(tt)
    assert np.all(_within(g, sd, _relaxation_truth(truth, tt)))
    gl, sdl = _loss_with_band(f, 1 / tt)
    assert np.all(np.abs(gl / dynamic_moduli(truth, 1 / tt)[1] - 1) < 0.05 + 3 * sdl / gl)
    # GCV leaves residuals at the 1 % put in
    assert 0.007 < f.sigma < 0.013


def test_round_trip_over_the_whole_window(impacts_trip):
    f, truth = impacts_trip["fit"], impacts_trip["truth"]
    tt = np.geomspace(*f.window, 11)
    g, sd = f.relaxation(tt)
    assert np.all(_within(g, sd, _relaxation_truth(truth, tt)))


def test_window_at_a_smaller_penalty_stays_with_the_impacts():
    # the former rule (half the largest R_kk) put the window at 0.13-0.19 s here, 100x the
    # longest impact: the window is now G(t)'s kernels', within the searched 10x and, over it,
    # G(t) within the band
    from viscoimpact.material_files import read_material
    from viscoimpact.measurements.prony_fit import WINDOW_BEYOND, invert_prony
    from viscoimpact.replication.br_prony import (
        PYVISCO_DIAMETERS_M,
        PYVISCO_SPEEDS,
        synthesise_impacts,
    )

    truth = read_material(MASTER, nu=0.5).law
    d = synthesise_impacts(truth, PYVISCO_DIAMETERS_M, PYVISCO_SPEEDS)
    f = invert_prony(d["diameter"], 7.8e3, d["speed"], d["K"], d["t_i"], nu=0.5, alpha=0.0562)
    lo, hi = f.window
    t_lo, t_hi = d["t_i"].min(), d["t_i"].max()
    assert t_lo / WINDOW_BEYOND <= lo < 0.3 * t_lo and t_hi / 3 < hi <= t_hi * WINDOW_BEYOND
    tt = np.geomspace(lo, hi, 11)
    g, sd = f.relaxation(tt)
    assert np.all(_within(g, sd, _relaxation_truth(truth, tt)))


def test_joint_with_the_master_curve_beyond_the_impacts_window():
    from viscoimpact.replication.br_prony import PYVISCO_DMA_HZ, pyvisco_round_trip

    rt = pyvisco_round_trip(MASTER, joint=True)
    f, truth, d = rt["fit"], rt["truth"], rt["data"]
    # over the master curve's times (8 decades beyond the impacts' ~3): within the band
    tt = np.geomspace(1 / (2 * np.pi * PYVISCO_DMA_HZ[1]), 1 / (2 * np.pi * PYVISCO_DMA_HZ[0]),
                      15)
    g, sd = f.relaxation(tt)
    assert np.all(_within(g, sd, _relaxation_truth(truth, tt)))
    assert tt[0] < f.window[0] / 100 and tt[-1] > f.window[1] * 100
    # the curve's residuals at the 1 % put in; the window stays the impacts'
    assert 0.005 < np.sqrt(np.mean(f.info["dma_residuals"] ** 2)) < 0.015
    assert f.window[1] < 10 * d["t_i"].max()


def test_rows_judge_the_truth_by_the_tolerance_rule(impacts_trip):
    from viscoimpact.replication.br_prony import pyvisco_round_trip_rows
    from viscoimpact.replication.table import COLUMNS

    rows = pyvisco_round_trip_rows(impacts_trip, tol=0.1)
    assert set(COLUMNS) <= set(rows.columns)
    f, truth, d = impacts_trip["fit"], impacts_trip["truth"], impacts_trip["data"]
    t = np.array([f.window[0], np.sqrt(f.window[0] * d["t_i"].max() / 2),
                  d["t_i"].max() / 2, f.window[1]])
    np.testing.assert_allclose(rows["paper_value"], _relaxation_truth(truth, t), rtol=1e-12)
    np.testing.assert_allclose(rows["rel_diff"], rows["reproduced_value"] /
                               rows["paper_value"] - 1, rtol=1e-12)
    assert list(rows["verdict"]) == ["agrees"] * 4  # the window's edges included
    assert rows["id"].is_unique and rows["id"].str.startswith("br_prony.pyvisco.").all()
    with pytest.raises(ValueError, match="tol must lie"):
        pyvisco_round_trip_rows(impacts_trip, tol=2)
