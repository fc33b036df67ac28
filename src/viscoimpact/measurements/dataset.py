"""The inversion's results as an xarray Dataset (spectrum.nc), beside the paper's BR law."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.stats import t as student_t

from .. import __version__, universal
from ..cf import cf_var as _v
from ..fit_full import FIT_RTOL
from ..ladder import Eq10Law
from ..paper import PAPER
from ..spectrum import (
    beta_power_law,
    effective_viscosity,
    fig4a_viscoelastic,
    relaxation_modulus,
    spectrum,
)
from .fit import FitResult
from .full import (
    DEFAULT_MODEL,
    DEFAULT_TOLERANCE,
    DIFF_STEP,
    approx7_warning,
    check_model,
    fit_full,
    served_model,
)
from .identify import approx7_scenes
from .invert import Inversion, invert_impacts, paper_br_law
from .read import Impacts, MeasurementsWarning

EQUATIONS = (
    "universal curve K(beta) of Eqs. (8)-(9) inverted for beta_i; beta = (T/t_i)^q (Fig. 4b); "
    "Eq. (14) solved for G_i; eta_i = beta G_i t_i; Eq. (10) with the derived exponent (1-q)/q"
)


EQUATIONS_FULL = (
    "full hereditary model, Eqs. (1)-(6), with the spectrum of Eq. (10) (derived exponent "
    "(1-q)/q, Newtonian part C T kept) as a Prony series; Eq. (14) for G_i, eta_i = beta G_i t_i "
    "of each impact read through (7) and the universal curve K(beta) of Eqs. (8)-(9)"
)


SOLVER_FULL_NOTE = (
    "viscoimpact.solve_hereditary_fast_batch (compiled, one thread) at local rtol {rtol:g} on "
    "the Prony series of Eq. (10), 3 modes per decade over [1e-8 min t, 1e8 max t] s "
    "(viscoimpact.fit_full.eq10_full_model); scipy least_squares (trf), finite-difference "
    "Jacobian with relative step {step:g}"
)


SOLVER_NOTE = (
    "K(s) and tau_i(1, s) from viscoimpact.universal (piecewise Chebyshev interpolant of "
    "viscoimpact.solve_impact, relative error <= 1e-11 on s in [1e-6, 1e6], the solver "
    "outside); s(K) by bracketed Newton in ln s on ln(-ln K) (viscoimpact.universal.s_of_k)"
)


FIT_FULL_NOTE = (
    "least squares in ln K and ln t_i of the impacts with K < 1 through the full model "
    "(parameters q, ln T, ln C, started from the (7) fit), equal weights; covariance "
    "s^2 (J'J)^-1, s^2 = RSS/(n - 3); T, C errors by the delta method "
    "(viscoimpact.measurements.full.fit_full)"
)


def time_grid(t, n: int, pad: float = 1.5) -> np.ndarray:
    """Log-spaced grid over [min t / pad, max t * pad]."""
    t = np.asarray(t, float)
    return np.geomspace(t.min() / pad, t.max() * pad, int(n))


@dataclass(frozen=True)
class SpectrumFit:
    """The inversion of impacts with contact times (:func:`spectrum_fit`): the paper's (7)
    inversion ``inv``, the law served (``T`` s, ``q``, ``C`` Pa, standard errors, ``dof``,
    covariance of (ln T, q)), the per-impact bounds of (7)'s error and the model choice, and
    the full model's fit ``full`` where it served (else None)."""

    inv: Inversion
    T: float
    q: float
    C: float
    T_stderr: float
    q_stderr: float
    C_stderr: float
    dof: int
    cov_lnT_q: np.ndarray
    bounds: np.ndarray
    bound: float
    model: str
    tolerance: float
    served: str
    warning: str
    full: FitResult | None

    def ln_beta_stderr(self, t) -> np.ndarray:
        """Standard error of the served law's ln beta at t (s)."""
        if self.full is None:
            return self.inv.fit.ln_beta_stderr(t)
        c = self.full.cov  # order q, ln T, ln C; ln beta = q (ln T - ln t)
        g0 = math.log(self.T) - np.log(np.asarray(t, float))
        return np.sqrt(np.maximum(g0 * g0 * c[0, 0] + 2 * self.q * g0 * c[0, 1]
                                  + self.q * self.q * c[1, 1], 0.0))


def spectrum_fit(imp: Impacts, nu: float, model: str = DEFAULT_MODEL,
                 tolerance: float = DEFAULT_TOLERANCE) -> SpectrumFit:
    """T, q, C of Eq. (10) from impacts with contact times: the paper's inversion through (7)
    (:func:`.invert.invert_impacts`), then, for ``model`` ``full`` or ``auto`` where the
    ladder's bound of the error of (7) at an impact of the (7)-fitted material exceeds
    ``tolerance``, the full model's fit started from it (:func:`.full.fit_full`).  Warns
    (:class:`MeasurementsWarning`) where (7) serves beyond the tolerance."""
    model, tolerance = check_model(model, tolerance)
    inv = invert_impacts(imp, nu)
    fit = inv.fit
    bounds = approx7_scenes(Eq10Law(fit.T, fit.q, inv.C), imp, nu)
    bound = float(bounds[inv.in_fit].max())
    served = served_model(model, bound, tolerance)
    warn = approx7_warning(bound, tolerance, served)
    if warn:
        warnings.warn(f"{imp.path}: {warn}", MeasurementsWarning, stacklevel=3)
    if served != "full":
        return SpectrumFit(inv, fit.T, fit.q, inv.C, fit.T_stderr, fit.q_stderr, inv.C_stderr,
                           fit.dof, fit.cov, bounds, bound, model, tolerance, served, warn,
                           None)
    ff = fit_full(imp, nu, ("q", "ln_T", "ln_C"), [fit.q, math.log(fit.T), math.log(inv.C)],
                  use=inv.in_fit)
    T, q, C = math.exp(ff.theta["ln_T"]), ff.theta["q"], math.exp(ff.theta["ln_C"])
    c = ff.cov  # order q, ln T, ln C
    return SpectrumFit(inv, T, q, C, T * math.sqrt(c[1, 1]), math.sqrt(c[0, 0]),
                       C * math.sqrt(c[2, 2]), ff.dof,
                       np.array([[c[1, 1], c[1, 0]], [c[0, 1], c[0, 0]]]), bounds, bound,
                       model, tolerance, served, warn, ff)


def _full_parts(ff: FitResult) -> tuple[dict, dict, dict]:
    """Variables, attributes and coordinate of a full-model fit in spectrum.nc."""
    par = _v("parameter", list(ff.params), "fitted parameter (natural log of T s, C Pa)", "1")
    IP = ("impact", "parameter")
    variables = {
        "K_full": _v("impact", ff.K, "K of the full model at the fitted law", "1"),
        "t_full": _v("impact", ff.t_i, "t_i of the full model at the fitted law", "s"),
        "jac_lnK": _v(IP, ff.jac_lnK, "Jacobian of ln K (full model) in the parameters at the "
                      "fit (0: impact not fitted)", "1"),
        "jac_lnt": _v(IP, ff.jac_lnt, "Jacobian of ln t_i (full model) in the parameters at "
                      "the fit (0: impact not fitted)", "1"),
        "res_lnK": _v("impact", ff.res_lnK, "residual ln K_model - ln K (0: not fitted)", "1"),
        "res_lnt": _v("impact", ff.res_lnt, "residual ln t_model - ln t_i (0: not fitted)",
                      "1"),
    }
    attrs = {
        "cov_q_lnT_lnC": ff.cov.ravel(), "full_parameters": ", ".join(ff.params),
        "full_x": ff.x, "residual_sd_full": ff.residual_sd, "full_nfev": ff.nfev,
        "full_njev": ff.njev, "full_seconds": ff.seconds,
        "full_jacobian_condition": ff.condition,
    }
    return variables, attrs, {"parameter": par}


def spectrum_dataset(imp: Impacts, nu: float, n_grid: int = 200, paper: dict | None = None,
                     name: str | None = None, model: str = DEFAULT_MODEL,
                     tolerance: float = DEFAULT_TOLERANCE) -> xr.Dataset:
    """The inversion of ``imp`` (:func:`spectrum_fit`) as a Dataset: per impact (dim
    ``impact``), the fitted law and the paper's BR law on a t_i grid (dim ``t_i``); fitted T,
    q, C with standard errors as attrs.

    ``model`` (:mod:`.full`): ``approx7`` fits through (7) and the universal curve, ``full``
    through the full hereditary model (Eqs. 1-6), ``auto`` through the full model where the
    ladder's bound of the error of (7) at an impact of the (7)-fitted material exceeds
    ``tolerance``.  Attributes ``model``, ``model_served``, ``model_tolerance``,
    ``approx7_error_bound`` (the largest over the impacts) and ``approx7_warning`` (non-empty
    when (7) serves beyond the tolerance; also a :class:`MeasurementsWarning`)."""
    sf = spectrum_fit(imp, nu, model, tolerance)
    return _package(imp, sf, nu, n_grid, paper if paper is not None else paper_br_law(), name)


def _paper_vars(tg: np.ndarray, br: dict) -> dict:
    """The paper's BR law on the t_i grid ``tg``."""
    bT, bq, bC, bnu = br["T"], br["q"], br["C"], br["nu"]
    bb = beta_power_law(tg, bT, bq)
    return {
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


def _attrs(imp: Impacts, sf: SpectrumFit, nu: float, br: dict, name: str | None) -> dict:
    """The global attributes of spectrum.nc."""
    inv, fit, served = sf.inv, sf.inv.fit, sf.served
    bound, warn = sf.bound, sf.warning
    full_attrs = _full_parts(sf.full)[1] if sf.full is not None else {}
    synthetic = "all" if imp.synthetic.all() else ("some" if imp.synthetic.any() else "none")
    bT, bq, bC, bnu = br["T"], br["q"], br["C"], br["nu"]
    T, q, C = sf.T, sf.q, sf.C
    return {
        "title": "Relaxation characteristics inverted from impact measurements",
        "measurement": name if name is not None else Path(imp.path).stem,
        "paper": PAPER,
        "equations": EQUATIONS_FULL if served == "full" else EQUATIONS,
        "solver": (SOLVER_FULL_NOTE.format(rtol=FIT_RTOL, step=DIFF_STEP) + "; the (7) start: "
                   + SOLVER_NOTE) if served == "full" else SOLVER_NOTE,
        "fit": FIT_FULL_NOTE if served == "full" else (
            "ln beta_i = q ln T - q ln t_i by ordinary least squares over impacts with K < 1; "
            "standard errors from the covariance (residual variance, n - 2 dof), the delta "
            "method for T; ln C = mean(ln G_i - ((1-q)/q) ln(1 + (T/t_i)^q)) over the same "
            "impacts, its error linearised: scatter of the mean, (a, b) covariance and their "
            "cross term (viscoimpact.measurements.fit_constant)"
        ),
        "T_s": T, "T_s_stderr": sf.T_stderr,
        "q": q, "q_stderr": sf.q_stderr,
        "C_Pa": C, "C_Pa_stderr": sf.C_stderr,
        "cov_lnT_q": np.asarray(sf.cov_lnT_q).ravel(),
        "residual_sd_ln_beta": fit.residual_sd,
        "n_impacts": imp.n, "n_fit": int(inv.in_fit.sum()), "dof": sf.dof,
        "model": sf.model, "model_served": served, "model_tolerance": sf.tolerance,
        "approx7_error_bound": bound, "approx7_warning": warn or "none",
        "approx7_T_s": fit.T, "approx7_T_s_stderr": fit.T_stderr,
        "approx7_q": fit.q, "approx7_q_stderr": fit.q_stderr,
        "approx7_C_Pa": inv.C, "approx7_C_Pa_stderr": inv.C_stderr,
        **full_attrs,
        "poisson_ratio": float(nu),
        "source_file": str(imp.path),
        "synthetic": synthetic,
        "paper_T_s": bT, "paper_q": bq, "paper_C_Pa": bC, "paper_poisson_ratio": bnu,
        "paper_G_e_Pa": float(br.get("G_e", np.nan)),
        "package_version": __version__,

    }


def _package(imp: Impacts, sf: SpectrumFit, nu: float, n_grid: int, br: dict,
             name: str | None) -> xr.Dataset:
    """spectrum.nc of a :class:`SpectrumFit`."""
    inv = sf.inv
    T, q, C = sf.T, sf.q, sf.C
    t = imp.contact_time_s
    full_vars, _, full_coords = _full_parts(sf.full) if sf.full is not None else ({}, {}, {})
    K_fit_i = sf.full.K if sf.full is not None else None
    bounds = sf.bounds
    tg = time_grid(t, n_grid)
    half = float(student_t.ppf(0.975, sf.dof)) * sf.ln_beta_stderr(tg)
    bfit_i = beta_power_law(t, T, q)
    if K_fit_i is None:
        K_fit_i = universal.k_of_beta(bfit_i)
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
        "K_fit": _v("impact", K_fit_i, "K of the fitted law ((7): K(beta) of the fitted "
                    "beta; full: the full model)", "1"),
        "approx7_bound": _v("impact", bounds, "ladder's bound of the error of (7) in K and t_i "
                            "at this impact on the (7)-fitted law", "1"),
        **full_vars,
    }
    grid_vars = {
        "beta_law": _v("t_i", beta_power_law(tg, T, q), "fitted beta = (T/t_i)^q", "1"),
        "beta_law_lo": _v("t_i", beta_power_law(tg, T, q) * np.exp(-half),
                          "95 % confidence band of the fitted beta, lower (covariance)", "1"),
        "beta_law_hi": _v("t_i", beta_power_law(tg, T, q) * np.exp(half),
                          "95 % confidence band of the fitted beta, upper (covariance)", "1"),
        "G_law": _v("t_i", relaxation_modulus(tg, T, q, C), "fitted G_i(t_i), Eq. (10)", "Pa"),
        "eta_law": _v("t_i", effective_viscosity(tg, T, q, C), "fitted eta_i(t_i), Eq. (10)",
                      "Pa s"),
        "H_law": _v("t_i", spectrum(tg, T, q, C), "fitted spectrum H(t_i), Eq. (10)", "Pa"),
        "K_law": _v("t_i", universal.k_of_beta(beta_power_law(tg, T, q)),
                    "K(beta(t_i)) of the fitted law through (7)", "1"),
        "mass_speed_law": _v("t_i", fig4a_viscoelastic(tg, T, q, C, nu),
                             "X = (M^2/(R U0))^(1/5) giving t_i on the fitted law, Eq. (14)",
                             "kg2/5 s1/5 m-2/5"),
    }
    paper_vars = _paper_vars(tg, br)
    ds = xr.Dataset(
        {**imp_vars, **grid_vars, **paper_vars},
        coords={
            "impact": ("impact", np.arange(imp.n), {"long_name": "impact index", "units": "1"}),
            "t_i": ("t_i", tg, {"long_name": "contact time t_i (grid)", "units": "s"}),
            **full_coords,
        },
        attrs=_attrs(imp, sf, nu, br, name),
    )
    return ds
