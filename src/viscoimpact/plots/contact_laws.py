"""The contact laws of DEM and multibody codes beside the paper's model
(results/models/contact_laws.png, .pdf), from
:func:`viscoimpact.replication.contact_laws.paper_comparison`."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
import xarray as xr

from .common import draw_and_save

#: label and style of each law (the order of contact_laws.LAWS)
LAW_STYLE = {
    "linear_const_e": ("linear, constant e", {"color": "tab:gray", "ls": "-"}),
    "hertz_const_e": ("Hertz, constant e (Tsuji)", {"color": "tab:blue", "ls": "-"}),
    "hunt_crossley": ("Hunt-Crossley", {"color": "tab:orange", "ls": "--"}),
    "lankarani_nikravesh": ("Lankarani-Nikravesh", {"color": "tab:green", "ls": "--"}),
    "flores": ("Flores et al.", {"color": "tab:red", "ls": "-."}),
    "gonthier": ("Gonthier et al.", {"color": "tab:purple", "ls": "-."}),
    "kelvin_voigt": ("Kelvin-Voigt (Brilliantov)", {"color": "tab:cyan", "ls": ":"}),
    "drake_point": ("Drake point contact", {"color": "tab:brown", "ls": ":"}),
}

#: floor of the |relative error| axis (errors of 0 at U_ref drawn there)
ERR_FLOOR = 1e-5


def plot_contact_laws(ds: xr.Dataset, stem: str | os.PathLike) -> list[Path]:
    """One row per material: (a) e(U0) of the model (black) and of each law, (b) the contact
    time, (c) |e_law/e_model - 1| (solid) and |t_law/t_model - 1| (dashed) with the 1 % and
    10 % lines; the reference speed marked."""
    return draw_and_save(_draw_contact_laws, ds, stem)


def _draw_contact_laws(ds: xr.Dataset):
    mats = [str(m) for m in ds["material"].values]
    fig, axes = plt.subplots(len(mats), 3, figsize=(10.0, 2.5 * len(mats) + 0.8),
                             layout="constrained", squeeze=False)
    for r, m in enumerate(mats):
        d = ds.sel(material=m)
        ok = np.isfinite(d["speed"].values)
        U = d["speed"].values[ok]
        a, b, c = axes[r]
        a.plot(U, d["e_model"].values[ok], color="k", lw=2.0, label="paper's model")
        tm = d["t_model"].values[ok]
        unit, f = ("ms", 1e3) if np.nanmax(tm) > 1e-3 else (r"$\mu$s", 1e6)
        b.plot(U, f * tm, color="k", lw=2.0)
        for law in d["law"].values:
            label, style = LAW_STYLE.get(str(law), (str(law), {}))
            el = d["e_law"].sel(law=law).values[ok]
            tl = d["t_law"].sel(law=law).values[ok]
            a.plot(U, el, lw=1.1, label=label, **style)
            b.plot(U, np.where(np.isfinite(tl), f * tl, np.nan), lw=1.1, **style)
            for v, ls in (("rel_err_e", "-"), ("rel_err_t", "--")):
                err = np.abs(d[v].sel(law=law).values[ok])
                err = np.where(np.isfinite(err), np.maximum(err, ERR_FLOOR), np.nan)
                c.plot(U, err, lw=1.0, color=style.get("color"), ls=ls)
        for tol, ls in ((0.01, "-"), (0.1, "--")):
            c.axhline(tol, color="0.4", lw=0.7, ls=ls)
        U_ref = float(d["U_ref"])
        for ax in (a, b, c):
            ax.axvline(U_ref, color="0.6", lw=0.7, ls=":")
            ax.set_xscale("log")
        b.set_yscale("log")
        c.set_yscale("log")
        c.set_ylim(ERR_FLOOR, 10.0)
        a.set_ylabel(f"{m}: e")
        b.set_ylabel(rf"$t_c$ ({unit})")
        b.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        b.yaxis.set_minor_formatter(matplotlib.ticker.ScalarFormatter())
        c.set_ylabel("|relative error|")
        M, R = float(d["ball_mass"]), float(d["ball_radius"])
        a.set_title(f"{m}: M = {M * 1e3:.3g} g, R = {R * 1e3:.3g} mm, "
                    f"calibrated at {U_ref:.3g} m/s", fontsize=8, loc="left")
    for ax in axes[-1]:
        ax.set_xlabel(r"$U_0$ (m/s)")
    axes[0, 2].plot([], [], color="k", ls="-", label="in e")
    axes[0, 2].plot([], [], color="k", ls="--", label=r"in $t_c$")
    axes[0, 2].legend(loc="upper left", fontsize=7)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=5, fontsize=7)
    return fig
