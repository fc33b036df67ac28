"""Beyond the paper: steel balls on a material read from a DMA master curve (issue 22).

For a master curve (:func:`viscoimpact.material_files.read_material`, NNLS Prony fit) and steel
balls of several diameters over a range of speeds: e(U0) and t_i(U0) from the full hereditary
model, Eqs. (1)-(6), from approximation (7) (the paper's), from the loss-tangent rule
(:mod:`viscoimpact.loss_tangent`) and from a Kelvin-Voigt solid G + eta delta(t) (Eqs. 8-9)
whose two constants are fitted to the full model over all impacts; the rung the ladder serves
(:func:`viscoimpact.restitution`); the master curve and its Prony fit; and the loss-tangent
rung's calibration set (:func:`viscoimpact.ladder.loss_tangent_calibration_set`).
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr

from .. import __version__
from ..cf import cf_var, cf_vars
from ..hereditary_fast import solve_hereditary_fast
from ..ladder import (
    FULL_RTOL,
    approx7_moduli,
    impact_approx7,
    impact_loss_tangent,
    loss_tangent_calibration_set,
    prony_of,
    restitution,
)
from ..loss_tangent import C_OMEGA, dynamic_moduli
from ..material_files import MaterialData
from ..paper import PAPER
from ..scales import impact, sphere_mass

#: the scenes of the calibration panel: one-mode solids, BR, two-peak spectra (the pyvisco
#: material of ../shared is not needed by the pipeline)
CALIBRATION_FAMILIES = (0, 2, 4)


def fit_kelvin_voigt(R, M, U0, K, t_i, nu: float, G0: float, eta0: float) -> tuple[float, float]:
    """Constant (G, eta) (Pa, Pa s) of Eqs. (8)-(9) fitted to K and t_i of the impacts (least
    squares in ln K and ln t_i, scipy least_squares from (G0, eta0))."""
    from scipy.optimize import least_squares

    def res(p):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # dynamic-head warnings at trial moduli
            d = impact(np.exp(p[0]), np.exp(p[1]), R, U0, nu, M=M)
        return np.concatenate([np.log(d.K / K), np.log(d.t_i / t_i)])

    r = least_squares(res, [np.log(G0), np.log(eta0)], x_scale=1.0, xtol=1e-10, ftol=1e-12)
    return float(np.exp(r.x[0])), float(np.exp(r.x[1]))


def _impacts(mat: MaterialData, D: np.ndarray, U: np.ndarray, rho: float, nu: float,
             tol: float, log) -> tuple[dict, np.ndarray, tuple, tuple[float, float]]:
    """Every ball on every speed by the full model, (7), the loss-tangent rule and the rung
    served: the values by name, the rungs, R and M of each impact, the moduli of (7)."""
    shape = (D.size, U.size)
    out = {k: np.full(shape, np.nan) for k in
           ("K_full", "t_full", "K_7", "t_7", "K_lt", "t_lt", "K_served", "bound", "tan_delta")}
    level = np.empty(shape, dtype=object)
    R_all, M_all = np.empty(shape), np.empty(shape)
    G7, eta7 = [], []
    for i, d in enumerate(D):
        R = d / 2
        M = float(sphere_mass(R, rho))
        for j, u in enumerate(U):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # dynamic head: recorded by the caption
                a7 = impact_approx7(*approx7_moduli(mat.law), M, R, u, nu)
                prony = prony_of(mat.law, a7["t_i"])
                lt = impact_loss_tangent(prony, M, R, u, nu, t_guess=a7["t_i"])
                served = restitution(mat.law, M, R, u, nu, tol=tol)
            h = solve_hereditary_fast(prony, M, R, u, nu, rtol=FULL_RTOL)
            gp, gpp = dynamic_moduli(prony, C_OMEGA / h.t_i)
            vals = {"K_full": h.K, "t_full": h.t_i, "K_7": a7["K"], "t_7": a7["t_i"],
                    "K_lt": lt["K"], "t_lt": lt["t_i"], "K_served": served.K,
                    "bound": served.bound, "tan_delta": gpp / gp}
            for k, v in vals.items():
                out[k][i, j] = float(v)
            level[i, j] = served.level
            R_all[i, j], M_all[i, j] = R, M
            G7.append(a7["G_i"])
            eta7.append(a7["eta_i"])
        if log is not None:
            log.info("ball %.3g mm: %d speeds", 1e3 * d, U.size)
    return out, level, (R_all, M_all), (float(np.median(G7)), float(np.median(eta7)))


def _curve_vars(mat: MaterialData, t_i: float, n_curve: int) -> tuple[dict, np.ndarray]:
    """The master curve (NaN without one) and its Prony fit at ``n_curve`` frequencies."""
    curve = mat.curve
    if "omega" in curve:
        w_data = curve["omega"]
        w = np.geomspace(w_data[0], w_data[-1], n_curve)
        g_data = (curve["G_stor"], curve["G_loss"])
    else:
        w_data = np.full(1, np.nan)
        w = np.geomspace(1e-2, 1e8, n_curve)
        g_data = (np.full(1, np.nan), np.full(1, np.nan))
    gp_fit, gpp_fit = dynamic_moduli(prony_of(mat.law, t_i), w)
    D, W = ("datum",), ("omega",)
    return cf_vars({
        "omega_data": (D, w_data, "angular frequency of the master curve", "rad/s"),
        "G_stor_data": (D, g_data[0], "storage modulus G' (shear), data", "Pa"),
        "G_loss_data": (D, g_data[1], "loss modulus G'' (shear), data", "Pa"),
        "G_stor_fit": (W, gp_fit, "storage modulus G' of the Prony fit", "Pa"),
        "G_loss_fit": (W, gpp_fit, "loss modulus G'' of the Prony fit", "Pa")}), w


def material_dataset(mat: MaterialData, diameters_m, speeds, rho: float, nu: float,
                     tol: float = 1e-2, n_curve: int = 200, calibration: bool = True,
                     log=None) -> xr.Dataset:
    """The impacts of steel balls (``diameters_m`` m, density ``rho`` kg/m^3) at ``speeds``
    (m/s) on ``mat`` by every model, the master curve and its fit, and the loss-tangent
    calibration set (``calibration``).  See the module docstring."""
    D = np.asarray(diameters_m, float)
    U = np.asarray(speeds, float)
    out, level, (R_all, M_all), start = _impacts(mat, D, U, rho, nu, tol, log)
    Ukv = np.broadcast_to(U, level.shape)
    G_kv, eta_kv = fit_kelvin_voigt(R_all.ravel(), M_all.ravel(), Ukv.ravel(),
                                    out["K_full"].ravel(), out["t_full"].ravel(), nu, *start)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        kv = impact(G_kv, eta_kv, R_all, Ukv, nu, M=M_all)
    curve, w = _curve_vars(mat, float(np.median(out["t_full"])), n_curve)
    data = cf_vars({
        "K_full": (out["K_full"], "K, full hereditary model Eqs. (1)-(6)", "1"),
        "t_full": (out["t_full"], "t_i, full hereditary model", "s"),
        "K_7": (out["K_7"], "K, approximation (7) at its self-consistent t_i", "1"),
        "t_7": (out["t_7"], "t_i, approximation (7)", "s"),
        "K_lt": (out["K_lt"], "K, loss-tangent rule", "1"),
        "t_lt": (out["t_lt"], "t_i, loss-tangent rule", "s"),
        "K_kv": (kv.K, "K, Kelvin-Voigt G + eta delta(t) with fitted constants", "1"),
        "t_kv": (kv.t_i, "t_i, Kelvin-Voigt with fitted constants", "s"),
        "K_served": (out["K_served"], "K served by viscoimpact.restitution", "1"),
        "bound": (out["bound"], "relative error bound of the served K and t_i", "1"),
        "level": (level.astype(str), "rung that served", ""),
        "tan_delta": (out["tan_delta"], "tan delta at omega_i = C_OMEGA/t_i (full t_i)", "1"),
    }, ("diameter", "speed")) | curve
    coords = {
        "diameter": ("diameter", D, {"long_name": "steel ball diameter", "units": "m"}),
        "speed": ("speed", U, {"long_name": "impact speed U0", "units": "m/s"}),
        "omega": ("omega", w, {"long_name": "angular frequency", "units": "rad/s"}),
    }
    if calibration:
        cal = loss_tangent_calibration_set(families=CALIBRATION_FAMILIES, log=log)
        for k, ln in (("family", "scene family: 0 one mode, 2 BR (Eq. 10), 4 two peaks"),
                      ("indicator", "indicator I of (7) (viscoimpact.ladder)"),
                      ("err_lt", "error of the loss-tangent rule against the full model"),
                      ("err7", "error of (7) against the full model")):
            data[f"cal_{k}"] = cf_var(("scene",), cal[k], ln, "1")
    fit = mat.fit or {}
    attrs = {
        "title": "Steel balls on a material from a DMA master curve: full model, (7), the "
                 "loss-tangent rule and a fitted Kelvin-Voigt solid",
        "paper": PAPER,
        "material_file": mat.source, "material_format": mat.format,
        "material_notes": "; ".join(mat.notes),
        "fit_residual": float(fit.get("residual", np.nan)),
        "fit_max_residual": float(fit.get("max_residual", np.nan)),
        "fit_modes": int(fit.get("modes", len(getattr(mat.law, "G", [])))),
        "data_decades": float(mat.decades) if mat.decades is not None else np.nan,
        "equations": "Eqs. (1)-(6) (full), Eq. (7) + Eqs. (8)-(9) ((7), the loss-tangent rule "
                     "with G' and G''/omega at omega = C_OMEGA/t_i, Kelvin-Voigt)",
        "solver": f"solve_hereditary_fast rtol {FULL_RTOL:g}; scales.impact; NNLS Prony fit",
        "tolerance": float(tol),
        "C_OMEGA": float(C_OMEGA),
        "G_kv": G_kv, "eta_kv": eta_kv,
        "rho": float(rho), "poisson_ratio": float(nu),
        "package_version": __version__,
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def material_numbers(ds: xr.Dataset) -> str:
    """Fragment for the caption of the material figure (results/models/material.nc): the fit,
    the largest error of (7), the loss-tangent rule and the fitted Kelvin-Voigt solid against
    the full model, the rungs served, and the calibration's largest errors."""
    from .captions import number, percent, span, substitutions

    def err(key):
        e = np.maximum(np.abs(ds[f"K_{key}"] / ds["K_full"] - 1).values,
                       np.abs(ds[f"t_{key}"] / ds["t_full"] - 1).values)
        return percent(float(e.max()), 2)

    levels, counts = np.unique(ds["level"].values.astype(str), return_counts=True)
    a = ds.attrs
    values = {
        "n_balls": str(ds.sizes["diameter"]),
        "diameters": ", ".join(number(1e3 * d, 3) for d in ds["diameter"].values),
        "speeds": span(float(ds["speed"].min()), float(ds["speed"].max())),
        "n_speeds": str(ds.sizes["speed"]),
        "fit_residual": number(float(a["fit_residual"]), 2),
        "fit_modes": str(int(a["fit_modes"])),
        "decades": number(float(a["data_decades"]), 3),
        "c_omega": number(float(a["C_OMEGA"]), 4),
        "err_7": err("7"), "err_lt": err("lt"), "err_kv": err("kv"),
        "g_kv": number(float(a["G_kv"]), 3), "eta_kv": number(float(a["eta_kv"]), 3),
        "tan_delta": span(float(ds["tan_delta"].min()), float(ds["tan_delta"].max())),
        "rungs": ", ".join(f"{lv} {c}" for lv, c in zip(levels, counts, strict=True)),
        "tolerance": number(float(a["tolerance"]), 2),
    }
    if "cal_err_lt" in ds:
        values["cal_n"] = str(ds.sizes["scene"])
        values["cal_lt"] = percent(float(ds["cal_err_lt"].max()), 2)
        values["cal_7"] = percent(float(ds["cal_err7"].max()), 2)
        values["cal_lt_median"] = percent(float(np.median(ds["cal_err_lt"])), 2)
        values["cal_7_median"] = percent(float(np.median(ds["cal_err7"])), 2)
    else:  # material.calibration: false (panel f left out)
        off = "not computed (material.calibration: false)"
        values.update({k: off for k in ("cal_n", "cal_lt", "cal_7", "cal_lt_median",
                                        "cal_7_median")})
    return substitutions(values)
