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
from ..cf import cf_var, cf_vars
from ..fit_full import FIT_RTOL, eq10_full_model, fit_eq10_full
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


def _check_settings(n_speeds, n_t, t_min, t_max, rtol) -> None:
    """Bad settings: an error naming the argument, before any work."""
    for name, v, lo in (("n_speeds", n_speeds, 2), ("n_t", n_t, 2)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise ValueError(f"{name} must be an integer >= {lo}; got {v!r}")
    if not (np.isfinite(t_min) and np.isfinite(t_max) and 0 < t_min < t_max):
        raise ValueError(f"t_min, t_max must satisfy 0 < t_min < t_max; got {t_min!r}, "
                         f"{t_max!r}")
    if not (isinstance(rtol, (int, float)) and 1e-12 <= rtol <= 1e-2):
        raise ValueError(f"rtol must lie in [1e-12, 1e-2]; got {rtol!r}")


def br_full_dataset(n_speeds: int = 6, materials: dict | None = None, nu: float = 0.5,
                    rho_steel: float = 7.8e3, n_t: int = 61, t_min: float = 1e-4,
                    t_max: float = 1e-1, rtol: float = FIT_RTOL, log=None) -> xr.Dataset:
    """Stand-in data, the full-model fits for both readings of C T (Eqs. 1-6 with Eq. 10's
    spectrum, solver tolerance ``rtol``), their parameters with covariance against the
    paper's, the full model at the paper's (T, q, C), and G_i/G_e, eta_i, H of each against
    t_i (``n_t`` log-spaced over [t_min, t_max] s).

    Raises ValueError on bad settings (before any work) and RuntimeError, with the last
    iterate, if a fit does not converge (no dataset is returned)."""
    _check_settings(n_speeds, n_t, t_min, t_max, rtol)
    sd = stand_in_data(n_speeds, materials, nu, rho_steel)
    mat, law = sd["material"], sd["law"]
    t_range = (float(sd["t_i"].min()), float(sd["t_i"].max()))
    fits, at_paper = {}, {}
    for r in READINGS:
        fits[r] = fit_eq10_full(sd["diameter"], mat["rho_steel"], sd["speed"], sd["K"],
                                sd["t_i"], nu=mat["nu"], x0=(law.T, law.q, law.C),
                                dashpot=(r == "kept"), rtol=rtol)
        # the paper's (T, q, C) through the full model: what keeping (7)'s values would give
        at_paper[r] = eq10_full_model(Eq10Law(law.T, law.q, law.C, r == "kept"),
                                      sd["diameter"], mat["rho_steel"], sd["speed"], mat["nu"],
                                      t_range, rtol)
        if log is not None:
            f = fits[r]
            log.info("C T %s: T = %.4g s, q = %.4g, C = %.4g Pa (%d evaluations, %s)", r,
                     f["T"], f["q"], f["C"], f["nfev"], f["message"])
    t = np.geomspace(t_min, t_max, n_t)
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
        "K_paper_full": (("reading", "impact"), np.array([at_paper[r][0] for r in READINGS]),
                         "K of the full model with the paper's (T, q, C)", "1"),
        "t_paper_full": (("reading", "impact"), np.array([at_paper[r][1] for r in READINGS]),
                         "t_i of the full model with the paper's (T, q, C)", "s"),
        "rms_residual_paper": (("reading",), np.array([_rms(at_paper[r], sd) for r in READINGS]),
                               "rms of ln(model/data) over K and t_i, full model with the "
                               "paper's (T, q, C)", "1"),
        "nfev": (("reading",), np.array([fits[r]["nfev"] for r in READINGS]),
                 "model evaluations of the fit (without the Jacobian's)", "1"),
        "G_ratio": (md, spec(lambda w: w.G_i(t) / Ge), "G_i(t_i)/G_e, Eq. (10)", "1"),
        "eta": (md, spec(lambda w: w.eta_i(t)), "eta_i(t_i), Eq. (10)", "Pa s"),
        "H": (md, spec(lambda w: H_of(t, w.T, w.q, w.C)), "H(t_i), Eq. (10)", "Pa"),
    }
    ds = xr.Dataset(
        cf_vars(v),
        coords=_coords(sd, mat, model, t),
        attrs=_attrs(rtol, Ge, mat),
    )
    return ds


def _coords(sd: dict, mat: dict, model: tuple, t: np.ndarray) -> dict:
    """The coordinates of br_full.nc."""
    return {
        "impact": cf_var("impact", np.arange(sd["K"].size), "impact", "1"),
        "diameter": cf_var("impact", sd["diameter"], "steel ball diameter", "m"),
        "speed": cf_var("impact", sd["speed"], "impact speed U0", "m/s"),
        "X": cf_var("impact", _fig4a_abscissa(sd["diameter"], sd["speed"], mat["rho_steel"]),
                    "(M^2/(R U0))^(1/5), the abscissa of Fig. 4a", "kg^(2/5) m^(-2/5) s^(1/5)"),
        "reading": cf_var("reading", np.array(READINGS), "Newtonian part C T of Eq. (10) in the "
                          "full model", ""),
        "model": cf_var("model", np.array(model), "paper's (T, q, C) or the full-model fit with "
                        "C T kept/dropped", ""),
        "param": cf_var("param", np.array(["T", "q", "C"]), "parameter", ""),
        "param2": cf_var("param2", np.array(["T", "q", "C"]), "parameter", ""),
        "t": cf_var("t", t, "impact duration t_i", "s"),
    }


def _attrs(rtol: float, Ge: float, mat: dict) -> dict:
    """The global attributes of br_full.nc."""
    return {
        "title": "BR spectrum through the full hereditary model: (T, q, C) of Eq. (10) "
                 "fitted to the paper's curves",
        "paper": PAPER,
        "data_note": "STAND-IN DATA: the Southern-Thomas measurements are not available; the "
                     "paper's fitted curves (Fig. 4a t_i(X), Fig. 4b K(t_i)) at its balls "
                     "and speeds stand in for them",
        "equations": "Eqs. (1)-(6) with Eq. (10)'s spectrum (fit); Eq. (7) + Eqs. (8)-(9) "
                     "(stand-in data)",
        "solver": "viscoimpact.fit_full.fit_eq10_full (scipy least_squares in ln K, ln t_i; "
                  f"solve_hereditary_fast_batch, rtol {rtol:g})",
        "tolerance": f"fast hereditary solver rtol {rtol:g}; least_squares xtol 1e-10, "
                     "ftol 1e-12, gtol 1e-10",
        "rtol": float(rtol),
        "G_e": float(Ge),
        "rho_steel": float(mat["rho_steel"]),
        "poisson_ratio": float(mat["nu"]),
        "package_version": __version__,

    }


def _rms(model: tuple[np.ndarray, np.ndarray], sd: dict) -> float:
    """rms of ln(model/data) over K and t_i (as the fit's residuals)."""
    r = np.concatenate([np.log(model[0] / sd["K"]), np.log(model[1] / sd["t_i"])])
    return float(np.sqrt(np.mean(r**2)))


def _fig4a_abscissa(diameter, speed, rho) -> np.ndarray:
    """(M^2/(R U0))^(1/5) of each impact, the abscissa of Fig. 4a."""
    R = np.asarray(diameter, float) / 2
    return (sphere_mass(R, rho) ** 2 / (R * np.asarray(speed, float))) ** 0.2


def br_full_rows(ds: xr.Dataset, tol: float = 0.1) -> pd.DataFrame:
    """Rows for the replication table: the paper's T, q, C/G_e of Eq. (10) against the
    full-model fits (both readings of C T); verdict 'agrees' if abs(fit/paper - 1) <= ``tol``
    (the table's ``tolerance`` rule for beyond-the-paper rows), else 'differs'."""
    if not (isinstance(tol, (int, float)) and 0 < tol < 1):
        raise ValueError(f"tol must lie in (0, 1); got {tol!r}")
    rows = []
    Ge = float(ds.attrs["G_e"])
    paper = ds["params"].sel(model="paper").values
    for r in ds["reading"].values:
        r = str(r)
        fit = ds["params"].sel(model=r).values
        se = ds["params_se"].sel(model=r).values
        rms = float(ds["rms_residual"].sel(reading=r))
        rms_p = float(ds["rms_residual_paper"].sel(reading=r))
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
                "note": f"+- {se[j] * scale:.2g} (1 sd); rule tolerance {tol:g}; rms "
                        f"ln(model/data) {100 * rms:.2g} % (the paper's T, q, C through the "
                        f"full model: {100 * rms_p:.2g} %); STAND-IN DATA: the paper's Fig. 4 "
                        "curves at its balls and speeds, not the measurements",
            })
    return pd.DataFrame(rows)
