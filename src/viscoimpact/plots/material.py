"""Steel balls on a material from a master curve (results/models/material.nc, issue 22): the
master curve and its Prony fit, e(U0) and t_i(U0) by the full model, (7), the loss-tangent rule
and a fitted Kelvin-Voigt solid, their errors, and the loss-tangent rung's calibration."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..ladder import A7, A_LT, P7, P_LT, SAFETY, SAFETY_LT
from .common import draw_and_save

_MODELS = (("full", "full model (1)-(6)", "-"), ("7", "approximation (7)", "--"),
           ("lt", "loss-tangent rule", ":"), ("kv", "Kelvin-Voigt, fitted G, $\\eta$", "-."))
_BALL_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")


def plot_material(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """Six panels: (a) G', G'' data and Prony fit, (b) tan delta, both with the impacts'
    frequencies shaded; (c) e(U0), (d) t_i(U0) per ball and model; (e) the error of (7), the
    rule and Kelvin-Voigt against the full model; (f) the rung's calibration: errors of (7)
    and the rule against the indicator I with both bounds.  Writes stem.png and stem.pdf."""
    return draw_and_save(draw_material, ds, stem)


def draw_material(ds: xr.Dataset) -> matplotlib.figure.Figure:
    """The figure of :func:`plot_material`, not saved (the caller closes it)."""
    U = ds["speed"].values
    D = ds["diameter"].values
    c_omega = float(ds.attrs["C_OMEGA"])
    w_imp = c_omega / ds["t_full"].values
    fig, axes = plt.subplots(2, 3, figsize=(11.5, 7.2), layout="constrained")
    (ax_g, ax_tan, ax_e), (ax_t, ax_err, ax_cal) = axes
    w, wd = ds["omega"].values, ds["omega_data"].values
    has_data = np.all(np.isfinite(wd))
    if has_data:
        ax_g.loglog(wd, ds["G_stor_data"], "o", ms=3, mfc="none", color="k", label="G' data")
        ax_g.loglog(wd, ds["G_loss_data"], "s", ms=3, mfc="none", color="0.5",
                    label="G'' data")
        ax_tan.semilogx(wd, ds["G_loss_data"] / ds["G_stor_data"], "o", ms=3, mfc="none",
                        color="k", label="data")
    ax_g.loglog(w, ds["G_stor_fit"], "-", color="tab:red", lw=1.2, label="G' Prony fit")
    ax_g.loglog(w, ds["G_loss_fit"], "--", color="tab:red", lw=1.2, label="G'' Prony fit")
    ax_tan.semilogx(w, ds["G_loss_fit"] / ds["G_stor_fit"], "-", color="tab:red", lw=1.2,
                    label="Prony fit")
    for ax in (ax_g, ax_tan):
        ax.axvspan(w_imp.min(), w_imp.max(), color="tab:green", alpha=0.15,
                   label=rf"impacts: $\omega_i$ = {c_omega:.3g}/$t_i$")
        ax.set_xlabel(r"$\omega$ [rad/s]")
    ax_g.set_ylabel("shear modulus [Pa]")
    ax_g.set_title(f"(a) master curve, fit rms {float(ds.attrs['fit_residual']):.2g}",
                   loc="left")
    ax_g.legend(loc="upper left")
    ax_tan.set_ylabel(r"tan $\delta$ = G''/G'")
    ax_tan.set_title(r"(b) loss tangent", loc="left")
    ax_tan.legend(loc="best")
    for i, d in enumerate(D):
        col = _BALL_COLORS[i % len(_BALL_COLORS)]
        for key, _label, ls in _MODELS:
            K = ds[f"K_{key}"].isel(diameter=i).values
            t = ds[f"t_{key}"].isel(diameter=i).values
            lab = None
            ax_e.semilogx(U, np.sqrt(K), ls=ls, color=col, lw=1.3, label=lab)
            ax_t.loglog(U, 1e3 * t, ls=ls, color=col, lw=1.3, label=lab)
            if key != "full":
                err = np.maximum(np.abs(K / ds["K_full"].isel(diameter=i).values - 1),
                                 np.abs(t / ds["t_full"].isel(diameter=i).values - 1))
                ax_err.loglog(U, err, ls=ls, color=col, lw=1.3, label=lab)
        ax_e.plot([], [], color=col, lw=4, label=f"D = {1e3 * d:g} mm")
    for _key, label, ls in _MODELS:
        ax_e.plot([], [], ls=ls, color="k", lw=1.3, label=label)
    ax_e.set_xlabel(r"$U_0$ [m/s]")
    ax_e.set_ylabel(r"$e = \sqrt{K}$")
    ax_e.set_title("(c) coefficient of restitution", loc="left")
    ax_e.set_ylim(0.0, 1.0)
    ax_t.set_xlabel(r"$U_0$ [m/s]")
    ax_t.set_ylabel(r"$t_i$ [ms]")
    ax_t.set_title("(d) impact duration", loc="left")
    ax_err.set_xlabel(r"$U_0$ [m/s]")
    ax_err.set_ylabel(r"max(|K/K$_{full}$-1|, |$t_i$/$t_{full}$-1|)")
    ax_err.set_title("(e) error against the full model", loc="left")
    handles, labels = ax_e.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=8)
    if "cal_indicator" in ds:
        ind = ds["cal_indicator"].values
        ok = ind > 0
        ax_cal.loglog(ind[ok], ds["cal_err7"].values[ok], "o", ms=3, mfc="none",
                      color="tab:blue", label="(7)")
        ax_cal.loglog(ind[ok], ds["cal_err_lt"].values[ok], "x", ms=4, color="tab:red",
                      label="loss-tangent rule")
        x = np.geomspace(ind[ok].min(), ind[ok].max(), 100)
        ax_cal.loglog(x, np.minimum(SAFETY * A7 * x**P7, 1.0), "--", color="tab:blue",
                      label="bound of (7)")
        ax_cal.loglog(x, np.minimum(SAFETY_LT * A_LT * x**P_LT, 1.0), "--", color="tab:red",
                      label="bound of the rule")
        ax_cal.set_xlabel("indicator I of (7)")
        ax_cal.set_ylabel("error against the full model")
        ax_cal.set_title("(f) calibration: one mode, BR, two peaks", loc="left")
        ax_cal.legend(loc="lower right", fontsize=7)
    else:
        ax_cal.set_visible(False)
    return fig
