"""The BR spectrum through the full hereditary model (results/models/br_full.nc): the paper's
Eq. (10) spectrum against the ones the full model, Eqs. (1)-(6), needs to reproduce the
paper's curves (stand-in data), for both readings of the Newtonian part C T."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.figure
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
import xarray as xr

from .common import STYLE, draw_and_save

#: the legend entry of the stand-in data, everywhere it is drawn
STAND_IN_LABEL = "stand-in: the paper's curves, not measurements"
_STYLE = {"paper": {"color": "k", "ls": "-"},
          "kept": {"color": "tab:red", "ls": "--"},
          "dropped": {"color": "tab:blue", "ls": ":"}}


def _label(ds: xr.Dataset, model: str) -> str:
    T, q, C = (float(x) for x in ds["params"].sel(model=model).values)
    head = "paper, (7)" if model == "paper" else f"full model, C T {model}"
    return (f"{head}: T = {1e3 * T:.3g} ms, q = {q:.3g}, "
            f"C = {C / float(ds.attrs['G_e']):.3g} $G_e$")


def plot_br_full(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Six panels: (a) G_i/G_e, (b) eta_i, (c) H of Eq. (10) against t_i for the paper's and
    both full-model (T, q, C); (d) the stand-in K(t_i) with both models' fits (full model
    fitted, and the full model at the paper's values), (e) t_i against (M^2/(R U0))^(1/5)
    (Fig. 4a's abscissa), (f) the residuals ln(model/data) of the fits.  Writes stem.png and
    stem.pdf (:func:`~viscoimpact.plots.common.save_figure`)."""
    return draw_and_save(draw_br_full, ds, stem)


def draw_br_full(ds: xr.Dataset) -> matplotlib.figure.Figure:
    """The figure of :func:`plot_br_full`, not saved (the caller closes it)."""
    t_ms = 1e3 * ds["t"].values
    models = [str(m) for m in ds["model"].values]
    d_cm = 100 * ds["diameter"].values
    balls = np.unique(d_cm)
    with matplotlib.rc_context(STYLE):
        fig, axes = plt.subplots(2, 3, figsize=(11.0, 6.6), layout="constrained")
        try:
            (ax_g, ax_e, ax_h), (ax_k, ax_t, ax_r) = axes
            for m in models:
                kw = {**_STYLE[m], "lw": 1.4}
                ax_g.plot(t_ms, ds["G_ratio"].sel(model=m), label=_label(ds, m), **kw)
                ax_e.plot(t_ms, ds["eta"].sel(model=m), **kw)
                ax_h.plot(t_ms, ds["H"].sel(model=m), **kw)
            for ax, ylab, title in (
                    (ax_g, r"$G_i/G_e$", "(a) $G_i(t_i)/G_e$, Eq. (10)"),
                    (ax_e, r"$\eta_i$ (Pa s)", r"(b) $\eta_i(t_i)$, Eq. (10)"),
                    (ax_h, r"$H$ (Pa)", r"(c) spectrum $H(t_i)$, Eq. (10)")):
                ax.set(xscale="log", yscale="log")
                ax.set_xlabel(r"$t_i$ (ms)")
                ax.set_ylabel(ylab)
                ax.set_title(title, loc="left", fontsize=8)
            ax_g.legend(fontsize=6.5, loc="best")

            t_data = 1e3 * ds["t_data"].values
            X = ds["X"].values
            ax_k.plot(t_data, ds["K_data"], "ko", ms=4, mfc="none", label=STAND_IN_LABEL)
            ax_t.plot(X, t_data, "ko", ms=4, mfc="none", label=STAND_IN_LABEL)
            for r in (str(x) for x in ds["reading"].values):
                st = _STYLE[r]
                for j, b in enumerate(balls):
                    sel = np.flatnonzero(d_cm == b)
                    sel = sel[np.argsort(ds["speed"].values[sel])]
                    lab = {"label": f"full model fitted, C T {r}"} if j == 0 else {}
                    ax_k.plot(1e3 * ds["t_fit"].sel(reading=r).values[sel],
                              ds["K_fit"].sel(reading=r).values[sel], color=st["color"],
                              ls=st["ls"], lw=1.1, marker=".", ms=3, **lab)
                    ax_t.plot(X[sel], 1e3 * ds["t_fit"].sel(reading=r).values[sel],
                              color=st["color"], ls=st["ls"], lw=1.1, marker=".", ms=3, **lab)
                    labp = ({"label": f"full model, paper's T, q, C, C T {r}"} if j == 0
                            else {})
                    ax_k.plot(1e3 * ds["t_paper_full"].sel(reading=r).values[sel],
                              ds["K_paper_full"].sel(reading=r).values[sel],
                              color=st["color"], ls="none", marker="x", ms=3, alpha=0.6,
                              **labp)
                res = ds["K_fit"].sel(reading=r).values / ds["K_data"].values
                ax_r.plot(t_data, np.log(res), color=st["color"], ls="none", marker="o",
                          ms=3, label=f"ln(K fit/K), C T {r}")
                rt = ds["t_fit"].sel(reading=r).values / ds["t_data"].values
                ax_r.plot(t_data, np.log(rt), color=st["color"], ls="none", marker="s",
                          ms=3, mfc="none", label=f"ln(t fit/t), C T {r}")
            ax_k.set(xscale="log", yscale="log")
            ax_k.set_xlabel(r"$t_i$ (ms)")
            ax_k.set_ylabel("restitution coefficient K")
            ax_k.set_title("(d) K against $t_i$ (stand-in data, not measurements)",
                           loc="left", fontsize=8)
            ax_k.legend(fontsize=6, loc="lower right")
            ax_t.set(xscale="log", yscale="log")
            ax_t.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax_t.set_xlabel(r"$(M^2/(R U_0))^{1/5}$ (SI)")
            ax_t.set_ylabel(r"$t_i$ (ms)")
            ax_t.set_title(f"(e) $t_i$, balls {balls.min():.3g}-{balls.max():.3g} cm "
                           "(stand-in data)", loc="left", fontsize=8)
            ax_t.legend(fontsize=6, loc="upper left")
            ax_r.axhline(0.0, color="0.4", lw=0.8)
            ax_r.set_xscale("log")
            ax_r.set_xlabel(r"$t_i$ (ms) of the stand-in data")
            ax_r.set_ylabel("ln(model/data)")
            ax_r.set_title("(f) residuals of the full-model fits", loc="left", fontsize=8)
            ax_r.legend(fontsize=6)
        except Exception:
            plt.close(fig)
            raise
    return fig
