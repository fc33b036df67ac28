"""Fig. 3: the specific dissipated energy E_d(U0) of PMMA and PS and the error of Eq. (13)."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .common import _C, FIG3_DATA_MARGIN, _fit_label, _plain_log_ticks, draw_and_save


def plot_fig3(ds: xr.Dataset, stem: str | os.PathLike,
              validity_tolerance: float = 0.1) -> list[Path]:
    """Fig. 3: E_d(U0) for PMMA (a) and PS (b) with the paper's laws, the fits, Eq. (13) and
    the full solver; (c) the error of Eq. (13) against the full solver over the whole U0 grid,
    with a line at ``validity_tolerance`` (config fig2.validity_tolerance in the pipeline).
    """
    return draw_and_save(lambda d: _draw_fig3(d, validity_tolerance), ds, stem)


def _draw_fig3(ds: xr.Dataset, validity_tolerance: float):
    fig = plt.figure(figsize=(7.2, 6.4), layout="constrained")
    gs = fig.add_gridspec(2, 2, height_ratios=[1.25, 1.0])
    axes = [fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])]
    ax_c = fig.add_subplot(gs[1, :])
    u_data = ds["point_U0"].values
    xlim = (u_data.min() / FIG3_DATA_MARGIN[0], u_data.max() * FIG3_DATA_MARGIN[1])
    for ax, mat, tag in zip(axes, list(ds["material"].values), ("(a)", "(b)"), strict=True):
        _material_panel(ax, ds, mat, tag, xlim)
    _error_panel(ax_c, ds, validity_tolerance)
    return fig


def _material_panel(ax, ds: xr.Dataset, mat: str, tag: str, xlim: tuple) -> None:
    """(a) or (b): the data of ``mat``, its published law, the fits, Eq. (13), the full solver."""
    u0 = ds["U0"].values
    dx = (u0 >= xlim[0]) & (u0 <= xlim[1])
    laws = {"PMMA": "I", "PS": "II"}
    m = list(ds["material"].values).index(mat)
    col = _C.get(mat, "k")
    samples = np.flatnonzero(ds["sample_material"].values == mat)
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
            label=_fit_label(float(ds["fit_free_c"][m]), float(ds["fit_free_c_stderr"][m]),
                             float(ds["fit_free_n"][m]), float(ds["fit_free_n_stderr"][m])))
    ax.plot(u0[dx], ds["Ed_fit_fixed"][m][dx], color=col, ls="--", lw=1.2,
            label=_fit_label(float(ds["fit_fixed_c"][m]), float(ds["fit_fixed_c_stderr"][m])))
    k0 = samples[0]
    eta = float(ds["eta_i"][k0])
    if str(ds["eta_i_route"].values[k0]) == "law III":
        ax.plot(u0[dx], ds["Ed_law_III"][dx], color="k", ls="-.", lw=1.0,
                label=rf"III: $E_d$ = {float(ds['law_III_c']):g} $U_0^{{2.2}}$"
                      rf" = Eq. (13), $\eta_i$ = {eta:.3g} Pa s")
    else:
        ax.plot([], [], color=col, ls="--", lw=1.2,
                label=r"  = Eq. (13), $\eta_i$ = "
                      + ", ".join(f"{float(ds['eta_i'][k]):.3g}" for k in samples) + " Pa s")
    ax.plot(u0[dx], ds["Ed_full"][k0][dx], color=_C["full"], lw=1.6,
            label=r"full solver at the same $\eta_i$: $(1-K)\,U_0^2/2$")
    ax.set(xscale="log", yscale="log")
    ax.set_xlim(*xlim)
    _plain_log_ticks(ax, [30, 50, 100, 200, 300])
    ax.set_xlabel(r"impact speed $U_0$ (m/s)")
    ax.set_ylabel(r"specific dissipated energy $E_d$ (J/kg)")
    ax.set_title(f"{tag} {mat}", loc="left")
    ax.legend(loc="upper left", fontsize=6.2, handlelength=2.4)
    ax.set_ylim(top=ax.get_ylim()[1] * 6)


def _error_panel(ax_c, ds: xr.Dataset, validity_tolerance: float) -> None:
    """(c): where the low-viscosity law holds, against the speeds of the data."""
    u0 = ds["U0"].values
    for mat in ds["material"].values:
        k0 = np.flatnonzero(ds["sample_material"].values == mat)[0]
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
