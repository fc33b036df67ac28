"""Fig. 4 (a) t_i against (M^2/(R U0))^(1/5), (b) K against t_i; the BR spectrum of Eq. (10)."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import matplotlib.ticker
import xarray as xr

from ..paper import PAPER_BOUNDS
from .common import _C, _plain_log_ticks, _sci, draw_and_save, log_axes


def plot_fig4(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Fig. 4: (a) t_i against (M^2/(R U0))^{1/5}, Hertz line and the BR viscoelastic curve,
    with the range of the experiments; (b) K against t_i, BR from the universal curve and the
    NR lines from it at beta = (eta_i/G_i)/t_i, with Eq. (11) (dashed) where it is valid."""
    return draw_and_save(_draw_fig4, ds, stem)


def _draw_fig4(ds: xr.Dataset):
    t_ms = 1e3 * ds["t"].values
    X = ds["X"].values
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(7.2, 3.6), layout="constrained")
    Ge = float(ds["G_e"])
    ax_a.plot(X, 1e3 * ds["t_hertz"], color="0.3",
              label=rf"Hertz, elastic, $G_e$ = E/3 = ${_sci(Ge, 3)}$ Pa")
    ax_a.plot(X, 1e3 * ds["t_hertz_legend_as_shear"], color="0.6", ls="--", lw=0.9,
              label=rf"Hertz with $G$ = ${_sci(float(ds['G_legend']), 3)}$ Pa (legend) "
                    "as shear")
    ax_a.plot(ds["X_viscoelastic"], t_ms, color=_C["BR"], lw=1.6,
              label=rf"BR, Eq. (14) with $G_i(t_i)$, $C$ = {float(ds['C']) / Ge:.3g} $G_e$")
    ymin = 0.3
    n_b = ds.sizes["ball"]
    for b in range(n_b):
        y = ymin * 1.18 ** (b + 1)
        d_cm = 100 * float(ds["ball_diameter"][b])
        ax_a.plot([float(ds["X_min"][b]), float(ds["X_max"][b])], [y, y],
                  color="tab:green", lw=2.2 if ds["ball_in_fig4a"][b] else 1.0)
        ax_a.text(float(ds["X_max"][b]) * 1.05, y, f"{d_cm:g} cm", fontsize=5.5,
                  va="center", color="tab:green")
    u_lo, u_hi = (float(u) for u in ds["speed_experiments"].values)
    ax_a.plot([], [], color="tab:green", lw=2.0,
              label=f"X of the balls at {u_lo:g}-{u_hi:g} m/s (thick: in Fig. 4a)")
    ax_a.set(xscale="log", yscale="log")
    ax_a.set_xlim(X[0], X[-1] * 1.6)
    ax_a.set_ylim(ymin, 1e3 * float(ds["t"].max()) * 1.5)
    _plain_log_ticks(ax_a, [0.1, 0.2, 0.5, 1, 2, 5])
    _plain_log_ticks(ax_a, [0.5, 1, 2, 5, 10, 20, 50, 100], axis="y")
    ax_a.set_xlabel(r"$(M^2/(R\,U_0))^{1/5}$ (kg$^{2/5}$ s$^{1/5}$ m$^{-2/5}$)")
    ax_a.set_ylabel(r"impact duration $t_i$ (ms)")
    ax_a.set_title("(a)", loc="left")
    ax_a.legend(loc="upper left", fontsize=6.2)

    t_lo, t_hi = 1e3 * ds["t_experiments"].values
    ax_b.axvspan(t_lo, t_hi, color="0.88", zorder=0, label="durations of [11]")
    ax_b.plot(t_ms, ds["K_BR"], color=_C["BR"], lw=1.6,
              label=r"BR, $K(\beta)$ with $\beta = (T/t_i)^q$")
    lam = ds["nr_eta_over_G"].values
    ax_b.fill_between(t_ms, ds["K_NR"][0], ds["K_NR"][-1], color=_C["NR"], alpha=0.3, lw=0)
    tol11 = float(ds["eq11_tolerance"])
    for i in range(lam.size):
        ax_b.plot(t_ms, ds["K_NR"][i], color=_C["NR"], lw=1.0,
                  label=(rf"NR, $K(\beta)$, $\beta = (\eta_i/G_i)/t_i$, "
                         rf"$\eta_i/G_i$ = {lam[0] * 1e5:g}-"
                         rf"{lam[-1] * 1e5:g}$\times10^{{-5}}$ s" if i == 0 else None))
        ax_b.plot(t_ms, ds["K_NR_eq11"][i], color="k", lw=0.8, ls="--",
                  label=(f"NR, Eq. (11), where within {100 * tol11:g} % of $K(\\beta)$"
                         if i == 0 else None))
    k12 = PAPER_BOUNDS["large_beta"]
    ax_b.axhline(k12, color="0.4", ls=":", lw=0.9)
    ax_b.text(t_ms[0] * 1.05, 1.05 * k12, f"K = {k12:g}: paper's edge of Eq. (12)",
              fontsize=6,
              color="0.3", va="bottom")
    ax_b.set(xscale="log", yscale="log")
    ax_b.set_xlim(t_ms[0], t_ms[-1])
    ax_b.set_ylim(3e-3, 1.3)
    _plain_log_ticks(ax_b, [0.5, 1, 2, 5, 10, 20, 50, 100])
    _plain_log_ticks(ax_b, [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1], axis="y")
    ax_b.set_xlabel(r"impact duration $t_i$ (ms)")
    ax_b.set_ylabel("restitution coefficient $K$")
    ax_b.set_title("(b)", loc="left")
    ax_b.legend(loc="lower right", fontsize=6.5)
    return fig


def plot_br_spectrum(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """BR relaxation characteristics of Eq. (10): G_i/G_e, eta_i and H against t_i, closed
    form (line), numerical integration of the differential relation (dots), the printed
    exponent (dashed) and the paper's numbers (stars)."""
    return draw_and_save(_draw_br_spectrum, ds, stem)


def _draw_br_spectrum(ds: xr.Dataset):
    t_ms = 1e3 * ds["t"].values
    tc_ms = 1e3 * ds["t_check"].values
    every = max(1, ds.sizes["t"] // 12)
    fig, axes = plt.subplots(1, 3, figsize=(7.2, 3.0), layout="constrained")
    panels = (
        ("G_ratio", "G_ratio_numeric", "G_ratio_printed", "G_ratio_reported_at",
         r"$G_i(t_i)/G_e$", 1.0),
        ("eta_closed", "eta_numeric", "eta_printed", "eta_reported_at",
         r"$\eta_i(t_i)$ (Pa s)", 1.0),
        ("H_closed", "H_numeric", None, None, r"$H(t_i)$ (Pa)", 1.0),
    )
    for ax, (cl, nu, pr, rep, ylab, _), tag in zip(axes, panels, "abc", strict=True):
        ax.plot(t_ms, ds[cl], color="k", lw=1.4, label="Eq. (10), exponent (1-q)/q")
        ax.plot(t_ms[::every], ds[nu].values[::every], ls="none", marker="o", ms=3,
                mfc="none", mec="tab:red", label="quadrature of the relation")
        if pr is not None:
            ax.plot(t_ms, ds[pr], color="0.5", ls="--", lw=1.0, label="exponent 1-q, as printed")
        if rep is not None:
            ax.plot(tc_ms, ds[rep], ls="none", marker="*", ms=9, color="tab:green", label="paper")
        ax.axvspan(tc_ms[0], tc_ms[-1], color="0.9", zorder=0)
        log_axes(ax, r"$t_i$ (ms)", ylab, f"({tag})")
        ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(
            lambda v, _: f"{v:g}" if v < 1e4 else f"${_sci(v, 1)}$"))
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        _plain_log_ticks(ax, [0.5, 1, 2, 5, 10, 20, 50])
    axes[0].yaxis.set_major_locator(matplotlib.ticker.FixedLocator([1, 1.5, 2, 3, 4]))
    axes[1].yaxis.set_major_locator(matplotlib.ticker.FixedLocator([1e3, 2e3, 5e3]))
    axes[2].yaxis.set_major_locator(matplotlib.ticker.FixedLocator([1e5, 2e5, 5e5]))
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=4,
               fontsize=7)
    slope = float(ds["H_chord_slope"])
    axes[2].text(0.04, 0.06, f"mean log-log slope over\n{tc_ms[0]:g}-{tc_ms[-1]:g} ms "
                 f"(shaded): $-${slope:.3f}\npaper: $-${float(ds['H_slope_reported']):g}",
                 transform=axes[2].transAxes, fontsize=6.5)
    return fig
