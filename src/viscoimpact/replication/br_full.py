"""The BR spectrum through the full hereditary model: how far does dropping (7) move it?

The Southern-Thomas measurements are not available; the paper's own fitted curves stand in
for them (**stand-in data**, labelled so): at each of its balls (Fig. 4b diameters) and speeds
(0.03-1.7 m/s, log-spaced), K(t_i) of Fig. 4b, K = K(beta) with beta = (T/t_i)^q, and t_i(X) of
Fig. 4a, the self-consistent t_i of (7) with G_i(t_i) of Eq. (10), C = 0.87 G_e — i.e. the
paper's model (approximation 7) at the paper's (T, q, C).  :func:`br_full_dataset` finds the
(T, q, C) for which the full model, Eqs. (1)-(6), reproduces those K and t_i
(:func:`viscoimpact.fit_full.fit_eq10_full`: least squares in ln K and ln t_i, covariance),
with Eq. (10)'s Newtonian part C T kept or dropped, and their spectra beside the paper's.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from ..fit_full import fit_eq10_full
from ..ladder import Eq10Law, approx7_moduli, impact_approx7
from ..paper import PAPER
from ..scales import sphere_mass
from .approx7 import br_material

READINGS = ("kept", "dropped")


def stand_in_data(n_speeds: int = 6, materials: dict | None = None, nu: float = 0.5,
                  rho_steel: float = 7.8e3) -> dict[str, np.ndarray]:
    """The paper's curves at the experiments' balls and speeds: (7) with the paper's law."""
    mat = br_material(materials, nu=nu, rho_steel=rho_steel)
    law = Eq10Law(mat["T"], mat["q"], mat["C"], dashpot=True)
    lo, hi = mat["speed_range"]
    d, u = np.meshgrid(np.asarray(mat["diameters"], float),
                       np.geomspace(lo, hi, int(n_speeds)), indexing="ij")
    d, u = d.ravel(), u.ravel()
    K, t = np.empty(d.size), np.empty(d.size)
    for i in range(d.size):
        R = d[i] / 2
        a7 = impact_approx7(*approx7_moduli(law), float(sphere_mass(R, mat["rho_steel"])), R,
                            float(u[i]), mat["nu"])
        K[i], t[i] = a7["K"], a7["t_i"]
    return {"diameter": d, "speed": u, "K": K, "t_i": t, "law": law, "material": mat}


def br_full_dataset(n_speeds: int = 6, materials: dict | None = None, nu: float = 0.5,
                    rho_steel: float = 7.8e3, n_t: int = 61, log=None) -> xr.Dataset:
    """Stand-in data, the full-model fits for both readings of C T, their parameters with
    covariance against the paper's, and G_i/G_e, eta_i, H of each against t_i (1e-4-1e-1 s)."""
    sd = stand_in_data(n_speeds, materials, nu, rho_steel)
    mat, law = sd["material"], sd["law"]
    fits = {}
    for r in READINGS:
        fits[r] = fit_eq10_full(sd["diameter"], mat["rho_steel"], sd["speed"], sd["K"],
                                sd["t_i"], nu=mat["nu"], x0=(law.T, law.q, law.C),
                                dashpot=(r == "kept"))
        if log is not None:
            f = fits[r]
            log.info("C T %s: T = %.4g s, q = %.4g, C = %.4g Pa (%d evaluations)", r, f["T"],
                     f["q"], f["C"], f["nfev"])
    t = np.geomspace(1e-4, 1e-1, n_t)
    Ge = mat["G_e"]
    laws = {"paper": law, **{r: Eq10Law(fits[r]["T"], fits[r]["q"], fits[r]["C"], r == "kept")
                             for r in READINGS}}
    model = ("paper", *READINGS)
    imp, md, par = ("impact",), ("model", "t"), ("model", "param")

    def spec(fn):
        return np.array([fn(laws[m]) for m in model])

    from ..spectrum import spectrum as H_of

    v = {
        "K_data": (imp, sd["K"], "stand-in K: the paper's Fig. 4b curve K(beta(t_i)) at (7)'s t_i "
                   "(not measurements)", "1"),
        "t_data": (imp, sd["t_i"], "stand-in t_i: the paper's Fig. 4a curve, (7) with "
                   "Eq. (10) (not measurements)", "s"),
        "K_fit": (("reading", "impact"), np.array([fits[r]["K_fit"] for r in READINGS]),
                  "K of the full model with the fitted (T, q, C)", "1"),
        "t_fit": (("reading", "impact"), np.array([fits[r]["t_fit"] for r in READINGS]),
                  "t_i of the full model with the fitted (T, q, C)", "s"),
        "params": (par, np.array([[laws[m].T, laws[m].q, laws[m].C] for m in model]),
                   "T (s), q (1), C (Pa) of Eq. (10): the paper's and the full-model fits",
                   "s, 1, Pa"),
        "params_se": (par, np.array([[np.nan] * 3] + [list(fits[r]["se"]) for r in READINGS]),
                      "standard errors of the fitted T, q, C (from the covariance)", "s, 1, Pa"),
        "cov": (("reading", "param", "param2"), np.array([fits[r]["cov"] for r in READINGS]),
                "covariance of (T, q, C) of the fit", "s, 1, Pa products"),
        "rms_residual": (("reading",), np.array([np.sqrt(np.mean(fits[r]["residuals"] ** 2))
                                                 for r in READINGS]),
                         "rms of ln(model/data) over K and t_i", "1"),
        "G_ratio": (md, spec(lambda w: w.G_i(t) / Ge), "G_i(t_i)/G_e, Eq. (10)", "1"),
        "eta": (md, spec(lambda w: w.eta_i(t)), "eta_i(t_i), Eq. (10)", "Pa s"),
        "H": (md, spec(lambda w: H_of(t, w.T, w.q, w.C)), "H(t_i), Eq. (10)", "Pa"),
    }
    ds = xr.Dataset(
        {k: (dims, val, {"long_name": ln, "units": un}) for k, (dims, val, ln, un) in v.items()},
        coords={
            "impact": ("impact", np.arange(sd["K"].size), {"long_name": "impact", "units": "1"}),
            "diameter": ("impact", sd["diameter"], {"long_name": "steel ball diameter",
                                                    "units": "m"}),
            "speed": ("impact", sd["speed"], {"long_name": "impact speed U0", "units": "m/s"}),
            "reading": ("reading", np.array(READINGS), {"long_name": "Newtonian part C T of "
                        "Eq. (10) in the full model", "units": ""}),
            "model": ("model", np.array(model), {"long_name": "paper's (T, q, C) or the "
                      "full-model fit with C T kept/dropped", "units": ""}),
            "param": ("param", np.array(["T", "q", "C"]), {"long_name": "parameter",
                                                           "units": ""}),
            "param2": ("param2", np.array(["T", "q", "C"]), {"long_name": "parameter",
                                                             "units": ""}),
            "t": ("t", t, {"long_name": "impact duration t_i", "units": "s"}),
        },
        attrs={
            "title": "BR spectrum through the full hereditary model: (T, q, C) of Eq. (10) "
                     "fitted to the paper's curves",
            "paper": PAPER,
            "data_note": "STAND-IN DATA: the Southern-Thomas measurements are not available; the "
                         "paper's fitted curves (Fig. 4a t_i(X), Fig. 4b K(t_i)) at its balls "
                         "and speeds stand in for them",
            "equations": "Eqs. (1)-(6) with Eq. (10)'s spectrum (fit); Eq. (7) + Eqs. (8)-(9) "
                         "(stand-in data)",
            "solver": "viscoimpact.fit_full.fit_eq10_full (scipy least_squares in ln K, ln t_i; "
                      "solve_hereditary_fast_batch, rtol 1e-6)",
            "G_e": float(Ge),
            "package_version": __version__,
        },
    )
    return ds


def br_full_rows(ds: xr.Dataset, tol: float = 0.1) -> pd.DataFrame:
    """Rows for the replication table: the paper's T, q, C/G_e against the full-model fits
    (both readings of C T); verdict 'agrees' within ``tol`` relative, else 'differs'."""
    rows = []
    Ge = float(ds.attrs["G_e"])
    paper = ds["params"].sel(model="paper").values
    for r in ds["reading"].values:
        fit = ds["params"].sel(model=str(r)).values
        se = ds["params_se"].sel(model=str(r)).values
        for j, (name, unit, scale) in enumerate((("T", "s", 1.0), ("q", "1", 1.0),
                                                 ("C/G_e", "1", 1.0 / Ge))):
            p, v = paper[j] * scale, fit[j] * scale
            rel = v / p - 1
            rows.append({
                "id": f"br_full.{name.replace('/', '_over_')}.{r}",
                "quantity": f"BR {name} of Eq. (10) fitted through the full hereditary model "
                            f"(C T {r}) to the paper's curves (stand-in data)",
                "paper_value": p, "reproduced_value": v, "unit": unit, "rel_diff": rel,
                "verdict": "agrees" if abs(rel) <= tol else "differs",
                "note": f"+- {se[j] * scale:.2g} (1 sd); stand-in data: the paper's Fig. 4 "
                        "curves at its balls and speeds, not the measurements",
            })
    return pd.DataFrame(rows)
