"""The BR Prony figure (results/models/br_prony.png): panel (f)'s legend keys the colours of
the points drawn (one key per model colour) and their marker shapes, in colours of no model."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from viscoimpact.plots.br_prony import draw_br_prony  # noqa: E402


def _fake() -> xr.Dataset:
    """A dataset of br_prony's layout with made-up numbers (the figure is drawn, not judged)."""
    rng = np.random.default_rng(0)
    t, lam, al = np.geomspace(1e-5, 1.0, 21), np.geomspace(1e-5, 1.0, 16), np.geomspace(
        1e-9, 1e5, 9)
    n = 8
    pos = (lambda *s: np.exp(rng.standard_normal(s)))  # noqa: E731
    v = {"K_data": (("impact",), 0.5 * pos(n)), "t_data": (("impact",), 1e-3 * pos(n)),
         "K_model": (("model", "impact"), 0.5 * pos(3, n)),
         "t_model": (("model", "impact"), 1e-3 * pos(3, n)),
         "G_i": (("model", "t"), 1e6 * pos(3, t.size)),
         "eta_i": (("model", "t"), 1e3 * pos(3, t.size)),
         "H_eq10": (("model10", "t"), 1e5 * pos(2, t.size)),
         "G_i_sd": (("t",), 1e5 * pos(t.size)), "eta_i_sd": (("t",), 1e2 * pos(t.size)),
         "H": (("lam",), 1e5 * pos(lam.size)), "H_sd": (("lam",), 1e4 * pos(lam.size)),
         "resolution": (("lam",), 0.2 * pos(lam.size)), "gcv": (("alpha",), pos(al.size)),
         "window_misfit": (("t_window",), 0.02 * pos(t.size)),
         "window_band_ratio": (("t_window",), pos(t.size))}
    return xr.Dataset(v, coords={"model": ["paper", "eq10_full", "prony"],
                                 "model10": ["paper", "eq10_full"], "t": t, "lam": lam,
                                 "alpha": al, "t_window": t},
                      attrs={"window_lo_s": 1e-4, "window_hi_s": 1e-1, "alpha": 1.0,
                             "kernel_level": 0.02, "band_level": 1.5})


def test_residual_legend_keys_the_colours_drawn():
    fig = draw_br_prony(_fake())
    try:
        ax = fig.axes[5]
        drawn = {mcolors.to_hex(ln.get_color()) for ln in ax.get_lines()
                 if ln.get_marker() in ("o", "x") and len(ln.get_xdata())}
        leg = ax.get_legend()
        keys = {h.get_label(): mcolors.to_hex(h.get_color()) for h in leg.legend_handles}
        assert len(drawn) == 3  # one colour per model
        assert drawn <= set(keys.values())  # every colour drawn has its key
        # the marker keys (K, t_i) are in a colour no model has
        assert keys["K"] == keys["$t_i$"] and keys["K"] not in drawn
        assert "stand-in" in leg.get_title().get_text()
    finally:
        plt.close(fig)
