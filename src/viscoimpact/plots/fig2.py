"""Fig. 2: the restitution coefficient K(beta), linear (as in the paper) and log-log."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .common import FIG2_LINEAR_BETA_MAX, draw_and_save


def plot_fig2(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Fig. 2 of the paper: restitution coefficient K (%) against beta = eta_i/(G_i t_i).

    Panel (a) uses a linear beta axis, as the paper; panel (b) log-log axes over the whole
    grid.  The solver's curve is solid, the asymptotes Eq. (11) (small beta) and Eq. (12)
    (large beta) dashed.  Writes ``stem.png`` and ``stem.pdf``; returns their paths.
    """
    return draw_and_save(_draw_fig2, ds, stem)


def _draw_fig2(ds: xr.Dataset):
    beta = ds["beta"].values
    curves = [
        ("K", "numerical solution, Eqs. (8)-(9)", {"color": "k", "ls": "-", "lw": 1.5}),
        ("K_small_beta", "Eq. (11), small $\\beta$", {"color": "tab:blue", "ls": "--", "lw": 1.2}),
        ("K_large_beta", "Eq. (12), large $\\beta$", {"color": "tab:red", "ls": "--", "lw": 1.2}),
    ]
    xlabel = r"$\beta = \eta_i/(G_i t_i)$ (dimensionless)"
    fig, (ax_lin, ax_log) = plt.subplots(1, 2, figsize=(7.2, 3.2), layout="constrained")
    lin = beta <= FIG2_LINEAR_BETA_MAX
    for var, label, style in curves:
        k = 100.0 * ds[var].values
        ax_lin.plot(beta[lin], k[lin], label=label, **style)
        ax_log.plot(beta, k, label=label, **style)
    ax_lin.set_xlim(0.0, min(FIG2_LINEAR_BETA_MAX, float(beta.max())))
    ax_lin.set_ylim(0.0, 100.0)
    ax_lin.set_xlabel(xlabel)
    ax_lin.set_ylabel("restitution coefficient $K$ (%)")
    ax_lin.set_title("(a)", loc="left")
    ax_lin.legend(loc="upper right")

    ax_log.set(xscale="log", yscale="log")
    ax_log.set_xlim(float(beta.min()), float(beta.max()))
    k_all = 100.0 * ds["K"].values
    k_pos = k_all[np.isfinite(k_all) & (k_all > 0)]
    if k_pos.size:
        ax_log.set_ylim(0.5 * float(k_pos.min()), 200.0)
    ax_log.set_xlabel(xlabel)
    ax_log.set_ylabel("restitution coefficient $K$ (%)")
    ax_log.set_title("(b)", loc="left")
    ax_log.legend(loc="lower left")
    return fig
