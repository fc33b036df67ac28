"""The BR spectrum from the impacts without Eq. (10) (results/models/br_prony.nc): the
Prony inversion through the full model with its band and the window the impacts sense, beside
the paper's Eq. (10) and the full-model Eq. (10) fit; the GCV curve and the residuals."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.lines import Line2D

from .br_full import STAND_IN_LABEL
from .common import STYLE, draw_and_save, save_figure

_STYLE = {"paper": {"color": "k", "ls": "-", "label": "paper, Eq. (10) with (7)"},
          "eq10_full": {"color": "tab:red", "ls": "--",
                        "label": "Eq. (10) fitted through the full model"},
          "prony": {"color": "tab:blue", "ls": "-", "label": "Prony inversion, full model"}}
#: the colour of the marker keys of panel (f), none of the models' colours
_KEY_GREY = "0.5"


def plot_br_prony(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Six panels: (a) H, (b) G_i, (c) eta_i against relaxation time / t_i, each with the
    Prony band and the sensed window (outside it grey: the prior); (d) the window's criteria
    against t (G(t)'s averaging-kernel misfit and band over their levels); (e) the GCV curve
    with the chosen alpha; (f) residuals ln(model/data) of K and t_i.  Writes stem.png and
    stem.pdf."""
    return draw_and_save(draw_br_prony, ds, stem)


def _window(ax, ds):
    lo, hi = ds.attrs["window_lo_s"], ds.attrs["window_hi_s"]
    x0, x1 = float(ds["t"].min()), float(ds["t"].max())
    for a, b in ((x0, lo), (hi, x1)):
        ax.axvspan(a, b, color="0.85", zorder=0, lw=0)
    ax.set_xlim(x0, x1)


def draw_br_prony(ds: xr.Dataset) -> matplotlib.figure.Figure:
    fig, axs = plt.subplots(2, 3, figsize=(11, 6.6), layout="constrained")
    (aH, aG, aE), (aR, aV, aF) = axs
    t, lam = ds["t"].values, ds["lam"].values
    for m in ("paper", "eq10_full"):
        st = _STYLE[m]
        aH.loglog(t, ds["H_eq10"].sel(model10=m), color=st["color"], ls=st["ls"],
                  label=st["label"])
    H, Hs = ds["H"].values, ds["H_sd"].values
    pst = _STYLE["prony"]
    aH.fill_between(lam, np.maximum(H - Hs, H * 1e-3 + 1e-30), H + Hs, color=pst["color"],
                    alpha=0.25, lw=0, label="Prony, 1-sd band")
    aH.loglog(lam, np.where(H > 0, H, np.nan), color=pst["color"], marker=".", ms=3,
              label=pst["label"])
    aH.set(xlabel=r"relaxation time $\tau$, s", ylabel=r"$H(\tau)$, Pa",
           title="(a) relaxation spectrum")
    top = np.nanmax(np.concatenate([H + Hs, ds["H_eq10"].values.ravel()]))
    aH.set_ylim(top * 1e-4, top * 2)
    for ax, var, sdv, ylab, title in ((aG, "G_i", "G_i_sd", r"$G_i(t_i)$, Pa", "(b) G_i"),
                                      (aE, "eta_i", "eta_i_sd", r"$\eta_i(t_i)$, Pa s",
                                       r"(c) $\eta_i$")):
        for m, st in _STYLE.items():
            ax.loglog(t, ds[var].sel(model=m), color=st["color"], ls=st["ls"],
                      label=st["label"])
        y, s = ds[var].sel(model="prony").values, ds[sdv].values
        ax.fill_between(t, np.maximum(y - s, y * 0.05), y + s, color=pst["color"], alpha=0.25,
                        lw=0)
        ax.set(xlabel=r"impact duration $t_i$, s", ylabel=ylab, title=title)
    for ax in (aH, aG, aE):
        _window(ax, ds)
    aH.legend(loc="lower left", fontsize=7)
    tw = ds["t_window"].values
    aR.loglog(tw, ds["window_misfit"] / ds.attrs["kernel_level"], color=pst["color"],
              label=rf"kernel misfit / {ds.attrs['kernel_level']:g}")
    aR.loglog(tw, ds["window_band_ratio"] / ds.attrs["band_level"], color="tab:orange",
              ls="--", label=rf"band / ({ds.attrs['band_level']:g} $\sigma$)")
    aR.axhline(1.0, color="0.4", lw=0.8, ls=":", label="window edges")
    _window(aR, ds)
    aR.set_xlim(tw[0], tw[-1])
    aR.set_ylim(1e-2, 1e2)
    aR.set(xlabel=r"time $t$, s", ylabel="criterion / level",
           title=f"(d) window {1e3 * ds.attrs['window_lo_s']:.2g}-"
                 f"{1e3 * ds.attrs['window_hi_s']:.3g} ms (grey: prior)")
    aR.legend(loc="upper center", fontsize=7)
    al = ds["alpha"].values
    aV.semilogx(al, ds["gcv"] / float(ds["gcv"].min()), color="k")
    aV.axvline(ds.attrs["alpha"], color=pst["color"], ls="--",
               label=rf"chosen $\alpha$ = {ds.attrs['alpha']:.2g}")
    aV.set(xlabel=r"penalty $\alpha$ (relative)", ylabel=r"GCV $V(\alpha)/V_{min}$",
           title="(e) GCV criterion")
    aV.legend(loc="upper left", fontsize=7)
    td = ds["t_data"].values
    for m, st in _STYLE.items():
        rK = np.log(ds["K_model"].sel(model=m).values / ds["K_data"].values)
        rt = np.log(ds["t_model"].sel(model=m).values / td)
        aF.semilogx(td, 100 * rK, ls="none", marker="o", ms=3, mfc="none", color=st["color"])
        aF.semilogx(td, 100 * rt, ls="none", marker="x", ms=3, color=st["color"])
    aF.set(xlabel=r"$t_i$ (stand-in), s", ylabel="ln(model/data), %",
           title="(f) residuals (stand-in data)")
    # the colour is the model, the marker the quantity: one legend column each
    keys = [Line2D([], [], ls="none", marker="s", ms=5, color=st["color"], label=st["label"])
            for st in _STYLE.values()]
    keys += [Line2D([], [], ls="none", marker="o", mfc="none", ms=4, color=_KEY_GREY,
                    label="K"),
             Line2D([], [], ls="none", marker="x", ms=4, color=_KEY_GREY, label=r"$t_i$"),
             Line2D([], [], ls="none", label=" ")]
    aF.legend(handles=keys, loc="center", bbox_to_anchor=(0.5, 0.6), ncol=2, fontsize=7,
              title=STAND_IN_LABEL, title_fontsize=7)
    fig.suptitle("BR spectrum from impacts without Eq. (10) - STAND-IN DATA (the paper's "
                 "curves, not measurements)", fontsize=10)
    return fig


def plot_prony(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """A Prony inversion of one measurement file (measurements.prony_fit.
    impacts_prony_dataset): (a) H with band, (b) G_i, (c) eta_i, each with the sensed window
    (outside it grey: the prior), (d) GCV, (e) residuals.  Writes stem.png and stem.pdf."""
    with matplotlib.rc_context(STYLE):
        fig, axs = plt.subplots(1, 5, figsize=(14, 3.2), layout="constrained")
        lam, t = ds["lam"].values, ds["t"].values
        st = _STYLE["prony"]
        H, Hs = ds["H"].values, ds["H_sd"].values
        axs[0].fill_between(lam, np.maximum(H - Hs, H * 1e-3 + 1e-30), H + Hs,
                            color=st["color"], alpha=0.25, lw=0)
        axs[0].loglog(lam, np.where(H > 0, H, np.nan), color=st["color"], marker=".")
        axs[0].set(xlabel=r"$\tau$, s", ylabel=r"$H(\tau)$, Pa", title="(a) spectrum")
        for ax, v, lab in ((axs[1], "G_i", r"$G_i$, Pa"), (axs[2], "eta_i", r"$\eta_i$, Pa s")):
            y, s = ds[v].values, ds[v + "_sd"].values
            ax.fill_between(t, np.maximum(y - s, y * 0.05), y + s, color=st["color"],
                            alpha=0.25, lw=0)
            ax.loglog(t, y, color=st["color"])
            ax.set(xlabel=r"$t_i$, s", ylabel=lab, title=f"({'b' if v == 'G_i' else 'c'}) {lab}")
        for ax in axs[:3]:
            _window(ax, ds)
        axs[3].semilogx(ds["alpha"], ds["gcv"] / float(ds["gcv"].min()), color="k")
        axs[3].axvline(ds.attrs["alpha"], color=st["color"], ls="--")
        axs[3].set(xlabel=r"$\alpha$ (relative)", ylabel=r"$V/V_{min}$", title="(d) GCV")
        x = np.arange(ds.sizes["impact"])
        axs[4].plot(x, 100 * np.log(ds["K_fit"] / ds["K_data"]), "o", mfc="none", ms=3,
                    label="K")
        if np.all(np.isfinite(ds["t_data"])):
            axs[4].plot(x, 100 * np.log(ds["t_fit"] / ds["t_data"]), "x", ms=3, label="$t_i$")
        axs[4].set(xlabel="impact", ylabel="ln(model/data), %", title="(e) residuals")
        axs[4].legend(fontsize=7)
        try:
            return save_figure(fig, stem)
        finally:
            plt.close(fig)
