"""Charts of the benchmark: work-precision (error against time per solve) and the stability map.

Kept apart from :mod:`viscoimpact.plots.common` (the paper's figures) so that restyling one does
not rerun the other; both use its reproducible :func:`~viscoimpact.plots.common.save_figure`.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.colors import BoundaryNorm, ListedColormap

from ..bench.methods import STATUS
from .common import draw_and_save, log_axes

#: line style of each method in the work-precision chart
METHOD_STYLE = {
    "rk2": {"color": "tab:brown", "marker": "v", "label": "paper's RK2 (fixed dt, Heun)"},
    "rk45": {"color": "tab:orange", "marker": "s", "label": "scipy RK45"},
    "dop853": {"color": "tab:red", "marker": "D", "label": "scipy DOP853"},
    "radau": {"color": "tab:purple", "marker": "^", "label": "scipy Radau"},
    "lsoda": {"color": "tab:pink", "marker": "<", "label": "scipy LSODA"},
    "taylor": {"color": "k", "marker": "o", "label": "ours: numba Taylor (solve_impact)"},
    "interpolant": {"color": "tab:green", "marker": "*", "label": "universal-curve interpolant"},
    "eq11": {"color": "tab:blue", "marker": "P", "label": "Eq. (11) asymptote"},
    "eq12": {"color": "tab:cyan", "marker": "X", "label": "Eq. (12) asymptote"},
    "heyoka": {"color": "tab:olive", "marker": "h", "label": "heyoka taylor_adaptive"},
    "heyoka_batch": {"color": "tab:gray", "marker": "H", "label": "heyoka batch (8 lanes)"},
    "numbalsoda_lsoda": {"color": "gold", "marker": ">", "label": "numbalsoda LSODA"},
    "numbalsoda_dop853": {"color": "darkred", "marker": "d", "label": "numbalsoda DOP853"},
}
#: colour of each status of the stability map, in the order of bench.STATUS
STATUS_COLORS = ["#d9f0d3", "#fee08b", "#fdae61", "#d73027", "#762a83", "#4575b4", "#222222"]
#: errors of exactly zero are drawn at this floor
ERROR_FLOOR = 1e-17


def plot_work_precision(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Max (solid) and median (dotted) relative error in K and tau_i against wall time per
    solve, log-log, one line per method through its settings; settings where some points
    failed are circled in red.  Writes ``stem.png`` and ``stem.pdf``."""
    return draw_and_save(_draw_work_precision, ds, stem)


def _draw_work_precision(ds: xr.Dataset):
    panels = (("K", "restitution coefficient $K$"), ("tau_i", r"impact duration $\tau_i$"))
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.8), layout="constrained", sharex=True)
    for ax, (q, title) in zip(axes, panels, strict=True):
        for i, m in enumerate(ds["method"].values):
            style = METHOD_STYLE.get(str(m), {"color": "grey", "marker": ".", "label": str(m)})
            nf = ds["n_fail"].values[i]
            keep = nf >= 0
            t = ds["time_per_solve"].values[i][keep]
            mx = np.maximum(ds[f"max_err_{q}"].values[i][keep], ERROR_FLOOR)
            md = np.maximum(ds[f"median_err_{q}"].values[i][keep], ERROR_FLOOR)
            ax.plot(t, mx, color=style["color"], marker=style["marker"], ms=4, lw=1.2,
                    label=style["label"])
            ax.plot(t, md, color=style["color"], ls=":", lw=0.9)
            bad = nf[keep] > 0
            if np.any(bad):
                ax.plot(t[bad], mx[bad], ls="none", marker="o", ms=9, mfc="none",
                        mec="red", mew=1.0)
        log_axes(ax, "wall time per solve (s)", "relative error (max solid, median dotted)",
                 title)
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], ls="none", marker="o", ms=9, mfc="none", mec="red"))
    labels.append("some points failed")
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=7)
    return fig


def plot_stability(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """One panel per method: the status of every (s, setting), coloured by bench.STATUS;
    a dot marks solves that evaluated the right-hand side at y < 0.  Writes stem.png/.pdf."""
    return draw_and_save(_draw_stability, ds, stem)


def _draw_stability(ds: xr.Dataset):
    methods = [str(m) for m in ds["method"].values]
    ncol = 3
    nrow = -(-len(methods) // ncol)
    cmap = ListedColormap(STATUS_COLORS)
    norm = BoundaryNorm(np.arange(len(STATUS) + 1) - 0.5, cmap.N)
    s = ds["s"].values
    ls = np.log10(s)
    edges = np.concatenate([[ls[0] - 0.5 * (ls[1] - ls[0])], 0.5 * (ls[1:] + ls[:-1]),
                            [ls[-1] + 0.5 * (ls[-1] - ls[-2])]])
    fig, axes = plt.subplots(nrow, ncol, figsize=(9.0, 1.5 * nrow + 1.0),
                             layout="constrained", squeeze=False)
    for ax, m in zip(axes.ravel(), methods, strict=False):
        st = ds["status"].sel({"method": m}).values.astype(float)
        sets = ds["setting"].sel({"method": m}).values
        rows = np.flatnonzero((st >= 0).any(axis=1))
        st = st[rows]
        ax.pcolormesh(edges, np.arange(rows.size + 1) - 0.5, np.ma.masked_less(st, 0),
                      cmap=cmap, norm=norm)
        neg = ds["negative"].sel({"method": m}).values[rows] > 0
        jj, kk = np.nonzero(neg)
        ax.plot(ls[kk], jj, ls="none", marker=".", ms=2.5, color="k")
        ax.set_yticks(np.arange(rows.size))
        ax.set_yticklabels(["-" if not np.isfinite(x) else f"{x:.0e}"
                            for x in sets[rows]], fontsize=6)
        ax.set_title(m, loc="left", fontsize=8)
        ax.set_xlim(edges[0], edges[-1])
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(False)
    for ax in axes.ravel()[len(methods):]:
        ax.set_axis_off()
    for ax in axes[-1]:
        ax.set_xlabel(r"$\log_{10} s$")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in STATUS_COLORS]
    handles.append(plt.Line2D([], [], ls="none", marker=".", color="k"))
    labels = [*STATUS, "y < 0 visited"]
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=7)
    fig.supylabel("setting: dt (rk2) or rtol", fontsize=8)
    return fig


def plot_hereditary_work_precision(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Work-precision of the fast hereditary solver (dataset of
    :func:`viscoimpact.bench.hereditary.hereditary_work_precision`): max relative error in K and
    t_i over the BR scenes against CPU time per impact, one line per Prony series (modes per
    decade) through the tolerances, and Radau at rtol 1e-8 on the same series (open
    markers).  Writes ``stem.png`` and ``stem.pdf``."""
    return draw_and_save(_draw_hereditary_work_precision, ds, stem)


def _draw_hereditary_work_precision(ds: xr.Dataset):
    panels = (("K", "restitution coefficient $K$"), ("t_i", "impact duration $t_i$"))
    pds = ds["per_decade"].values
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(pds)))
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.6), layout="constrained", sharex=True,
                             sharey=True)
    for ax, (q, title) in zip(axes, panels, strict=True):
        for i, pd in enumerate(pds):
            row = ds.sel({"per_decade": pd})
            n = int(row["n_modes"])
            t = row["fast_time"].values
            e = np.maximum(row[f"fast_err_{q}"].values, ERROR_FLOOR)
            ax.plot(t, e, color=colors[i], marker="o", ms=4, lw=1.2,
                    label=f"fast, {n} modes ({int(pd)}/decade)")
            for tt, ee, rt in zip(t, e, ds["rtol"].values, strict=True):
                if i > 0:  # the rtols of the first series label them all
                    break
                ax.annotate(f"{rt:.0e}", (tt, ee), fontsize=5, xytext=(3, 2),
                            textcoords="offset points", color=colors[i])
            ax.plot(float(row["radau_time"]),
                    max(float(row[f"radau_err_{q}"]), ERROR_FLOOR), ls="none",
                    marker="^", ms=6, mfc="none", mec=colors[i],
                    label=f"Radau rtol 1e-8, {n} modes")
        log_axes(ax, "CPU time per impact (s)", "max relative error over the scenes", title)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=7)
    return fig
