"""Figure of a restitution-only fit (results/measurements/<name>/restitution_fit.png, .pdf)."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .common import STYLE, save_figure


def plot_restitution_fit(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """(a) K against X = (M^2/(R U0))^(1/5): the impacts and the fitted model (which depends
    on X only); (b) the contact times, measured and of the model where identifiable."""
    X = ds["mass_speed"].values
    o = np.argsort(X)
    with matplotlib.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(7.2, 3.2), layout="constrained")
        try:
            a.plot(X, ds["K"].values, "o", mfc="none", ms=4, label="impacts")
            a.plot(X[o], ds["K_fit"].values[o], "-", lw=1.3, label=f"fit ({ds.attrs['law']})")
            a.set_ylabel("K")
            t = ds["contact_time"].values
            b.plot(X[np.isfinite(t)], 1e3 * t[np.isfinite(t)], "o", mfc="none", ms=4,
                   label="measured")
            tf = ds["t_fit"].values
            if np.isfinite(tf).any():
                b.plot(X[o], 1e3 * tf[o], "-", lw=1.3, label="fit, Eq. (14)")
            else:
                b.text(0.5, 0.5, "t_i not identifiable\n(no contact time, no modulus)",
                       transform=b.transAxes, ha="center", va="center", fontsize=8)
            b.set_ylabel(r"$t_i$ (ms)")
            for ax in (a, b):
                ax.set_xscale("log")
                ax.set_xlabel(r"$(M^2/(R U_0))^{1/5}$ (kg$^{2/5}$ s$^{1/5}$ m$^{-2/5}$)")
                ax.legend(fontsize=7)
            a.set_yscale("log")
            fig.suptitle(f"{ds.attrs['measurement']}: {ds.attrs['parameters']} fitted; not "
                         f"identifiable: {ds.attrs['not_identifiable']}", fontsize=8)
            return save_figure(fig, stem)
        finally:
            plt.close(fig)
