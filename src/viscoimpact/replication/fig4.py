"""Fig. 4 and Eq. (10): butyl rubber (BR) relaxation from beta(t_i), natural rubber (NR) from
Eq. (11), and steel balls on rubber (Southern & Thomas [11]).

``br_spectrum_dataset``: G_i(t_i), eta_i(t_i), H(t_i) of BR from beta = (T/t_i)^q two ways, the
closed form (10) (with the derived exponent (1-q)/q) and the numerical integration of the
printed differential relation before it, with G_i(inf) = C = 0.87 G_e; the printed-exponent
forms beside them; the log-log slope of H; the NR estimates eta_i = (eta_i/G_i) G_i and
H ~ eta_i/t_i.

``fig4_dataset``: (a) t_i against X = (M^2/(R U0))^{1/5}: the Hertz line for the BR minute
modulus and the viscoelastic curve of Eq. (14) with G_i(t_i); the X range of the balls and
speeds of the experiments; (b) K against t_i: BR K(beta(t_i)) from the universal curve (cheapest
model meeting a tolerance, recorded) and the NR lines: the universal curve at
beta = (eta_i/G_i)/t_i, with Eq. (11) beside it only where Eq. (11) is valid (within
fig2.validity_tolerance; the paper draws Eq. (11) down to K ~ 0.03, far outside it).

Which modulus is G_e: the shear "minute" modulus E/(2(1+nu)) of the printed tensile modulus E
(E/3 for incompressible rubber); see viscoimpact.spectrum.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy.optimize import brentq

from .. import materials as mt
from ..cf import cf_var as _v
from ..cf import cf_vars, flag_attrs
from ..model import SOLVER
from ..paper import PAPER
from ..scales import dynamic_head, hertz_duration, mass_speed_variable, sphere_mass
from ..spectrum import (
    beta_power_law,
    effective_viscosity,
    effective_viscosity_printed,
    fig4a_viscoelastic,
    linear_law_estimates,
    linear_law_restitution,
    modulus_by_quadrature,
    relaxation_modulus,
    relaxation_modulus_printed,
    spectrum,
    spectrum_chord_log_slope,
    spectrum_from_modulus,
    spectrum_local_log_slope,
    time_of_local_slope,
)
from ..universal import (
    MODELS,
    k_of_beta,
    k_to_tolerance,
    s_of_beta,
    tau_i_of_s,
    validity_edges,
)


def shear_modulus(E, nu) -> np.ndarray:
    """G = E/(2(1+nu)) of an isotropic solid (E/3 for nu = 1/2)."""
    return np.asarray(E, float) / (2.0 * (1.0 + np.asarray(nu, float)))


def br_parameters(data: dict, nu: float) -> dict[str, float]:
    """T, q of beta = (T/t_i)^q, the minute moduli E (tensile) and G_e (shear), C = 0.87 G_e."""
    E = float(mt.quantity(data, "materials.BR.tensile_modulus_minute"))
    Ge = float(shear_modulus(E, nu))
    return {"T": float(mt.quantity(data, "materials.BR.beta_T")),
            "q": float(mt.quantity(data, "materials.BR.beta_q")),
            "E": E, "G_e": Ge, "C": float(mt.quantity(data, "materials.BR.C_over_Ge")) * Ge}


def nr_dense_modulus(data: dict, nu: float) -> float:
    """Shear minute modulus of the NR of Fig. 4b, "with denser space network": the larger of
    the two printed tensile moduli (more crosslinker, stiffer network)."""
    return float(shear_modulus(np.max(mt.quantity(data, "materials.NR.tensile_modulus_minute")),
                               nu))


def _br_vars_on(dim: str, x: np.ndarray, p: dict) -> dict:
    """G_i, eta_i, H of BR on the durations ``x`` of ``dim``: closed form, quadrature of the
    differential relation (d ln beta/d ln t by finite differences), printed exponent."""
    T, q, C, Ge = p["T"], p["q"], p["C"], p["G_e"]

    def beta(y):
        return beta_power_law(y, T, q)

    G_c = relaxation_modulus(x, T, q, C)
    G_n = modulus_by_quadrature(x, beta, C)
    rows = {
        "beta": (beta(x), "beta = (T/t_i)^q, BR fit of Fig. 4b", "1"),
        "G_closed": (G_c, "G_i, Eq. (10) closed form with exponent (1-q)/q", "Pa"),
        "G_numeric": (G_n, "G_i by quadrature of d ln G_i/d ln t_i = -(1 + d ln beta/d ln "
                      "t_i) beta/(1+beta), G_i(inf) = C", "Pa"),
        "G_ratio": (G_c / Ge, "G_i/G_e (closed form)", "1"),
        "G_ratio_numeric": (G_n / Ge, "G_i/G_e (quadrature)", "1"),
        "G_ratio_printed": (relaxation_modulus_printed(x, T, q, C) / Ge, "G_i/G_e with the "
                            "exponent 1-q as printed in Eq. (10)", "1"),
        "eta_closed": (effective_viscosity(x, T, q, C), "eta_i, Eq. (10) closed form", "Pa s"),
        "eta_numeric": (beta(x) * G_n * x, "eta_i = beta G_i t_i with G_i by quadrature",
                        "Pa s"),
        "eta_printed": (effective_viscosity_printed(x, T, q, C), "eta_i with the printed "
                        "exponent 1-q", "Pa s"),
        "H_closed": (spectrum(x, T, q, C), "H(t_i), Eq. (10)", "Pa"),
        "H_numeric": (spectrum_from_modulus(x, G_n, beta), "H = -t_i dG_i/dt_i from the "
                      "quadrature G_i and the differential relation", "Pa"),
        "exponent_numeric": (np.log(G_n / C) / np.log1p(beta(x)), "ln(G_i/C)/ln(1 + beta) of "
                             "the quadrature G_i (closed form: (1-q)/q)", "1"),
        "H_local_slope": (-spectrum_local_log_slope(x, T, q),
                          "negative local slope -d ln H/d ln t_i", "1"),
    }
    return cf_vars({k + ("" if dim == "t" else "_at"): row for k, row in rows.items()}, dim)


def br_spectrum_dataset(data: dict, nu: float, t: np.ndarray, t_H_nr: float) -> xr.Dataset:
    """BR relaxation characteristics of Eq. (10) on the durations ``t`` and at the paper's
    evaluation times, closed form beside numerical integration; NR estimates at ``t_H_nr``."""
    p = br_parameters(data, nu)
    T, q, C, Ge = p["T"], p["q"], p["C"], p["G_e"]
    t = np.asarray(t, float)
    t_chk = np.asarray(data["materials"]["BR"]["G_over_Ge_reported"]["at"], float)
    chk = _br_vars_on("t_check", t_chk, p)
    H_chk = chk["H_numeric_at"][1]
    chord = float(-spectrum_chord_log_slope(t_chk[0], t_chk[-1], T, q))
    chord_num = float(-np.log(H_chk[-1] / H_chk[0]) / np.log(t_chk[-1] / t_chk[0]))
    lam = mt.quantity(data, "materials.NR.eta_over_G")
    G_nr = nr_dense_modulus(data, nu)
    eta_nr, H_nr = linear_law_estimates(lam, G_nr, t_H_nr)
    return xr.Dataset(
        {
            **_br_vars_on("t", t, p),
            **chk,
            "G_ratio_reported_at": _v("t_check", mt.quantity(data, "materials.BR."
                                                             "G_over_Ge_reported"),
                                      "G/G_e printed in the paper", "1"),
            "eta_reported_at": _v("t_check", mt.quantity(data, "materials.BR.eta_i_reported"),
                                  "eta_i printed in the paper", "Pa s"),
            "H_slope_reported": _v((), mt.quantity(data, "materials.BR.H_log_slope_reported"),
                                   "negative log-log slope of H printed in the paper", "1"),
            "T": _v((), T, "T of beta = (T/t_i)^q", "s"),
            "q": _v((), q, "q of beta = (T/t_i)^q", "1"),
            "E_minute": _v((), p["E"], "BR tensile minute modulus (printed)", "Pa"),
            "G_e": _v((), Ge, "BR shear minute modulus E/(2(1+nu))", "Pa"),
            "C": _v((), C, "integration constant of Eq. (10), C = 0.87 G_e", "Pa"),
            "exponent_closed": _v((), (1 - q) / q, "exponent (1-q)/q of Eq. (10) derived", "1"),
            "exponent_printed": _v((), 1 - q, "exponent 1-q of Eq. (10) as printed", "1"),
            "H_chord_slope": _v((), chord, "negative mean log-log slope of H over "
                                "[t_check[0], t_check[-1]] (closed form)", "1"),
            "H_chord_slope_numeric": _v((), chord_num, "as H_chord_slope, from H_numeric", "1"),
            "t_local_slope_chord": _v((), time_of_local_slope(chord, T, q),
                                      "t_i where the local slope of H equals the chord slope",
                                      "s"),
            "nr_eta_over_G": _v("nr_case", lam, "NR eta_i/G_i printed (range)", "s"),
            "nr_G": _v((), G_nr, "NR (denser network) shear minute modulus", "Pa"),
            "nr_eta": _v("nr_case", eta_nr, "NR eta_i = (eta_i/G_i) G_i", "Pa s"),
            "nr_H": _v("nr_case", H_nr, "NR H(t_i) ~ eta_i/t_i at nr_t_H", "Pa"),
            "nr_t_H": _v((), t_H_nr, "t_i of the NR estimate of H (config)", "s"),
        },
        coords={
            "t": ("t", t, {"long_name": "impact duration t_i", "units": "s"}),
            "t_check": ("t_check", t_chk, {"long_name": "durations at which the paper quotes "
                                           "G/G_e and eta_i", "units": "s"}),
        },
        attrs={
            "title": "Butyl rubber G_i, eta_i, H from beta(t_i) (Eq. 10); NR estimates (Eq. 11)",
            "paper": PAPER,
            "equations": "Eq. (10) with exponent (1-q)/q (printed 1-q); the differential "
                         "relation before Eq. (10); Eq. (11) for NR",
            "solver": "scipy.integrate.quad in ln t_i (epsrel 1e-13), chunks to G_i(inf) = C",
            "tolerance": "quadrature relative tolerance 1e-13; d ln beta/d ln t_i by central "
                         "differences (h = 1e-5)",
            "modulus_note": ("G_e is the shear minute modulus E/(2(1+nu)) of the printed "
                             "tensile minute modulus E = 1.4e6 Pa (E/3 at nu = 0.5); the Fig. 4a "
                             "legend G = 1.4e6 Pa is the tensile modulus"),
            "poisson_ratio": float(nu),
        },
    )


def _t_on_curve(X: float, T: float, q: float, C: float, nu: float) -> float:
    """t_i where the Eq. (14) curve of Fig. 4a passes through X (X(t) increases with t)."""
    def f(lt: float) -> float:
        return float(np.log(fig4a_viscoelastic(np.exp(lt), T, q, C, nu)[()])) - np.log(X)

    lo, hi = np.log(1e-6), np.log(1.0)
    return float(np.exp(brentq(f, lo, hi, xtol=1e-12, rtol=1e-14)))


def _balls(data: dict, rho_steel: float, n_x: int) -> dict:
    """The steel balls and speeds of Southern & Thomas: masses, the X range, the X grid."""
    st = "experiments.southern_thomas_1972"
    d_ball = mt.quantity(data, f"{st}.ball_diameters_fig4b")
    u_lo, u_hi = mt.quantity(data, f"{st}.speed_range")
    R_ball = d_ball / 2.0
    M_ball = sphere_mass(R_ball, rho_steel)
    X_lo = mass_speed_variable(M_ball, R_ball, u_hi)  # fastest impact, shortest
    X_hi = mass_speed_variable(M_ball, R_ball, u_lo)
    return dict(d=d_ball, d_4a=mt.quantity(data, f"{st}.ball_diameters_fig4a"), M=M_ball,
                u_lo=u_lo, u_hi=u_hi, X_lo=X_lo, X_hi=X_hi,
                X_grid=np.geomspace(X_lo.min() / 1.5, X_hi.max() * 1.5, n_x),
                t_exp=mt.quantity(data, f"{st}.duration_range"))


def _fig4a_vars(data: dict, p: dict, b: dict, t: np.ndarray, nu: float) -> dict:
    """Fig. 4a: t_i against X, the BR curve of Eq. (14) and the Hertz lines; the balls."""
    T, q, C, Ge = p["T"], p["q"], p["C"], p["G_e"]
    s = s_of_beta(beta_power_law(t, T, q))
    X_visco = fig4a_viscoelastic(t, T, q, C, nu)
    legend_G = float(mt.quantity(data, "materials.BR.fig4a_elastic_modulus_legend"))
    t_ends = np.array([_t_on_curve(float(b["X_lo"].min()), T, q, C, nu),
                       _t_on_curve(float(b["X_hi"].max()), T, q, C, nu)])
    X_units = "kg^(2/5) s^(1/5) m^(-2/5)"
    return {
        "G_i": _v("t", relaxation_modulus(t, T, q, C), "BR G_i(t_i), Eq. (10)", "Pa"),
        "s": _v("t", s, "similarity parameter s(beta(t_i))", "1"),
        "tau_i_1s": _v("t", tau_i_of_s(s), "tau_i(1, s)", "1"),
        "X_viscoelastic": _v("t", X_visco, "(M^2/(R U0))^(1/5) giving t_i on the BR curve, "
                             "Eq. (14) with G_i(t_i)", X_units),
        "hertz_ratio": _v("t", hertz_duration(Ge, X_visco, nu) / t,
                          "Hertz t_i (G_e) over the viscoelastic t_i at the same X", "1"),
        "t_hertz": _v("X", hertz_duration(Ge, b["X_grid"], nu),
                      "Hertz (elastic) t_i for the BR shear minute modulus G_e", "s"),
        "t_hertz_legend_as_shear": _v("X", hertz_duration(legend_G, b["X_grid"], nu),
                                      f"Hertz t_i if the legend's G = {legend_G:g} Pa "
                                      "were the shear modulus", "s"),
        "G_legend": _v((), legend_G, "modulus G printed in the legend of the paper's "
                       "Fig. 4a", "Pa"),
        "ball_diameter": _v("ball", b["d"], "steel ball diameter (Fig. 4b legend)", "m"),
        "ball_in_fig4a": _v("ball", np.isin(np.round(b["d"], 6), np.round(b["d_4a"], 6))
                            .astype(np.int8), "1 if the ball is in Fig. 4a", "1"),
        "ball_mass": _v("ball", b["M"], "ball mass", "kg"),
        "X_min": _v("ball", b["X_lo"], "X at the fastest speed of the experiments", X_units),
        "X_max": _v("ball", b["X_hi"], "X at the slowest speed of the experiments", X_units),
        "t_curve_at_X_range": _v("end", t_ends, "t_i on the BR curve at the smallest and "
                                 "largest X of the experiments", "s"),
    }


def _fig4b_vars(data: dict, p: dict, b: dict, t: np.ndarray, tol: float,
                validity_tolerance: float) -> dict:
    """Fig. 4b: K against t_i, BR from the universal curve, the NR lines, Eq. (11) where it
    is valid; the experiments' ranges."""
    beta = beta_power_law(t, p["T"], p["q"])
    kt = k_to_tolerance(beta, tol)
    lam = mt.quantity(data, "materials.NR.eta_over_G")
    beta_nr = lam[:, None] / t[None, :]
    kt_nr = k_to_tolerance(beta_nr, tol)
    b11 = float(validity_edges(validity_tolerance)[0])
    K_nr11 = np.where(beta_nr <= b11, linear_law_restitution(t[None, :], lam[:, None]), np.nan)
    K_ends = k_to_tolerance(beta_power_law(b["t_exp"], p["T"], p["q"]), tol)["K"]
    NT = ("nr_case", "t")
    return {
        "beta": _v("t", beta, "beta = (T/t_i)^q", "1"),
        "K_BR": _v("t", kt["K"], "BR K(beta(t_i)) from the universal curve", "1"),
        "model_BR": _v("t", kt["model"], "model that served K_BR (universal.k_to_tolerance)",
                       "1", **flag_attrs(MODELS)),
        "bound_BR": _v("t", kt["bound"], "relative error bound of K_BR", "1"),
        "beta_NR": _v(NT, beta_nr, "NR beta = (eta_i/G_i)/t_i", "1"),
        "K_NR": _v(NT, kt_nr["K"], "NR line: K(beta) from the universal curve at beta = "
                   "(eta_i/G_i)/t_i", "1"),
        "model_NR": _v(NT, kt_nr["model"], "model that served K_NR (universal.k_to_tolerance)",
                       "1", **flag_attrs(MODELS)),
        "bound_NR": _v(NT, kt_nr["bound"], "relative error bound of K_NR", "1"),
        "K_NR_eq11": _v(NT, K_nr11, "NR, Eq. (11): K = 1 - 11.136 (eta_i/G_i)/t_i, only where "
                        "within eq11_tolerance of the solver (beta <= eq11_beta_max), NaN "
                        "elsewhere", "1"),
        "eq11_beta_max": _v((), b11, "largest beta at which Eq. (11) is within "
                            "eq11_tolerance (universal.validity_edges)", "1"),
        "eq11_K_min": _v((), float(k_of_beta(b11)), "K of the universal curve at "
                         "eq11_beta_max: Eq. (11) is valid where K is above it", "1"),
        "eq11_tolerance": _v((), float(validity_tolerance), "validity tolerance of Eq. (11)"
                             " (config fig2.validity_tolerance)", "1"),
        "t_eq11_min": _v("nr_case", lam / b11, "shortest t_i at which Eq. (11) is valid for"
                         " the NR line", "s"),
        "nr_eta_over_G": _v("nr_case", lam, "NR eta_i/G_i (printed range)", "s"),
        "t_experiments": _v("end", b["t_exp"], "durations of the experiments (printed)", "s"),
        "speed_experiments": _v("end", np.array([b["u_lo"], b["u_hi"]]),
                                "impact speeds of the experiments (printed)", "m s-1"),
        "K_BR_at_t_experiments": _v("end", K_ends, "BR K at the ends of t_experiments", "1"),
    }


def _rubber_vars(data: dict, p: dict, b: dict, rho_steel: float, nu: float) -> dict:
    """The quasi-static condition: the dynamic head of the fastest ball on each rubber."""
    E_rub = np.concatenate([mt.quantity(data, "materials.NR.tensile_modulus_minute"),
                            [p["E"]]])
    G_rub = shear_modulus(E_rub, nu)
    return {
        "rubber_E": _v("rubber", E_rub, "tensile minute modulus", "Pa"),
        "rubber_G": _v("rubber", G_rub, "shear minute modulus E/(2(1+nu))", "Pa"),
        "rubber_dynamic_head": _v("rubber", dynamic_head(rho_steel, b["u_hi"], G_rub),
                                  "rho_steel U0max^2/(2 G) at the fastest speed", "1"),
        "rubber_dynamic_head_tensile": _v("rubber", dynamic_head(rho_steel, b["u_hi"], E_rub),
                                          "as rubber_dynamic_head with the tensile modulus",
                                          "1"),
        "G_e": _v((), p["G_e"], "BR shear minute modulus", "Pa"),
        "C": _v((), p["C"], f"C = {p['C'] / p['G_e']:g} G_e", "Pa"),
        "density_steel": _v((), rho_steel, "steel density (config)", "kg m-3"),
    }


def fig4_dataset(data: dict, nu: float, rho_steel: float, t: np.ndarray,
                 tol: float, n_x: int = 61, validity_tolerance: float = 0.1) -> xr.Dataset:
    """Fig. 4: (a) t_i against X = (M^2/(R U0))^{1/5}, (b) K against t_i (module docstring).

    The NR lines of (b) are the universal curve at beta = (eta_i/G_i)/t_i (cheapest model
    meeting ``tol``), and Eq. (11) beside them only where it is within
    ``validity_tolerance`` of the solver (beta <= the edge of
    :func:`viscoimpact.universal.validity_edges`, config fig2.validity_tolerance)."""
    p = br_parameters(data, nu)
    t = np.asarray(t, float)
    b = _balls(data, rho_steel, n_x)
    n_nr = mt.quantity(data, "materials.NR.eta_over_G").size
    return xr.Dataset(
        {**_fig4a_vars(data, p, b, t, nu), **_fig4b_vars(data, p, b, t, tol, validity_tolerance),
         **_rubber_vars(data, p, b, rho_steel, nu)},
        coords={
            "t": ("t", t, {"long_name": "impact duration t_i", "units": "s"}),
            "X": ("X", b["X_grid"], {"long_name": "(M^2/(R U0))^(1/5)",
                                     "units": "kg^(2/5) s^(1/5) m^(-2/5)"}),
            "ball": ("ball", np.arange(b["d"].size, dtype=np.int32),
                     {"long_name": "ball", "units": "1"}),
            "rubber": ("rubber", np.array(["NR (1 % dicumyl)", "NR (6 % dicumyl)", "BR"]),
                       {"long_name": "rubber", "units": ""}),
            "nr_case": ("nr_case", np.arange(n_nr, dtype=np.int32),
                        {"long_name": "end of the printed eta_i/G_i range", "units": "1"}),
            "end": ("end", np.arange(2, dtype=np.int32), {"long_name": "lower, upper end",
                                                          "units": "1"}),
        },
        attrs={
            "title": "Steel balls on rubber, Fig. 4: (a) t_i vs (M^2/(R U0))^(1/5), (b) K vs t_i",
            "paper": PAPER,
            "equations": "Eq. (10), Eq. (11) (NR), Eq. (14) (duration), Eqs. (8)-(9) via the "
                         "universal curve",
            "solver": SOLVER,
            "tolerance": (f"K_BR, K_NR: relative error <= {tol:g} (cheapest model meeting it: "
                          "universal.k_to_tolerance; model_*, bound_*); tau_i(1, s) and "
                          "s(beta) from the universal-curve interpolant (rel. err. <= 1e-11)"),
            "poisson_ratio": float(nu),
            "data_note": ("the experimental points of Southern & Thomas (1972) are not "
                          "available; only the ranges of balls, speeds and durations are"),
        },
    )
