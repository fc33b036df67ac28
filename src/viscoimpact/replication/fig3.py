"""Fig. 3: specific dissipated energy E_d(U0) of PMMA and PS, Eq. (13) and the full solver.

``fig3_dataset`` gathers, from the materials data and an E_d table (Okuda & Choi [10]):

* the solver's small-s slope c1 and from it the coefficients 3.460, 11.136 (Eq. 11) and 1.444
  (Eq. 13), beside their closed forms, and tau_i(1, 0);
* per material, power-law fits E_d = c U0^2.2 (fixed exponent of Eq. 13) and c U0^n (free),
  with standard errors;
* per sphere (material and diameter), eta_i by inverting Eq. (13) with the static shear modulus
  (the paper's route: law III for PMMA, the fixed-exponent fit otherwise), and eta_i such that
  the full solver reproduces each E_d point;
* on a U0 grid, the paper's laws I, II, III, the fitted lines, Eq. (13) and the full-solver
  prediction E_d = (1 - K) U0^2/2 at the same eta_i, with the model that served each point
  (:func:`viscoimpact.universal.k_to_tolerance`) and its error bound.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import materials as mt
from ..cf import cf_var as _v
from ..cf import flag_attrs
from ..energy import (
    dissipated_energy_low_viscosity,
    dissipated_energy_to_tolerance,
    eq11_coefficient,
    eq11_coefficient_closed_form,
    eq13_coefficient,
    fit_power_law,
    small_s_slope,
    small_s_slope_closed_form,
    viscosity_from_coefficient,
    viscosity_full_solver,
)
from ..model import SOLVER, solve_impact
from ..paper import PAPER
from ..scales import (
    HERTZ_TAU_I,
    dynamic_head,
    eq14_duration,
    hertz_duration,
    impact,
    mass_speed_variable,
    similarity_parameter,
    sphere_mass,
)
from ..universal import MODELS, tau_i_of_s

#: the exponent of U0 in Eq. (13)
EQ13_EXPONENT = 2.2
MATERIALS = ("PMMA", "PS")


def _samples(data: dict, table: mt.EdTable) -> list[tuple[str, float]]:
    out = []
    for mat in MATERIALS:
        for dm in np.atleast_1d(data["materials"][mat]["sphere_diameter"]["value"]):
            if table.select(mat, float(dm)).speed_m_s.size < 2:
                raise ValueError(f"E_d table: fewer than 2 rows for {mat} {float(dm):g} mm")
            out.append((mat, float(dm)))
    return out


def t_i_speed_exponent(G: float, rho: float, R: float, nu: float,
                       U0: tuple[float, float] = (35.0, 200.0)) -> float:
    """d ln t_i / d ln U0 of an elastic sphere from the dimensional solve (scales.impact with
    the paper's scales t0 = omega R/U0, omega ~ (rho U0^2/G0)^{2/5}); -1/5 if t_i ~ U0^{-1/5}."""
    t = [float(impact(G, 0.0, R, u, nu, rho=rho, G0=3.0 * G).t_i) for u in U0]
    return float(np.log(t[1] / t[0]) / np.log(U0[1] / U0[0]))


def _sample_parameters(data: dict, table: mt.EdTable, nu: float, samples, coeff: float) -> dict:
    """Fits per material, and per sphere the moduli, density, radius and eta_i of Eq. (13)."""
    # fits per material (PS pooled over its sphere diameters)
    fits = {}
    for mat in MATERIALS:
        rows = table.select(mat)
        fits[mat] = (fit_power_law(rows.speed_m_s, rows.Ed_J_kg),
                     fit_power_law(rows.speed_m_s, rows.Ed_J_kg, exponent=EQ13_EXPONENT))
    published = {m: mt.quantity(data, f"materials.{m}.Ed_fit_okuda_choi") for m in MATERIALS}
    law3 = mt.quantity(data, "materials.PMMA.Ed_fit_law_III")

    # per sphere: moduli, eta_i from Eq. (13)
    G = np.array([mt.quantity(data, f"materials.{m}.shear_modulus_static") for m, _ in samples])
    rho = np.array([mt.quantity(data, f"materials.{m}.density") for m, _ in samples])
    R = np.array([d / 2e3 for _, d in samples])
    c_fit = np.array([fits[m][1].c for m, _ in samples])
    c_fit_se = np.array([fits[m][1].c_stderr for m, _ in samples])
    eta_fit = viscosity_from_coefficient(c_fit, rho, G, nu, R, coeff)
    eta_law3 = np.array([float(viscosity_from_coefficient(law3["c"], rho[k], G[k], nu, R[k],
                                                          coeff)) if m == "PMMA" else np.nan
                         for k, (m, _) in enumerate(samples)])
    # the paper's route: PMMA by law III ("fully described by E_d = 0.0831 U0^2.2"), PS by (13)
    use_law3 = np.isfinite(eta_law3)
    eta = np.where(use_law3, eta_law3, eta_fit)
    route = np.array(["law III" if u else "fixed-exponent fit" for u in use_law3])

    return dict(fits=fits, published=published, law3=law3, G=G, rho=rho, R=R, c_fit=c_fit,
                c_fit_se=c_fit_se, eta_fit=eta_fit, eta_law3=eta_law3, eta=eta, route=route)


#: the similarity parameters s = g2/g1^(3/5) at which the full-solver line of Fig. 3 can be
#: computed (viscoimpact.universal.s_of_beta_exact inverts beta over s in [1e-9, 1e9])
S_LINE_RANGE = (1e-9, 1e9)


def min_speed(data: dict, table: mt.EdTable, nu: float) -> float:
    """The smallest impact speed U0 (m/s) at which every sphere's s is >= S_LINE_RANGE[0]: the
    lower bound of config key fig3.u0_min that fig3_dataset can serve (s is proportional to
    U0^(1/5), the scales after Eq. 9).  There is no upper bound of its own: s grows only as
    U0^(1/5), and at large s Eq. (12) serves the line."""
    samples = _samples(data, table)
    coeff = eq13_coefficient(small_s_slope_closed_form())
    p = _sample_parameters(data, table, nu, samples, coeff)
    s1 = np.asarray(similarity_parameter(p["G"], p["eta"], p["R"], 1.0, nu, rho=p["rho"]), float)
    return float(np.max((S_LINE_RANGE[0] / s1) ** 5))


def _points(table: mt.EdTable, samples, p: dict, nu: float) -> dict:
    """The E_d points of the materials: their sphere, K, the full solver's eta_i and the
    Eq. (14) and Hertz durations."""
    mat_p = table.material
    keep = np.isin(mat_p, MATERIALS)
    idx = np.array([next(k for k, (m, d) in enumerate(samples)
                         if m == mat_p[i] and np.isclose(d, table.diameter_mm[i]))
                    for i in np.flatnonzero(keep)])
    G, rho, R = p["G"][idx], p["rho"][idx], p["R"][idx]
    U_p, E_p = table.speed_m_s[keep], table.Ed_J_kg[keep]
    eta_full = viscosity_full_solver(E_p, U_p, rho, G, nu, R)
    X_p = mass_speed_variable(sphere_mass(R, rho), R, U_p)
    s_p = similarity_parameter(G, p["eta"][idx], R, U_p, nu, rho=rho)
    return dict(keep=keep, idx=idx, U=U_p, Ed=E_p, K=1.0 - 2.0 * E_p / U_p**2,
                eta_full=eta_full, t_i=eq14_duration(tau_i_of_s(s_p), G, X_p, nu),
                t_hertz=hertz_duration(G, X_p, nu),
                geo=[np.exp(np.mean(np.log(eta_full[idx == k]))) for k in range(len(samples))])


#: the per-material fit variables: name, fit (0 free, 1 fixed exponent), field, long_name, units
_FIT_VARS = (
    ("fit_free_c", 0, "c", "c of the free fit E_d = c U0^n", "J kg-1 (m/s)^-n"),
    ("fit_free_c_stderr", 0, "c_stderr", "standard error of fit_free_c", "J kg-1 (m/s)^-n"),
    ("fit_free_n", 0, "n", "exponent n of the free fit E_d = c U0^n", "1"),
    ("fit_free_n_stderr", 0, "n_stderr", "standard error of fit_free_n", "1"),
    ("fit_free_rms", 0, "rms_log_residual", "rms residual of ln E_d, free fit", "1"),
    ("fit_fixed_c", 1, "c", "c of the fit E_d = c U0^2.2 (exponent of Eq. 13)",
     "J kg-1 (m/s)^-2.2"),
    ("fit_fixed_c_stderr", 1, "c_stderr", "standard error of fit_fixed_c", "J kg-1 (m/s)^-2.2"),
    ("fit_fixed_rms", 1, "rms_log_residual", "rms residual of ln E_d, fixed-exponent fit", "1"),
)


def _constant_vars(c1: float, p: dict, nu: float) -> dict:
    """The solver's constants beside their closed forms, the fits per material, law III."""
    fits, published, law3, Mt = p["fits"], p["published"], p["law3"], "material"
    return {
        "c1": _v((), c1, "small-s slope of 1 - K = c1 g2/g1^(3/5), from the solver "
                 "(Richardson extrapolation of (1 - K)/s)", "1",
                 closed_form=small_s_slope_closed_form(),
                 closed_form_expression="3 (4/5)^(2/5) B(3/2, 3/5)"),
        "coeff_eq13": _v((), eq13_coefficient(c1), "coefficient of Eq. (13), (c1/2)(2/pi)^(2/5)",
                         "1", closed_form=eq13_coefficient(small_s_slope_closed_form())),
        "slope_eq11": _v((), eq11_coefficient(c1), "slope of Eq. (11), c1 tau_i(1, 0) "
                         "from the solver", "1", closed_form=eq11_coefficient_closed_form(),
                         closed_form_expression="(120 pi/11) tan(pi/10)"),
        "tau_i_elastic": _v((), float(solve_impact(1.0, 0.0).tau_i), "Hertz impact duration "
                            "tau_i(1, 0) from the solver", "1", closed_form=HERTZ_TAU_I,
                            closed_form_expression="(4/5)^(3/5) B(2/5, 1/2)"),
        "t_i_U0_exponent": _v((), t_i_speed_exponent(p["G"][0], p["rho"][0], p["R"][0], nu),
                              "d ln t_i / d ln U0 of an elastic sphere (first sample) from "
                              "the dimensional scales after Eq. (9)", "1"),
        **{name: _v(Mt, [getattr(fits[m][i], key) for m in MATERIALS], ln, un)
           for name, i, key, ln, un in _FIT_VARS},
        "published_c": _v(Mt, [published[m]["c"] for m in MATERIALS],
                          "c of the published fit of [10] (law I PMMA, law II PS)",
                          "J kg-1 (m/s)^-n"),
        "published_n": _v(Mt, [published[m]["n"] for m in MATERIALS],
                          "n of the published fit of [10]", "1"),
        "law_III_c": _v((), law3["c"], "c of line III, E_d = c U0^2.2 (PMMA)",
                        "J kg-1 (m/s)^-2.2"),
    }


def _sample_vars(data: dict, samples, p: dict, pt: dict) -> dict:
    """Per sphere: the moduli, density, radius and the eta_i of each route."""
    S = "sample"
    return {
        "shear_modulus": _v(S, p["G"], "static shear modulus", "Pa"),
        "density": _v(S, p["rho"], "density", "kg m-3"),
        "radius": _v(S, p["R"], "sphere radius R = d/2", "m"),
        "eta_i": _v(S, p["eta"], "eta_i by inverting Eq. (13), the paper's route "
                    "(see eta_i_route)", "Pa s"),
        "eta_i_route": _v(S, p["route"], "E_d coefficient used for eta_i", ""),
        "eta_i_fit": _v(S, p["eta_fit"], "eta_i by Eq. (13) from the fixed-exponent fit",
                        "Pa s"),
        "eta_i_fit_stderr": _v(S, p["eta_fit"] * p["c_fit_se"] / p["c_fit"],
                               "standard error of eta_i_fit (from fit_fixed_c_stderr)",
                               "Pa s"),
        "eta_i_law_III": _v(S, p["eta_law3"], "eta_i by Eq. (13) from law III (PMMA only)",
                            "Pa s"),
        "eta_i_full_solver": _v(S, pt["geo"], "geometric mean over the points of the eta_i "
                                "with which the full solver reproduces each E_d", "Pa s"),
        "eta_i_reported": _v(S, [mt.quantity(data, f"materials.{m}.eta_i_reported")
                                 for m, _ in samples], "eta_i printed in the paper", "Pa s"),
    }


def _point_vars(table: mt.EdTable, p: dict, pt: dict) -> dict:
    """The E_d points (Okuda & Choi's table) and what the models make of them."""
    P, idx = "point", pt["idx"]
    return {
        "point_sample": _v(P, idx.astype(np.int32), "index of the sphere (sample)", "1"),
        "point_U0": _v(P, pt["U"], "impact speed of the E_d point", "m s-1"),
        "point_Ed": _v(P, pt["Ed"], "specific dissipated energy (table)", "J kg-1"),
        "point_reconstructed": _v(P, table.reconstructed[pt["keep"]].astype(np.int8),
                                  "1 if the point is sampled from a published fit, not "
                                  "measured", "1"),
        "point_K": _v(P, pt["K"], "restitution coefficient 1 - 2 E_d/U0^2", "1"),
        "point_eta_full": _v(P, pt["eta_full"], "eta_i with which the full solver gives E_d",
                             "Pa s"),
        "point_t_i": _v(P, pt["t_i"], "impact duration by Eq. (14) at eta_i", "s"),
        "point_t_i_hertz": _v(P, pt["t_hertz"], "elastic (Hertz) impact duration", "s"),
        "point_H": _v(P, p["eta"][idx] / pt["t_i"], "H(t_i) ~ eta_i/t_i", "Pa"),
        "point_dynamic_head": _v(P, dynamic_head(p["rho"][idx], pt["U"], p["G"][idx]),
                                 "rho U0^2/(2G)", "1"),
    }


def _line_vars(p: dict, u0: np.ndarray, full: dict, e13: np.ndarray) -> dict:
    """The lines of Fig. 3 on the U0 grid: the published and fitted laws, Eq. (13) and the
    full solver with the model that served it."""
    fits, published, law3 = p["fits"], p["published"], p["law3"]
    SU, Mt, U = ("sample", "U0"), "material", "U0"
    return {
        "Ed_published": _v((Mt, U), [published[m]["c"] * u0 ** published[m]["n"]
                                     for m in MATERIALS],
                           "published fit of [10]: law I (PMMA), law II (PS)", "J kg-1"),
        "Ed_law_III": _v(U, law3["c"] * u0 ** law3["n"], "line III, E_d = 0.0831 U0^2.2",
                         "J kg-1"),
        "Ed_fit_free": _v((Mt, U), [fits[m][0].c * u0 ** fits[m][0].n for m in MATERIALS],
                          "free power-law fit c U0^n", "J kg-1"),
        "Ed_fit_fixed": _v((Mt, U), [fits[m][1].c * u0**EQ13_EXPONENT for m in MATERIALS],
                           "fixed-exponent fit c U0^2.2", "J kg-1"),
        "Ed_eq13": _v(SU, e13, "Eq. (13) at eta_i (low-viscosity law)", "J kg-1"),
        "Ed_full": _v(SU, full["Ed"], "full-solver prediction (1 - K) U0^2/2 at eta_i",
                      "J kg-1"),
        "K_full": _v(SU, full["K"], "K of the full-solver prediction", "1"),
        "s_full": _v(SU, full["s"], "similarity parameter g2/g1^(3/5)", "1"),
        "beta_full": _v(SU, full["beta"], "beta = eta_i/(G_i t_i)", "1"),
        "model_full": _v(SU, full["model"], "model that served K (universal.k_to_tolerance)",
                         "1", **flag_attrs(MODELS)),
        "bound_K_full": _v(SU, full["bound_K"], "relative error bound of K_full", "1"),
        "bound_Ed_full": _v(SU, full["bound_Ed"], "relative error bound of Ed_full", "1"),
        "eq13_rel_error": _v(SU, e13 / full["Ed"] - 1.0,
                             "relative error of Eq. (13) against the full solver", "1"),
        "dynamic_head": _v(SU, dynamic_head(p["rho"][:, None], u0[None, :], p["G"][:, None]),
                           "rho U0^2/(2G) (quasi-static theory needs << 1)", "1"),
    }


def fig3_dataset(data: dict, table: mt.EdTable, nu: float, u0: np.ndarray,
                 tol: float) -> xr.Dataset:
    """Everything drawn in Fig. 3 and the numbers derived from it (see the module docstring).

    ``nu``: Poisson ratio of the glassy polymers; ``u0``: speeds (m/s) of the lines; ``tol``:
    relative error allowed in E_d of the full-solver line.
    """
    u0 = np.asarray(u0, float)
    c1 = small_s_slope()
    samples = _samples(data, table)
    p = _sample_parameters(data, table, nu, samples, eq13_coefficient(c1))
    pt = _points(table, samples, p, nu)
    eta, rho, G, R = (p[k][:, None] for k in ("eta", "rho", "G", "R"))
    full = dissipated_energy_to_tolerance(eta, u0[None, :], rho, G, nu, R, tol)
    e13 = dissipated_energy_low_viscosity(eta, u0[None, :], rho, G, nu, R, eq13_coefficient(c1))
    S, P = "sample", "point"
    return xr.Dataset(
        {**_constant_vars(c1, p, nu), **_sample_vars(data, samples, p, pt),
         **_point_vars(table, p, pt), **_line_vars(p, u0, full, e13)},
        coords={
            "U0": ("U0", u0, {"long_name": "impact speed", "units": "m s-1"}),
            "sample": (S, np.arange(len(samples), dtype=np.int32),
                       {"long_name": "sphere", "units": "1"}),
            "sample_material": (S, np.array([m for m, _ in samples]),
                                {"long_name": "material of the sphere", "units": ""}),
            "sample_diameter": (S, np.array([d for _, d in samples]),
                                {"long_name": "sphere diameter", "units": "mm"}),
            "material": ("material", np.array(MATERIALS),
                         {"long_name": "material", "units": ""}),
            "point": (P, np.arange(pt["U"].size, dtype=np.int32),
                      {"long_name": "E_d table row", "units": "1"}),
        },
        attrs={
            "title": "Specific dissipated energy E_d(U0) of PMMA and PS, Fig. 3",
            "paper": PAPER,
            "equations": "Eqs. (8)-(9) (solver); Eq. (11); Eq. (13) low-viscosity law; "
                         "Eq. (14) duration",
            "solver": SOLVER,
            "tolerance": (f"full-solver line: relative error in E_d <= {tol:g}, i.e. in K <= "
                          f"{full['tol_K']:.3g} (cheapest model meeting it: "
                          "universal.k_to_tolerance; model_full, bound_K_full, bound_Ed_full)"),
            "poisson_ratio": float(nu),
            "data_note": ("E_d points with point_reconstructed = 1 are sampled from the "
                          "published fits of Okuda & Choi (1979); their measurements are not "
                          "available, so fit standard errors reflect only 6-digit rounding"),
        },
    )
