"""Figures of the model comparisons (results/models/), written through plots.common.save_figure."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .common import draw_and_save

_CURVES = [
    ("paper", "paper, Eqs. (8)-(9)", {"color": "k", "ls": "-", "lw": 1.6}),
    ("kv_force", "Kelvin-Voigt, no attraction", {"color": "tab:blue", "ls": "-", "lw": 1.2}),
    ("kv_contact", "Kelvin-Voigt, to $y = 0$", {"color": "tab:red", "ls": "--", "lw": 1.2}),
]


def plot_models(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """K of the paper's model and of both Kelvin-Voigt variants against s and against beta
    (top), and the ratio K_KV/K_paper at equal s and at equal beta (bottom)."""
    return draw_and_save(_draw_models, ds, stem)


def _draw_models(ds: xr.Dataset):
    s = ds["s"].values
    fig, axes = plt.subplots(2, 2, figsize=(7.2, 6.0), layout="constrained")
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
        ax.set(xscale="log", yscale="log")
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
    return fig


def plot_approx7(br: xr.Dataset, one: xr.Dataset, stem: str | os.PathLike,
                 curve: xr.Dataset | None = None) -> list[Path]:
    """Approximation (7) against the full hereditary model.  (a) K against t_i for steel balls
    on BR (markers: full model, one colour per diameter; open: (7)); (b) t_i against
    (M^2/(R U0))^{1/5} (Fig. 4a's abscissa); (c) K_full/K_7 and t_full/t_7 against t_7;
    (d) one-mode solid: |K_full/K_7 - 1| against lambda/t_i."""
    return draw_and_save(lambda pair: _draw_approx7(*pair), (br, one), stem)


def _draw_approx7(br: xr.Dataset, one: xr.Dataset):
    d = br["diameter"].values
    fig, axes = plt.subplots(2, 2, figsize=(7.2, 6.0), layout="constrained")
    (a, b), (c, e) = axes
    cmap = plt.get_cmap("viridis")
    for i, di in enumerate(d):
        col = cmap(i / max(1, d.size - 1))
        lab = f"{100 * di:.2f} cm"
        a.plot(br["t_full"][i], br["K_full"][i], "o-", color=col, ms=3.5, lw=0.8, label=lab)
        a.plot(br["t_7"][i], br["K_7"][i], "o--", mfc="none", color=col, ms=3.5, lw=0.6)
        X = br["X"][i]
        b.plot(X, 1e3 * br["t_full"][i], "o-", color=col, ms=3.5, lw=0.8)
        b.plot(X, 1e3 * br["t_7"][i], "o--", mfc="none", color=col, ms=3.5, lw=0.6)
        c.plot(br["t_7"][i], 1 + br["dK"][i], "o-", color=col, ms=3.5, lw=0.8)
        c.plot(br["t_7"][i], 1 + br["dt"][i], "s:", color=col, ms=3, lw=0.6)
    a.set(xscale="log", yscale="log")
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
    e.set(xscale="log", yscale="log")
    e.set_xlabel(r"$\lambda / t_i$ (full model)")
    e.set_ylabel(r"$|K_{full}/K_{(7)} - 1|$, one-mode solid")
    e.legend(fontsize=7, loc="lower center")
    for ax, tag in zip(axes.ravel(), "abcd", strict=True):
        ax.set_title(f"({tag})", loc="left")
    return fig


def plot_adequacy(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Where approximation (7) is adequate (dataset of
    :func:`viscoimpact.replication.adequacy7.adequacy_dataset`): (a) BR, the error of (7) over
    ball diameter and speed, its 1 % and 10 % contours (solid) and those of the ladder's bound
    (dashed); (b) the error against t_i/lambda for each spectrum breadth, bound dashed."""
    return draw_and_save(_draw_adequacy, ds, stem)


def _draw_adequacy(ds: xr.Dataset):
    levels = [float(x) for x in ds["level"].values]
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(8.0, 3.6), layout="constrained")
    d_cm = 100 * ds["diameter"].values
    u = ds["speed"].values
    err = np.log10(np.maximum(ds["err_br"].values, 1e-8))
    bnd = np.log10(np.maximum(ds["bound_br"].values, 1e-8))
    m = ax_a.pcolormesh(u, d_cm, err, cmap="viridis", shading="nearest", vmin=-3.0, vmax=0.5)
    fig.colorbar(m, ax=ax_a, label=r"$\log_{10}$ error of (7)")
    for field, ls in ((err, "-"), (bnd, "--")):
        lv = [x for x in np.log10(levels) if field.min() < x < field.max()]
        if lv:  # a level the field does not cross has no contour
            cs = ax_a.contour(u, d_cm, field, levels=lv, colors="w", linewidths=1.0, linestyles=ls)
            ax_a.clabel(cs, fmt={x: f"{100 * 10 ** x:g} %" for x in lv}, fontsize=6)
    lo = float(ds["err_br"].min())
    if lo > max(levels):
        ax_a.text(0.03, 0.03, f"(7) off by {100 * lo:.0f}-"
                  f"{100 * float(ds['err_br'].max()):.0f} % everywhere",
                  transform=ax_a.transAxes, fontsize=7, color="k",
                  bbox={"fc": "w", "ec": "none", "alpha": 0.8})
    ax_a.add_patch(plt.Rectangle((0.03, 0.64), 1.7 - 0.03, 5.08 - 0.64, fill=False, ec="r", lw=1.0))
    ax_a.set(xscale="log", yscale="log")
    ax_a.set_xlabel("impact speed $U_0$ (m/s)")
    ax_a.set_ylabel("steel ball diameter (cm)")
    ax_a.set_title("(a) BR: error of (7); red: balls and speeds of [11]", loc="left", fontsize=8)
    colors = plt.cm.plasma(np.linspace(0.0, 0.8, ds.sizes["spectrum"]))
    for k, name in enumerate(ds["spectrum"].values):
        x = ds["t_over_lambda"].values[k]
        o = np.argsort(x)
        ax_b.plot(x[o], ds["err_breadth"].values[k][o], color=colors[k], lw=1.3, label=str(name))
        ax_b.plot(x[o], ds["bound_breadth"].values[k][o], color=colors[k], lw=0.8, ls="--")
    for lev in levels:
        ax_b.axhline(lev, color="0.4", ls=":", lw=0.9)
    ax_b.set(xscale="log", yscale="log")
    ax_b.set_ylim(1e-6, 10)
    ax_b.set_xlabel(r"$t_i/\lambda$ ($t_i/T$ for the Eq. (10) laws)")
    ax_b.set_ylabel("error of (7) (solid), ladder's bound (dashed)")
    ax_b.set_title("(b) breadth of the spectrum", loc="left", fontsize=8)
    ax_b.legend(fontsize=6.5, loc="lower center")
    return fig
