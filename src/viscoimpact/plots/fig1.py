"""Fig. 1: the contact radius a(t) through loading and unloading, and t_1(t)."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .common import draw_and_save


def plot_fig1(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Fig. 1 of the paper: the contact radius a(t) through both stages, and t_1(t).

    (a) a/a0 against t/t_i for each s = g2/g1^{3/5}, the end of loading t_m marked: the curve
    is asymmetric about t_m once the material is viscous. (b) the earlier instant t_1(t) of
    the same radius, used by the unloading solution (Eqs. 3, 5) for t > t_m.
    """
    return draw_and_save(_draw_fig1, ds, stem)


def _draw_fig1(ds: xr.Dataset):
    frac = ds["t_frac"].values
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(7.2, 3.2), layout="constrained")
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, ds.sizes["s"]))
    for i, c in enumerate(colours):
        s = float(ds["s"][i])
        tm = float(ds["tau_m"][i] / ds["tau_i"][i])
        label = f"$s$ = {s:g}, $K$ = {100 * float(ds['K'][i]):.3g} %"
        ax_a.plot(frac, ds["x"][i], color=c, label=label)
        ax_a.axvline(tm, color=c, ls=":", lw=0.8)
        ax_b.plot(frac, ds["t1_frac"][i], color=c, label=label)
    ax_a.set_xlim(0.0, 1.0)
    ax_a.set_ylim(bottom=0.0)
    ax_a.set_xlabel("$t/t_i$")
    ax_a.set_ylabel("contact radius $a/a_0$")
    ax_a.set_title("(a)  dotted: $t_m/t_i$", loc="left")
    ax_a.legend(loc="upper right", fontsize=7)
    ax_b.plot([0, 1], [1, 0], color="0.6", ls="--", lw=0.8, label="elastic: $t_1 = t_i - t$")
    ax_b.set_xlim(0.0, 1.0)
    ax_b.set_ylim(0.0, 0.55)
    ax_b.set_xlabel("$t/t_i$")
    ax_b.set_ylabel("$t_1(t)/t_i$, with $a(t_1) = a(t)$")
    ax_b.set_title("(b)", loc="left")
    ax_b.legend(loc="upper right", fontsize=7)
    return fig
