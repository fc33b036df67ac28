"""The BR spectrum redone without Eq. (10): a regularised Prony inversion of the stand-in
impacts through the full hereditary model (issue 23).

The Southern-Thomas measurements are not available; the paper's own Fig. 4 curves at its balls
and speeds stand in for them (**STAND-IN DATA**, :func:`.br_full.stand_in_data`).
:func:`br_prony_dataset` fits a non-negative Prony spectrum to their ln K and ln t_i
(:func:`viscoimpact.measurements.prony_fit.invert_prony`: GCV penalty, bootstrap band, the window
the impacts sense) and sets H(tau), G_i(t_i), eta_i(t_i) beside the paper's Eq. (10) and the
full-model Eq. (10) fit of ``results/models/br_full.nc``, with the residuals of all three.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from ..cf import cf_vars
from ..fit_full import eq10_full_model
from ..ladder import Eq10Law
from ..measurements.prony_fit import PER_DECADE, invert_prony
from ..paper import PAPER
from ..spectrum import spectrum as H_of
from .br_full import stand_in_data

#: the three spectra compared: the paper's Eq. (10), the full-model Eq. (10) fit (C T kept),
#: and the Prony inversion
MODELS = ("paper", "eq10_full", "prony")


def br_prony_dataset(br_full: xr.Dataset, n_speeds: int = 6, materials: dict | None = None,
                        nu: float = 0.5, rho_steel: float = 7.8e3,
                        per_decade: float = PER_DECADE, n_t: int = 61, log=None) -> xr.Dataset:
    """The Prony inversion of the stand-in data beside the paper's and the full-model
    Eq. (10) spectra (``br_full``: the dataset of :func:`.br_full.br_full_dataset`, C T kept).
    Curves on ``n_t`` log-spaced times over the Prony grid."""
    sd = stand_in_data(n_speeds, materials, nu, rho_steel)
    mat = sd["material"]
    fit = invert_prony(sd["diameter"], mat["rho_steel"], sd["speed"], sd["K"], sd["t_i"],
                    nu=mat["nu"], per_decade=per_decade, log=log)
    if log is not None:
        log.info("Prony inversion: %d weights, alpha %.3g, window %.3g-%.3g s, rms %.3g, "
                 "%d Jacobians, %.1f s", fit.lam.size, fit.alpha, *fit.window,
                 float(np.sqrt(np.mean(fit.residuals ** 2))), fit.n_jacobians, fit.seconds)
    T, q, C = (float(v) for v in br_full["params"].sel(model="kept").values)
    laws = {"paper": sd["law"], "eq10_full": Eq10Law(T, q, C, True)}
    t = np.geomspace(fit.lam[0], fit.lam[-1], n_t)
    t_range = (float(sd["t_i"].min()), float(sd["t_i"].max()))
    n_imp = sd["K"].size
    Km, tm = np.empty((3, n_imp)), np.empty((3, n_imp))
    for j, m in enumerate(MODELS[:2]):
        Km[j], tm[j] = eq10_full_model(laws[m], sd["diameter"], mat["rho_steel"], sd["speed"],
                                       mat["nu"], t_range)
    Km[2], tm[2] = fit.K_fit, fit.t_fit
    mo = fit.moduli(t)
    Hp, Hsd = fit.H()
    G_i = np.array([laws["paper"].G_i(t), laws["eq10_full"].G_i(t), mo["G_i"]])
    eta = np.array([laws["paper"].eta_i(t), laws["eq10_full"].eta_i(t), mo["eta_i"]])
    H = np.array([H_of(t, w.T, w.q, w.C) for w in laws.values()])
    imp, mt = ("impact",), ("model", "t")
    v = {
        "K_data": (imp, sd["K"], "stand-in K (the paper's Fig. 4b curve, not measurements)",
                   "1"),
        "t_data": (imp, sd["t_i"], "stand-in t_i (the paper's Fig. 4a curve, not "
                   "measurements)", "s"),
        "K_model": (("model", "impact"), Km, "K of the full model, Eqs. (1)-(6), with each "
                    "spectrum", "1"),
        "t_model": (("model", "impact"), tm, "t_i of the full model with each spectrum", "s"),
        "G_i": (mt, G_i, "G_i(t_i): Eq. (10), or G_inf + sum of the Prony weights with "
                "lambda >= t_i", "Pa"),
        "eta_i": (mt, eta, "eta_i(t_i): Eq. (10), or eta + sum of G_k lambda_k over lambda < "
                  "t_i", "Pa s"),
        "H_eq10": (("model10", "t"), H, "H(tau) of Eq. (10), paper's and full-model fit",
                   "Pa"),
        "G_i_sd": (("t",), mo["G_i_sd"], "1-sd band of the Prony G_i (bootstrap)", "Pa"),
        "eta_i_sd": (("t",), mo["eta_i_sd"], "1-sd band of the Prony eta_i (bootstrap)",
                     "Pa s"),
        "H": (("lam",), Hp, "H(lambda_k) = G_k / dln lambda of the Prony inversion", "Pa"),
        "H_sd": (("lam",), Hsd, "1-sd band of H (bootstrap of the linearised fit)", "Pa"),
        "G": (("lam",), fit.G, "Prony weight G_k", "Pa"),
        "resolution": (("lam",), fit.resolution, "diagonal of the model-resolution matrix",
                       "1"),
        "gcv": (("alpha",), fit.gcv, "generalised cross-validation function V(alpha)", "1"),
    }
    ds = xr.Dataset(
        cf_vars(v),
        coords={
            "impact": ("impact", np.arange(n_imp), {"long_name": "impact", "units": "1"}),
            "diameter": ("impact", sd["diameter"], {"long_name": "steel ball diameter",
                                                    "units": "m"}),
            "speed": ("impact", sd["speed"], {"long_name": "impact speed U0", "units": "m/s"}),
            "model": ("model", np.array(MODELS), {"long_name": "spectrum: paper's Eq. (10), "
                      "full-model Eq. (10) fit (C T kept), Prony inversion", "units": ""}),
            "model10": ("model10", np.array(MODELS[:2]), {"long_name": "Eq. (10) spectra",
                                                         "units": ""}),
            "t": ("t", t, {"long_name": "impact duration t_i (or relaxation time)",
                           "units": "s"}),
            "lam": ("lam", fit.lam, {"long_name": "relaxation time of the Prony grid",
                                     "units": "s"}),
            "alpha": ("alpha", fit.alphas, {"long_name": "penalty strength / trace(J^T J) "
                      "/ trace(L^T L)", "units": "1"}),
        },
        attrs=_attrs(fit, sd, (T, q, C)),
    )
    return ds


def _attrs(fit, sd: dict, eq10_full: tuple[float, float, float]) -> dict:
    """The attributes of :func:`br_prony_dataset`: the inversion's settings and results."""
    T, q, C = eq10_full
    mat = sd["material"]
    return {
        "title": "BR relaxation spectrum from the impacts without Eq. (10): regularised "
                 "Prony inversion through the full hereditary model",
        "paper": PAPER,
        "data_note": "STAND-IN DATA: the Southern-Thomas measurements are not available; "
                     "the paper's fitted curves (Fig. 4a, 4b) at its balls and speeds "
                     "stand in for them",
        "equations": "Eqs. (1)-(6) with a Prony spectrum (fit); Eq. (10) (paper, full-model "
                     "fit); Eq. (7) split for G_i, eta_i",
        "solver": "viscoimpact.measurements.prony_fit.invert_prony (Gauss-Newton with nnls, "
                  "GCV, bootstrap band; solve_hereditary_fast_batch, "
                  f"rtol {fit.info['rtol']:g})",
        "tolerance": f"fast hereditary solver rtol {fit.info['rtol']:g}",
        "alpha": fit.alpha, "window_lo_s": fit.window[0], "window_hi_s": fit.window[1],
        "G_inf_Pa": fit.G_inf, "eta_Pa_s": fit.eta, "lam_fast_s": fit.lam_fast,
        "sigma_ln": fit.sigma, "dof": fit.dof, "n_jacobians": fit.n_jacobians,
        "G_e": float(mat["G_e"]), "eq10_full_T_q_C": [T, q, C],
        "paper_T_q_C": [float(sd["law"].T), float(sd["law"].q), float(sd["law"].C)],
        "poisson_ratio": float(mat["nu"]), "rho_steel": float(mat["rho_steel"]),
        "package_version": __version__,
    }


def _rms(ds: xr.Dataset, model: str) -> float:
    r = np.concatenate([np.log(ds["K_model"].sel(model=model) / ds["K_data"]),
                        np.log(ds["t_model"].sel(model=model) / ds["t_data"])])
    return float(np.sqrt(np.mean(r ** 2)))


#: the impact durations (s) of the table rows: the paper's T and a long impact, both inside
#: the sensed window of the stand-in data
ROW_TIMES = (1.517e-3, 1.0e-2)


def br_prony_rows(ds: xr.Dataset, tol: float = 0.1) -> pd.DataFrame:
    """Replication-table rows (beyond the paper, STAND-IN DATA): the paper's G_i and eta_i of
    Eq. (10) at the durations ROW_TIMES against the Prony inversion through the full model;
    verdict by the table's ``tolerance`` rule (``agrees`` if abs(rel_diff) <= ``tol``, the
    br_full stage's), the band, window and the rms residuals of the three spectra in the
    note."""
    if not (isinstance(tol, (int, float)) and 0 < tol < 1):
        raise ValueError(f"tol must lie in (0, 1); got {tol!r}")
    rms = {m: _rms(ds, m) for m in MODELS}
    lo, hi = ds.attrs["window_lo_s"], ds.attrs["window_hi_s"]
    rows = []
    paper = Eq10Law(*(float(x) for x in np.atleast_1d(ds.attrs["paper_T_q_C"])), True)
    lt = np.log(ds["t"].values)
    for ti in ROW_TIMES:
        for var, sdv, unit, what in (("G_i", "G_i_sd", "Pa", "G_i"),
                                     ("eta_i", "eta_i_sd", "Pa s", "eta_i")):
            p = float(getattr(paper, what)(ti))
            # the Prony curve and band at ti: log-interpolated between the drawn times
            v = float(np.exp(np.interp(math.log(ti), lt, np.log(ds[var].sel(model="prony")))))
            sd_i = float(np.interp(math.log(ti), lt, ds[sdv].values))
            rel = v / p - 1
            rows.append({
                "id": f"br_prony.{what}.{1e3 * ti:.3g}ms",
                "quantity": f"BR {what}(t_i = {1e3 * ti:.3g} ms) of the Prony spectrum "
                            "found through the full hereditary model from the paper's curves "
                            "(stand-in data), against the paper's Eq. (10)",
                "paper_value": p, "reproduced_value": v, "unit": unit, "rel_diff": rel,
                "verdict": "agrees" if abs(rel) <= tol else "differs",
                "note": f"band +- {sd_i:.2g} {unit} (1 sd); rule tolerance "
                        f"{tol:g}; window the impacts sense {1e3 * lo:.2g}-{1e3 * hi:.3g} ms; "
                        "rms ln(model/data) through the full model: Prony "
                        f"{100 * rms['prony']:.2g} %, Eq. (10) fitted "
                        f"{100 * rms['eq10_full']:.2g} %, paper's Eq. (10) "
                        f"{100 * rms['paper']:.2g} %; STAND-IN DATA: the paper's Fig. 4 curves "
                        "at its balls and speeds, not the measurements"})
    return pd.DataFrame(rows)
