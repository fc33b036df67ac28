"""The inversion's results as an xarray Dataset (spectrum.nc), beside the paper's BR law."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from scipy.stats import t as student_t

from .. import __version__, universal
from ..paper import PAPER
from ..spectrum import (
    beta_power_law,
    effective_viscosity,
    fig4a_viscoelastic,
    relaxation_modulus,
    spectrum,
)
from .invert import invert_impacts, paper_br_law
from .read import Impacts

EQUATIONS = (
    "universal curve K(beta) of Eqs. (8)-(9) inverted for beta_i; beta = (T/t_i)^q (Fig. 4b); "
    "Eq. (14) solved for G_i; eta_i = beta G_i t_i; Eq. (10) with the derived exponent (1-q)/q"
)


SOLVER_NOTE = (
    "K(s) and tau_i(1, s) from viscoimpact.universal (piecewise Chebyshev interpolant of "
    "viscoimpact.solve_impact, relative error <= 1e-11 on s in [1e-6, 1e6], the solver "
    "outside); s(K) by Brent's method in ln s to |d ln s| <= 1e-13"
)


def _v(dim: str, data, long_name: str, units: str, **extra) -> tuple:
    return (dim, np.asarray(data), {"long_name": long_name, "units": units, **extra})


def time_grid(t, n: int, pad: float = 1.5) -> np.ndarray:
    """Log-spaced grid over [min t / pad, max t * pad]."""
    t = np.asarray(t, float)
    return np.geomspace(t.min() / pad, t.max() * pad, int(n))


def spectrum_dataset(imp: Impacts, nu: float, n_grid: int = 200, paper: dict | None = None,
                     name: str | None = None) -> xr.Dataset:
    """The inversion of ``imp`` as a Dataset: per impact (dim ``impact``), the fitted law and the
    paper's BR law on a t_i grid (dim ``t_i``); fitted T, q, C with standard errors as attrs."""
    inv = invert_impacts(imp, nu)
    fit = inv.fit
    T, q, C = fit.T, fit.q, inv.C
    br = paper if paper is not None else paper_br_law()
    t = imp.contact_time_s
    tg = time_grid(t, n_grid)
    half = float(student_t.ppf(0.975, fit.dof)) * fit.ln_beta_stderr(tg)
    bfit_i = fit.beta(t)
    imp_vars = {
        "line": _v("impact", imp.line, "line of the impact in the input file", "1"),
        "ball_diameter": _v("impact", imp.ball_diameter_m, "ball diameter", "m"),
        "ball_density": _v("impact", imp.ball_density_kg_m3, "ball density", "kg m-3"),
        "ball_mass": _v("impact", imp.ball_mass_kg, "ball mass M", "kg"),
        "speed": _v("impact", imp.speed_m_s, "impact speed U0", "m s-1"),
        "contact_time": _v("impact", t, "measured contact time t_i", "s"),
        "K": _v("impact", imp.K, "measured restitution coefficient K (energy ratio)", "1",
                source_column=imp.restitution_source),
        "mass_speed": _v("impact", imp.mass_speed, "X = (M^2/(R U0))^(1/5), Eq. (14)",
                         "kg2/5 s1/5 m-2/5"),
        "synthetic": _v("impact", imp.synthetic.astype(np.int8),
                        "1 if the impact is generated, not measured", "1"),
        "s": _v("impact", inv.s, "similarity parameter s with K(1, s) = K", "1"),
        "tau_i_1s": _v("impact", inv.tau_i_1s, "dimensionless duration tau_i(1, s)", "1"),
        "beta": _v("impact", inv.beta, "beta_i = eta_i/(G_i t_i) from K via K(beta)", "1"),
        "in_fit": _v("impact", inv.in_fit.astype(np.int8),
                     "1 if the impact enters the fit of beta (K < 1)", "1"),
        "G_i": _v("impact", inv.G_i, "effective modulus G_i(t_i) from Eq. (14)", "Pa"),
        "eta_i": _v("impact", inv.eta_i, "effective viscosity eta_i = beta G_i t_i", "Pa s"),
        "beta_fit": _v("impact", bfit_i, "fitted beta = (T/t_i)^q at t_i", "1"),
        "G_fit": _v("impact", relaxation_modulus(t, T, q, C), "fitted G_i, Eq. (10)", "Pa"),
        "H_fit": _v("impact", spectrum(t, T, q, C), "fitted spectrum H(t_i), Eq. (10)", "Pa"),
        "K_fit": _v("impact", universal.k_of_beta(bfit_i), "K(beta) of the fitted beta", "1"),
    }
    grid_vars = {
        "beta_law": _v("t_i", fit.beta(tg), "fitted beta = (T/t_i)^q", "1"),
        "beta_law_lo": _v("t_i", fit.beta(tg) * np.exp(-half),
                          "95 % confidence band of the fitted beta, lower (covariance)", "1"),
        "beta_law_hi": _v("t_i", fit.beta(tg) * np.exp(half),
                          "95 % confidence band of the fitted beta, upper (covariance)", "1"),
        "G_law": _v("t_i", relaxation_modulus(tg, T, q, C), "fitted G_i(t_i), Eq. (10)", "Pa"),
        "eta_law": _v("t_i", effective_viscosity(tg, T, q, C), "fitted eta_i(t_i), Eq. (10)",
                      "Pa s"),
        "H_law": _v("t_i", spectrum(tg, T, q, C), "fitted spectrum H(t_i), Eq. (10)", "Pa"),
        "K_law": _v("t_i", universal.k_of_beta(fit.beta(tg)), "K(beta(t_i)) of the fit", "1"),
        "mass_speed_law": _v("t_i", fig4a_viscoelastic(tg, T, q, C, nu),
                             "X = (M^2/(R U0))^(1/5) giving t_i on the fitted law, Eq. (14)",
                             "kg2/5 s1/5 m-2/5"),
    }
    bT, bq, bC, bnu = br["T"], br["q"], br["C"], br["nu"]
    bb = beta_power_law(tg, bT, bq)
    paper_vars = {
        "beta_paper": _v("t_i", bb, "paper's BR beta = (T/t_i)^q, T = 1.517e-3 s, q = 0.362",
                         "1"),
        "G_paper": _v("t_i", relaxation_modulus(tg, bT, bq, bC), "paper's BR G_i, Eq. (10)",
                      "Pa", C_Pa=bC),
        "eta_paper": _v("t_i", effective_viscosity(tg, bT, bq, bC), "paper's BR eta_i, Eq. (10)",
                        "Pa s"),
        "H_paper": _v("t_i", spectrum(tg, bT, bq, bC), "paper's BR H(t_i), Eq. (10)", "Pa"),
        "K_paper": _v("t_i", universal.k_of_beta(bb), "paper's BR K(beta(t_i))", "1"),
        "mass_speed_paper": _v("t_i", fig4a_viscoelastic(tg, bT, bq, bC, bnu),
                               "X giving t_i on the paper's BR law, Eq. (14)",
                               "kg2/5 s1/5 m-2/5"),
    }
    synthetic = "all" if imp.synthetic.all() else ("some" if imp.synthetic.any() else "none")
    ds = xr.Dataset(
        {**imp_vars, **grid_vars, **paper_vars},
        coords={
            "impact": ("impact", np.arange(imp.n), {"long_name": "impact index", "units": "1"}),
            "t_i": ("t_i", tg, {"long_name": "contact time t_i (grid)", "units": "s"}),
        },
        attrs={
            "title": "Relaxation characteristics inverted from impact measurements",
            "measurement": name if name is not None else Path(imp.path).stem,
            "paper": PAPER,
            "equations": EQUATIONS,
            "solver": SOLVER_NOTE,
            "fit": (
                "ln beta_i = q ln T - q ln t_i by ordinary least squares over impacts with K < 1; "
                "standard errors from the covariance (residual variance, n - 2 dof), the delta "
                "method for T; ln C = mean(ln G_i - ((1-q)/q) ln(1 + (T/t_i)^q)) over the same "
                "impacts, its error linearised: scatter of the mean, (a, b) covariance and their "
                "cross term (viscoimpact.measurements.fit_constant)"
            ),
            "T_s": fit.T, "T_s_stderr": fit.T_stderr,
            "q": fit.q, "q_stderr": fit.q_stderr,
            "C_Pa": inv.C, "C_Pa_stderr": inv.C_stderr,
            "cov_lnT_q": fit.cov.ravel(),
            "residual_sd_ln_beta": fit.residual_sd,
            "n_impacts": imp.n, "n_fit": int(inv.in_fit.sum()), "dof": fit.dof,
            "poisson_ratio": float(nu),
            "source_file": str(imp.path),
            "synthetic": synthetic,
            "paper_T_s": bT, "paper_q": bq, "paper_C_Pa": bC, "paper_poisson_ratio": bnu,
            "paper_G_e_Pa": float(br.get("G_e", np.nan)),
            "package_version": __version__,
        },
    )
    return ds
