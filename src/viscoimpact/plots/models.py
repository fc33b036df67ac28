"""Figures of the model comparisons (results/models/), written through plots.common.save_figure."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .common import STYLE, save_figure

_CURVES = [
    ("paper", "paper, Eqs. (8)-(9)", {"color": "k", "ls": "-", "lw": 1.6}),
    ("kv_force", "Kelvin-Voigt, no attraction", {"color": "tab:blue", "ls": "-", "lw": 1.2}),
    ("kv_contact", "Kelvin-Voigt, to $y = 0$", {"color": "tab:red", "ls": "--", "lw": 1.2}),
]


def plot_models(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """K of the paper's model and of both Kelvin-Voigt variants against s and against beta
    (top), and the ratio K_KV/K_paper at equal s and at equal beta (bottom)."""
    s = ds["s"].values
    with matplotlib.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(7.2, 6.0), layout="constrained")
        try:
            (a, b), (c, d) = axes
            for name, label, style in _CURVES:
                K = ds[f"K_{name}"].values
                a.plot(s, K, label=label, **style)
                b.plot(ds[f"beta_{name}"].values, K, label=label, **style)
            a.plot(s, ds["K_pade36"].values, color="tab:cyan", ls=":", lw=1.6,
                   label="Pade [3/6], Muller & Poschel 2011")
            for name, _label, style in _CURVES[1:]:
                c.plot(s, 1.0 + ds[f"dK_s_{name}"].values, **style)
                d.plot(ds[f"beta_{name}"].values, 1.0 + ds[f"dK_beta_{name}"].values, **style)
            c.axhline(4.0 / 9.0, color="tab:blue", lw=0.8, ls=":")
            c.text(s[0] * 1.5, 4.0 / 9.0 * 1.15, "4/9", color="tab:blue", fontsize=8)
            for ax in (c, d):
                for lvl, ls in ((0.01, "-"), (0.1, "--")):
                    for v in (1 - lvl, 1 + lvl):
                        ax.axhline(v, color="0.6", lw=0.6, ls=ls)
            for ax in axes.ravel():
                ax.set_xscale("log")
                ax.set_yscale("log")
            k_min = max(1e-12, np.nanmin(ds["K_paper"].values) / 10)
            for ax in (a, b):
                ax.set_ylim(k_min, 2.0)
                ax.set_ylabel("restitution coefficient $K$")
            a.set_xlim(s[0], s[-1])
            a.set_xlabel(r"$s = g_2/g_1^{3/5}$")
            b.set_xlabel(r"$\beta = g_2/(g_1 \tau)$, each model's own duration")
            c.set_xlim(s[0], s[-1])
            c.set_ylim(1e-2, 2.0)
            c.set_xlabel(r"$s = g_2/g_1^{3/5}$")
            c.set_ylabel(r"$K_{KV}/K_{paper}$ at equal $s$")
            d.set_ylim(1e-2, 1e3)
            d.set_xlabel(r"$\beta$")
            d.set_ylabel(r"$K_{KV}(\beta)/K_{paper}(\beta)$")
            a.legend(loc="lower left", fontsize=7)
            for ax, tag in zip(axes.ravel(), "abcd", strict=True):
                ax.set_title(f"({tag})", loc="left")
            return save_figure(fig, stem)
        finally:
            plt.close(fig)


def plot_approx7(br: xr.Dataset, one: xr.Dataset, stem: str | os.PathLike,
                 curve: xr.Dataset | None = None) -> list[Path]:
    """Approximation (7) against the full hereditary model.  (a) K against t_i for steel balls
    on BR (markers: full model, one colour per diameter; open: (7)); (b) t_i against
    (M^2/(R U0))^{1/5} (Fig. 4a's abscissa); (c) K_full/K_7 and t_full/t_7 against t_7;
    (d) one-mode solid: |K_full/K_7 - 1| against lambda/t_i."""
    d = br["diameter"].values
    with matplotlib.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(7.2, 6.0), layout="constrained")
        try:
            (a, b), (c, e) = axes
            cmap = plt.get_cmap("viridis")
            for i, di in enumerate(d):
                col = cmap(i / max(1, d.size - 1))
                lab = f"{100 * di:.2f} cm"
                a.plot(br["t_full"][i], br["K_full"][i], "o-", color=col, ms=3.5, lw=0.8,
                       label=lab)
                a.plot(br["t_7"][i], br["K_7"][i], "o--", mfc="none", color=col, ms=3.5,
                       lw=0.6)
                X = br["X"][i]
                b.plot(X, 1e3 * br["t_full"][i], "o-", color=col, ms=3.5, lw=0.8)
                b.plot(X, 1e3 * br["t_7"][i], "o--", mfc="none", color=col, ms=3.5, lw=0.6)
                c.plot(br["t_7"][i], 1 + br["dK"][i], "o-", color=col, ms=3.5, lw=0.8)
                c.plot(br["t_7"][i], 1 + br["dt"][i], "s:", color=col, ms=3, lw=0.6)
            a.set_xscale("log")
            a.set_yscale("log")
            a.set_xlabel("impact duration $t_i$ (s)")
            a.set_ylabel("restitution coefficient $K$")
            a.legend(title="filled: full model; open: (7)", fontsize=6.5, title_fontsize=6.5,
                     loc="lower right")
            b.set_xlabel(r"$(M^2/(R U_0))^{1/5}$ (kg$^{2/5}$ s$^{1/5}$ m$^{-2/5}$)")
            b.set_ylabel("$t_i$ (ms)")
            c.set_xscale("log")
            c.set_xlabel("$t_i$ of (7) (s)")
            c.set_ylabel(r"full / (7):  $K$ (circles), $t_i$ (squares)")
            c.axhline(1.0, color="0.5", lw=0.6)
            for k, g1 in enumerate(one["g1"].values):
                x = one["lam_over_ti"][k].values
                y = np.abs(one["dK"][k].values)
                e.plot(x, y, "o-", ms=3, lw=0.9, label=f"$G_1/G_\\infty$ = {g1:g}")
            e.axvline(1.0, color="0.5", lw=0.6, ls=":")
            e.axhline(0.1, color="0.6", lw=0.6, ls="--")
            e.set_xscale("log")
            e.set_yscale("log")
            e.set_xlabel(r"$\lambda / t_i$ (full model)")
            e.set_ylabel(r"$|K_{full}/K_{(7)} - 1|$, one-mode solid")
            e.legend(fontsize=7, loc="lower center")
            for ax, tag in zip(axes.ravel(), "abcd", strict=True):
                ax.set_title(f"({tag})", loc="left")
            return save_figure(fig, stem)
        finally:
            plt.close(fig)
