"""Figures 3 and 4 and the butyl-rubber spectrum, drawn from the computed NetCDF files.

Same style and reproducible bytes as :mod:`viscoimpact.plotting` (``save_figure``).
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
import xarray as xr

from .paper import PAPER_BOUNDS
from .plotting import STYLE, save_figure

#: the x range of Fig. 3 (a), (b): the speeds of the data, widened by these factors below
#: and above (35-200 m/s -> 25-300 m/s)
FIG3_DATA_MARGIN = (1.4, 1.5)
_C = {"PMMA": "tab:blue", "PS": "tab:orange", "full": "tab:red", "NR": "tab:blue",
      "BR": "tab:red"}


def _sci(x: float, digits: int = 3) -> str:
    """x as m x 10^k in mathtext."""
    m, e = f"{x:.{digits - 1}e}".split("e")
    return rf"{m}\times10^{{{int(e)}}}"


def _pm(x: float, se: float, digits: int) -> str:
    """x with its standard error: 2 digits of the error beyond its first, or 1 sig. digit."""
    if se >= 10.0 ** -digits:
        return rf"{x:.{digits}f} $\pm$ {se:.{digits}f}"
    return rf"{x:.{digits}f} (s.e. {se:.0e})"


def _fit_label(c, c_se, n=None, n_se=None) -> str:
    if n is None:
        return rf"fit $c\,U_0^{{2.2}}$: $c$ = {_pm(c, c_se, 4)}"
    return rf"fit $c\,U_0^n$: $c$ = {c:.4f}, $n$ = {_pm(n, n_se, 3)}"


def _plain_log_ticks(ax, ticks, axis: str = "x") -> None:
    a = ax.xaxis if axis == "x" else ax.yaxis
    a.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
    a.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    a.set_minor_formatter(matplotlib.ticker.NullFormatter())


def plot_fig3(ds: xr.Dataset, stem: str | os.PathLike,
              validity_tolerance: float = 0.1) -> list[Path]:
    """Fig. 3: E_d(U0) for PMMA (a) and PS (b) with the paper's laws, the fits, Eq. (13) and
    the full solver; (c) the error of Eq. (13) against the full solver over the whole U0 grid,
    with a line at ``validity_tolerance`` (config fig2.validity_tolerance in the pipeline).
    """
    u0 = ds["U0"].values
    mats = list(ds["material"].values)
    smat = ds["sample_material"].values
    with matplotlib.rc_context(STYLE):
        fig = plt.figure(figsize=(7.2, 6.4), layout="constrained")
        gs = fig.add_gridspec(2, 2, height_ratios=[1.25, 1.0])
        axes = [fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])]
        ax_c = fig.add_subplot(gs[1, :])
        try:
            u_data = ds["point_U0"].values
            xlim = (u_data.min() / FIG3_DATA_MARGIN[0], u_data.max() * FIG3_DATA_MARGIN[1])
            dx = (u0 >= xlim[0]) & (u0 <= xlim[1])
            laws = {"PMMA": "I", "PS": "II"}
            for ax, mat, tag in zip(axes, mats, ("(a)", "(b)"), strict=True):
                m = mats.index(mat)
                col = _C.get(mat, "k")
                samples = np.flatnonzero(smat == mat)
                markers = ("o", "s", "^", "v")
                for j, k in enumerate(samples):
                    pts = ds["point_sample"].values == k
                    d = float(ds["sample_diameter"][k])
                    recon = bool(ds["point_reconstructed"].values[pts].all())
                    ax.plot(ds["point_U0"].values[pts], ds["point_Ed"].values[pts],
                            ls="none", marker=markers[j % 4], mfc="none", mec=col,
                            ms=6 - 2 * j, label=f"{d:g} mm" + (
                                f", sampled from fit {laws.get(mat, '')}" if recon else ""))
                c, n = float(ds["published_c"][m]), float(ds["published_n"][m])
                ax.plot(u0[dx], ds["Ed_published"][m][dx], color="0.45", lw=2.4, alpha=0.6,
                        label=rf"{laws.get(mat, '')}: $E_d$ = {c:g} $U_0^{{{n:g}}}$ [10]")
                ax.plot(u0[dx], ds["Ed_fit_free"][m][dx], color=col, ls=":", lw=1.4,
                        label=_fit_label(float(ds["fit_free_c"][m]),
                                         float(ds["fit_free_c_stderr"][m]),
                                         float(ds["fit_free_n"][m]),
                                         float(ds["fit_free_n_stderr"][m])))
                ax.plot(u0[dx], ds["Ed_fit_fixed"][m][dx], color=col, ls="--", lw=1.2,
                        label=_fit_label(float(ds["fit_fixed_c"][m]),
                                         float(ds["fit_fixed_c_stderr"][m])))
                k0 = samples[0]
                eta = float(ds["eta_i"][k0])
                route = str(ds["eta_i_route"].values[k0])
                if route == "law III":
                    ax.plot(u0[dx], ds["Ed_law_III"][dx], color="k", ls="-.", lw=1.0,
                            label=rf"III: $E_d$ = {float(ds['law_III_c']):g} $U_0^{{2.2}}$"
                                  rf" = Eq. (13), $\eta_i$ = {eta:.3g} Pa s")
                else:
                    ax.plot([], [], color=col, ls="--", lw=1.2,
                            label=r"  = Eq. (13), $\eta_i$ = "
                                  + ", ".join(f"{float(ds['eta_i'][k]):.3g}" for k in samples)
                                  + " Pa s")
                ax.plot(u0[dx], ds["Ed_full"][k0][dx], color=_C["full"], lw=1.6,
                        label=r"full solver at the same $\eta_i$: $(1-K)\,U_0^2/2$")
                ax.set_xscale("log")
                ax.set_yscale("log")
                ax.set_xlim(*xlim)
                _plain_log_ticks(ax, [30, 50, 100, 200, 300])
                ax.set_xlabel(r"impact speed $U_0$ (m/s)")
                ax.set_ylabel(r"specific dissipated energy $E_d$ (J/kg)")
                ax.set_title(f"{tag} {mat}", loc="left")
                ax.legend(loc="upper left", fontsize=6.2, handlelength=2.4)
                ax.set_ylim(top=ax.get_ylim()[1] * 6)

            # (c) where the low-viscosity law holds
            for mat in mats:
                k0 = np.flatnonzero(smat == mat)[0]
                ax_c.plot(u0, 100 * ds["eq13_rel_error"][k0], color=_C.get(mat, "k"),
                          label=rf"{mat}, $\eta_i$ = {float(ds['eta_i'][k0]):.3g} Pa s")
            tol_pc = 100.0 * validity_tolerance
            ax_c.axhline(tol_pc, color="0.3", ls=":", lw=1.0)
            ax_c.text(u0[0] * 1.3, 1.1 * tol_pc, f"{tol_pc:g} %", fontsize=7, color="0.3")
            lo, hi = ds["point_U0"].values.min(), ds["point_U0"].values.max()
            ax_c.axvspan(lo, hi, color="0.85", zorder=0, label="speeds of the data [10]")
            ax_c.set_xscale("log")
            ax_c.set_xlim(u0[0], u0[-1])
            ax_c.set_ylim(bottom=0.0)
            ax_c.set_xlabel(r"impact speed $U_0$ (m/s)")
            ax_c.set_ylabel("error of Eq. (13) (%)")
            ax_c.set_title(r"(c) error of the low-viscosity law: $E_d$(13)/$E_d$(full solver)"
                           r" $-$ 1 at the $\eta_i$ of (a), (b)", loc="left")
            ax_c.legend(loc="upper left", fontsize=7)
            return save_figure(fig, stem)
        finally:
            plt.close(fig)


def plot_fig4(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Fig. 4: (a) t_i against (M^2/(R U0))^{1/5}, Hertz line and the BR viscoelastic curve,
    with the range of the experiments; (b) K against t_i, BR from the universal curve and the
    NR lines of Eq. (11)."""
    t_ms = 1e3 * ds["t"].values
    X = ds["X"].values
    with matplotlib.rc_context(STYLE):
        fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(7.2, 3.6), layout="constrained")
        try:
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
            ax_a.set_xscale("log")
            ax_a.set_yscale("log")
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
            ax_b.fill_between(t_ms, ds["K_NR"][0], ds["K_NR"][-1], color=_C["NR"], alpha=0.3,
                              lw=0)
            for i in range(lam.size):
                ax_b.plot(t_ms, ds["K_NR"][i], color=_C["NR"], lw=1.0,
                          label=(rf"NR, Eq. (11), $\eta_i/G_i$ = {lam[0] * 1e5:g}-"
                                 rf"{lam[-1] * 1e5:g}$\times10^{{-5}}$ s" if i == 0 else None))
            k12 = PAPER_BOUNDS["large_beta"]
            ax_b.axhline(k12, color="0.4", ls=":", lw=0.9)
            ax_b.text(t_ms[0] * 1.05, 1.05 * k12, f"K = {k12:g}: paper's edge of Eq. (12)",
                      fontsize=6,
                      color="0.3", va="bottom")
            ax_b.set_xscale("log")
            ax_b.set_yscale("log")
            ax_b.set_xlim(t_ms[0], t_ms[-1])
            ax_b.set_ylim(3e-3, 1.3)
            _plain_log_ticks(ax_b, [0.5, 1, 2, 5, 10, 20, 50, 100])
            _plain_log_ticks(ax_b, [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1], axis="y")
            ax_b.set_xlabel(r"impact duration $t_i$ (ms)")
            ax_b.set_ylabel("restitution coefficient $K$")
            ax_b.set_title("(b)", loc="left")
            ax_b.legend(loc="lower right", fontsize=6.5)
            return save_figure(fig, stem)
        finally:
            plt.close(fig)


def plot_br_spectrum(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """BR relaxation characteristics of Eq. (10): G_i/G_e, eta_i and H against t_i, closed
    form (line), numerical integration of the differential relation (dots), the printed
    exponent (dashed) and the paper's numbers (stars)."""
    t_ms = 1e3 * ds["t"].values
    tc_ms = 1e3 * ds["t_check"].values
    every = max(1, ds.sizes["t"] // 12)
    with matplotlib.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(7.2, 3.0), layout="constrained")
        try:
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
                    ax.plot(t_ms, ds[pr], color="0.5", ls="--", lw=1.0,
                            label="exponent 1-q, as printed")
                if rep is not None:
                    ax.plot(tc_ms, ds[rep], ls="none", marker="*", ms=9, color="tab:green",
                            label="paper")
                ax.axvspan(tc_ms[0], tc_ms[-1], color="0.9", zorder=0)
                ax.set_xscale("log")
                ax.set_yscale("log")
                ax.set_xlabel(r"$t_i$ (ms)")
                ax.set_ylabel(ylab)
                ax.set_title(f"({tag})", loc="left")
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
            return save_figure(fig, stem)
        finally:
            plt.close(fig)
