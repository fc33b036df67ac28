"""Figure of a user's impact data inverted beside the paper's BR result (Fig. 4 style).

Kept apart from :mod:`viscoimpact.measurements` so that restyling the figure reruns only the
plot rule, not the inversion.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

from .common import draw_and_save, log_axes

_POINTS = {"color": "tab:blue", "marker": "o", "ls": "none", "ms": 3.5, "mfc": "none"}
_FIT = {"color": "tab:blue", "ls": "-", "lw": 1.4}
_BAND = {"color": "tab:blue", "alpha": 0.18, "lw": 0}
_PAPER = {"color": "k", "ls": "--", "lw": 1.1}
_FULL = {"color": "tab:red", "marker": "x", "ls": "none", "ms": 4.0}
_FIT_LABEL = "fit to these impacts"


def _ticks_125(axis) -> None:
    """Log axis labelled at 1, 2, 5 x 10^k (for ranges under a decade or two)."""
    axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FormatStrFormatter("%g"))
    axis.set_minor_formatter(NullFormatter())


def _pm(x: float, se: float, fmt: str = ".4g") -> str:
    return f"{x:{fmt}} $\\pm$ {se:.2g}"


#: at most this many impacts are drawn as points (every k-th beyond; the fit uses all)
MAX_POINTS = 5000


def plot_measurement(ds: xr.Dataset, stem: str | os.PathLike,
                     boot: xr.Dataset | None = None) -> list[Path]:
    """Six panels against t_i: (a) K, (b) beta, (c) G_i/C, (d) eta_i, (e) H, (f) t_i against
    X = (M^2/(R U0))^{1/5} (Eq. 14, Fig. 4a).  User's impacts as points, the fitted law as a
    line with its 95 % band (bootstrap percentiles if ``boot`` is given, else the covariance
    band of beta), the paper's BR law (T, q, C of the dataset's paper_* attributes) dashed."""
    return draw_and_save(lambda d: _draw_measurement(d, boot), ds, stem)


def _band(ds: xr.Dataset, boot: xr.Dataset | None) -> tuple[dict | None, str]:
    """The 95 % bands by panel key (bootstrap percentiles, else beta's covariance band)."""
    if boot is not None:
        return ({k: (boot[f"{k}_lo"].values, boot[f"{k}_hi"].values)
                 for k in ("beta", "G_over_C", "eta", "H")}, "95 % band (bootstrap)")
    if "beta_law_lo" in ds:
        return ({"beta": (ds["beta_law_lo"].values, ds["beta_law_hi"].values)},
                "95 % band (covariance)")
    return None, "95 % band (covariance)"


def _draw_measurement(ds: xr.Dataset, boot: xr.Dataset | None):
    a = ds.attrs
    t = ds["contact_time"].values
    tg = ds["t_i"].values
    C, Cp = float(a["C_Pa"]), float(a["paper_C_Pa"])
    paper_label = (f"paper's BR (T = {1e3 * float(a['paper_T_s']):.4g} ms, "
                   f"q = {float(a['paper_q']):.3g})")
    band, band_label = _band(ds, boot)
    full = a.get("model_served") == "full" and "K_full" in ds
    pts_label = "impacts (Eq. 14 and K" + (", read through (7))" if full else ")")
    step = -(-t.size // MAX_POINTS)  # every step-th impact drawn: 1e5 markers take minutes
    shown = slice(None, None, step)
    if step > 1:
        pts_label += f"; 1 in {step} of {t.size} shown"
    panels = [
        ("(a)", "restitution coefficient $K$", ds["K"].values, ds["K_law"].values,
         ds["K_paper"].values, None),
        ("(b)", r"$\beta = \eta_i/(G_i t_i)$", ds["beta"].values, ds["beta_law"].values,
         ds["beta_paper"].values, "beta"),
        ("(c)", "$G_i/C$", ds["G_i"].values / C, ds["G_law"].values / C,
         ds["G_paper"].values / Cp, "G_over_C"),
        ("(d)", r"$\eta_i$ (Pa s)", ds["eta_i"].values, ds["eta_law"].values,
         ds["eta_paper"].values, "eta"),
        ("(e)", "$H(t_i)$ (Pa)", None, ds["H_law"].values, ds["H_paper"].values, "H"),
    ]
    fig, axes = plt.subplots(2, 3, figsize=(9.6, 6.0), layout="constrained")
    for ax, (tag, ylabel, pts, law, paper, bkey) in zip(axes.flat, panels, strict=False):
        if band is not None and bkey in band:
            ax.fill_between(tg, *band[bkey], label=band_label, **_BAND)
        ax.plot(tg, law, label=_FIT_LABEL, **_FIT)
        ax.plot(tg, paper, label=paper_label, **_PAPER)
        if pts is not None:
            ax.plot(t[shown], pts[shown], label=pts_label, **_POINTS)
        log_axes(ax, "contact time $t_i$ (s)", ylabel, tag)
    for axx in (axes[0, 1], axes[0, 2]):
        _ticks_125(axx.yaxis)
    handles, labels = axes[0, 1].get_legend_handles_labels()
    if full:
        full_label = "full model at the impacts (lines in a, f: the fit through (7))"
        axes[0, 0].plot(ds["t_full"].values[shown], ds["K_full"].values[shown],
                        label=full_label, **_FULL)
        axes[1, 2].plot(ds["mass_speed"].values[shown], ds["t_full"].values[shown], **_FULL)
        h, lab = axes[0, 0].get_legend_handles_labels()
        handles.append(h[lab.index(full_label)])
        labels.append(full_label)
    fig.legend(handles, labels, loc="outside lower center",
               ncol=len(labels) if len(labels) < 5 else 3)
    ax = axes[1, 2]
    ax.plot(ds["mass_speed_law"].values, tg, label=_FIT_LABEL, **_FIT)
    ax.plot(ds["mass_speed_paper"].values, tg, label=paper_label, **_PAPER)
    ax.plot(ds["mass_speed"].values[shown], t[shown], label="impacts", **_POINTS)
    log_axes(ax, r"$(M^2/(R U_0))^{1/5}$ (kg$^{2/5}$ s$^{1/5}$ m$^{-2/5}$)",
              "contact time $t_i$ (s)", "(f) Eq. (14)")
    _ticks_125(ax.xaxis)
    xlim = axes[0, 0].get_xlim()
    for axx in axes.flat[:5]:
        axx.set_xlim(*xlim)
    name = a.get("measurement", Path(str(a["source_file"])).stem)
    synth = " - SYNTHETIC DATA" if a.get("synthetic") in ("all", "some") else ""
    synth += " - full hereditary model" if full else ""
    fig.suptitle(
        f"{name}{synth}: T = {_pm(a['T_s'] * 1e3, a['T_s_stderr'] * 1e3)} ms, "
        f"q = {_pm(a['q'], a['q_stderr'])}, C = {_pm(C, a['C_Pa_stderr'], '.4g')} Pa "
        f"({int(a['n_impacts'])} impacts, $\\nu$ = {a['poisson_ratio']:g})",
        fontsize=9,
    )
    return fig

