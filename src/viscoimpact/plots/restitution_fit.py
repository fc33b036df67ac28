"""Figure of a restitution-only fit (results/measurements/<name>/restitution_fit.png, .pdf)."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.ticker import FormatStrFormatter, MaxNLocator, NullFormatter

from .common import draw_and_save

#: readable names of the fitted parameters (the fit's internal names, ds.attrs["parameters"])
PARAMETER_LABELS = {
    "q": "q", "ln_T": "T", "ln_C": "C", "ln_TC25": "T C^(2/5)", "ln_G": "G_i",
    "ln_eta": "eta_i", "ln_P": "eta_i/G_i^(3/5)",
}
#: below this ratio of largest to smallest value an axis is linear: a log axis over less than
#: a decade has no major tick and its minor labels (8x10^-1, 9x10^-1) run together
LOG_RATIO = 10.0
_X_LABEL = r"$X = (M^2/(R U_0))^{1/5}$ (kg$^{2/5}$ s$^{1/5}$ m$^{-2/5}$)"


def readable_parameters(names: str) -> str:
    """"q, ln_TC25" -> "q, T C^(2/5)": the fit's parameter names as a reader knows them."""
    return ", ".join(PARAMETER_LABELS.get(n.strip(), n.strip()) for n in names.split(",")
                     if n.strip())


def _scale(ax, which: str, values: np.ndarray) -> None:
    """Axis ``which`` ("x", "y") of ``ax`` on a log scale over a decade or more, else linear
    with at most 5 plain labels."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    log = bool(v.size) and v.max() / v.min() >= LOG_RATIO
    (ax.set_xscale if which == "x" else ax.set_yscale)("log" if log else "linear")
    if log:
        return
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_major_locator(MaxNLocator(5))
    axis.set_major_formatter(FormatStrFormatter("%.4g"))
    axis.set_minor_formatter(NullFormatter())


def plot_restitution_fit(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """(a) K against X = (M^2/(R U0))^(1/5): the impacts and the fitted model (which depends
    on X only); (b) the contact times, measured and of the model, drawn only where there is
    one of them (a fit of restitutions alone, without a modulus, has neither: one panel)."""
    return draw_and_save(_draw_restitution_fit, ds, stem)


def _draw_restitution_fit(ds: xr.Dataset):
    X = ds["mass_speed"].values
    o = np.argsort(X)
    t = ds["contact_time"].values
    tf = ds["t_fit"].values
    measured, fitted = np.isfinite(t), np.isfinite(tf)
    two = bool(measured.any() or fitted.any())
    fig, axes = plt.subplots(1, 2 if two else 1, figsize=(7.2 if two else 4.6, 3.4),
                             layout="constrained", squeeze=False)
    a = axes[0, 0]
    a.plot(X, ds["K"].values, "o", mfc="none", ms=4, label="impacts")
    a.plot(X[o], ds["K_fit"].values[o], "-", color="C1", lw=1.3, label=f"fit ({ds.attrs['law']})")
    a.set_ylabel("K")
    _scale(a, "y", np.concatenate([ds["K"].values, ds["K_fit"].values]))
    if two:
        b = axes[0, 1]
        if measured.any():
            b.plot(X[measured], 1e3 * t[measured], "o", mfc="none", ms=4, label="measured")
        if fitted.any():
            b.plot(X[o], 1e3 * tf[o], "-", color="C1", lw=1.3, label="fit, Eq. (14)")
        else:
            b.text(0.5, 0.9, "fitted t_i not identifiable (no modulus)",
                   transform=b.transAxes, ha="center", va="top", fontsize=8)
        b.set_ylabel(r"$t_i$ (ms)")
        _scale(b, "y", 1e3 * np.concatenate([t[measured], tf[fitted]]))
    for ax in axes.flat:
        _scale(ax, "x", X)
        ax.set_xlabel(_X_LABEL)
        ax.legend(fontsize=7)
    missing = str(ds.attrs.get("not_identifiable", "")).strip()
    title = (f"{ds.attrs['measurement']}: "
             f"{readable_parameters(str(ds.attrs['parameters']))} fitted")
    if missing and missing.lower() != "none":
        title += f"; not identifiable: {missing}"
    if not two:
        title += "\n(no t_i measured and no modulus given: no t_i panel)"
    fig.suptitle(title, fontsize=8)
    return fig
