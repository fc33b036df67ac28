"""Inversion of impacts that lack contact times: what e(U0) data identify, and the fit of it.

The model's restitution depends on the ball and speed only through X = (M^2/(R U0))^{1/5}
(Eq. 14), and on the material only through combinations of its parameters:

* **constant moduli** (the paper's two-parameter model, approximation (7) with G_i, eta_i
  constant): ``s = g2/g1^{3/5} = eta_i U0^{1/5} [2/(pi kappa (1-nu) rho)]^{2/5}/(R G_i^{3/5})``
  is ``P phi(M, R, U0, nu)`` with ``P = eta_i/G_i^{3/5}``, and ``K = K(1, s)``: restitution
  data identify P alone, at any number of balls and speeds (the ball enters through phi, which
  is known).  G_i comes from a given modulus, or from contact times: ``t_i = tau_i(1, s)
  [3(1-nu)/(8 G_i)]^{2/5} X`` (Eq. 14); then eta_i = P G_i^{3/5}.
* **the law of Eq. (10)**, ``beta = (T/t_i)^q``, ``G_i = C (1 + beta)^{(1-q)/q}``: with the
  self-consistent t_i of Eq. (14), ``ln X = ln T + (2/5) ln C + f(beta; q, nu)``, so K(X)
  identifies q and ``L = ln(T C^{2/5})`` but not T and C apart.  One contact time fixes
  ``t_i = T beta^{-1/q}`` (T, then C); a given modulus fixes C (the relaxed modulus, G_i -> C
  as t_i -> infinity).

:func:`plan` decides from the data and what the user gives what is fitted (and refuses what is
not identifiable, naming what would make it so); :func:`fit_restitution` fits it by least
squares in ln K (every impact) and ln t_i (impacts with a contact time), residuals weighted
alike (relative errors), with the covariance ``s^2 (J'J)^{-1}`` (``s^2 = RSS/(n - p)``) and
standard errors of derived quantities by the delta method.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .. import universal
from ..cf import cf_vars
from ..scales import similarity_parameter
from ..universal import s_of_k
from .fit import FIT_RTOL, FORWARD_MODELS, PARAMETRISATIONS, S_HI, S_LO, fit, law_of
from .full import (
    approx7_bounds,
    approx7_warning,
    entry_model,
    fit_full,
    served_model,
)
from .read import Impacts, MeasurementsError, MeasurementsWarning

LAWS = ("spectrum", "constant")
#: the parametrisation of :mod:`.fit` that serves each law
PARAMETRISATION = {"spectrum": "eq10", "constant": "constant"}


def shear_modulus(modulus: float, kind: str, nu: float) -> float:
    """G from a given modulus: itself (``shear``) or E/(2(1+nu)) (``young``)."""
    if kind == "shear":
        return float(modulus)
    if kind == "young":
        return float(modulus) / (2.0 * (1.0 + float(nu)))
    raise MeasurementsError(f"modulus_kind must be 'shear' or 'young'; got {kind!r}")


@dataclass(frozen=True)
class Plan:
    """What :func:`fit_restitution` fits: the law, the parameters (natural logs except q), the
    fixed modulus (Pa, shear) if any, and what is not identifiable with the reason."""

    law: str
    params: tuple[str, ...]
    modulus: float | None
    not_identifiable: tuple[str, ...] = ()
    reason: str = ""


def plan(imp: Impacts, law: str = "spectrum", modulus: float | None = None) -> Plan:
    """The parameters these impacts identify under ``law`` with an optional known ``modulus``
    (shear, Pa: G_i for ``constant``, the relaxed C for ``spectrum``).  Raises
    :class:`MeasurementsError` if too few distinct X (or impacts) remain for any fit."""
    if law not in LAWS:
        raise MeasurementsError(f"law must be one of {LAWS}; got {law!r}")
    n_t = int(imp.has_time.sum())
    lossy = imp.K < 1.0
    nX = np.unique(np.round(np.log(imp.mass_speed[lossy]), 12)).size
    where = f"{imp.path}:{imp.line[0]}-{imp.line[-1]}"
    if law == "constant":
        if modulus is not None:
            p, miss, why = ("ln_eta",), (), ""
        elif n_t:
            p, miss, why = ("ln_G", "ln_eta"), (), ""
        else:
            p, miss = ("ln_P",), ("G_i", "eta_i")
            why = ("with constant G_i, eta_i the restitution depends on eta_i/G_i^(3/5) only "
                   "(s = g2/g1^(3/5)), whatever the balls and speeds; give modulus_Pa, or "
                   "contact_time_s on at least one row, to separate them")
        need_x = 1
    else:
        if modulus is not None:
            p, miss, why = ("q", "ln_T"), (), ""
        elif n_t:
            p, miss, why = ("q", "ln_T", "ln_C"), (), ""
        else:
            p, miss = ("q", "ln_TC25"), ("T", "C")
            why = ("with the law of Eq. (10) and the self-consistent t_i of Eq. (14) the "
                   "restitution depends on q and T C^(2/5) only (through X = (M^2/(R U0))^(1/5),"
                   " whatever the balls); give modulus_Pa (the relaxed modulus C), or "
                   "contact_time_s on at least one row, to separate T and C")
        need_x = 2
    if nX < need_x:
        raise MeasurementsError(
            f"{where}: the {law} law needs impacts with K < 1 at >= {need_x} distinct "
            f"X = (M^2/(R U0))^(1/5) (ball and speed); got {nX}")
    n_obs = imp.n + n_t
    if n_obs <= len(p):
        raise MeasurementsError(
            f"{where}: {n_obs} data (K of {imp.n} impacts, {n_t} contact times) for "
            f"{len(p)} parameters {p}: no degree of freedom left for the errors")
    return Plan(law, p, None if modulus is None else float(modulus), miss, why)


def forward(theta: Mapping[str, float], imp: Impacts, nu: float, law: str) -> dict:
    """The model's s, beta, K, t_i, G_i, eta_i at the impacts for the parameters ``theta``
    (keys of the full parameterisation: ``ln_P``/``ln_G``/``ln_eta`` or ``q``, ``ln_T``,
    ``ln_C``, ``ln_TC25``): the forward model ``approx7`` of :mod:`.fit`."""
    return FORWARD_MODELS["approx7"].evaluate(PARAMETRISATIONS[PARAMETRISATION[law]], theta,
                                              imp, nu)


def derived(pl: Plan, th: Mapping[str, float], cov: np.ndarray) -> tuple[dict, dict]:
    """Values and standard errors (delta method with ``cov``, order of ``pl.params``) of the
    physical quantities of the fitted parameters ``th``."""
    law = pl.law
    p = len(pl.params)
    values, stderr = {}, {}
    idx = {k: i for i, k in enumerate(pl.params)}

    def put(name, val, grad: Mapping[str, float]):
        g = np.zeros(p)
        for k, v in grad.items():
            if k in idx:
                g[idx[k]] = v
        values[name] = float(val)
        stderr[name] = float(math.sqrt(max(g @ cov @ g, 0.0)))

    def put_exp(name, key):  # a quantity fitted as its logarithm
        v = math.exp(th[key])
        put(name, v, {key: v})
        return v

    if law == "constant":
        if "ln_P" in th:
            put_exp("P_eta_over_G35", "ln_P")
        else:
            G, eta = put_exp("G_i_Pa", "ln_G"), put_exp("eta_i_Pa_s", "ln_eta")
            put("P_eta_over_G35", eta / G**0.6, {"ln_eta": eta / G**0.6,
                                                 "ln_G": -0.6 * eta / G**0.6})
    else:
        put("q", th["q"], {"q": 1.0})
        if "ln_TC25" in th:
            put_exp("T_C25", "ln_TC25")
        else:
            T, C = put_exp("T_s", "ln_T"), put_exp("C_Pa", "ln_C")
            v = T * C**0.4
            put("T_C25", v, {"ln_T": v, "ln_C": 0.4 * v})
    return values, stderr


@dataclass(frozen=True)
class RestitutionFit:
    """The least-squares fit of :func:`fit_restitution`: ``values`` and ``stderr`` of the
    fitted parameters and of the derived physical quantities (SI), their covariance ``cov``
    (order of ``plan.params``), the model at the impacts, and the residuals."""

    plan: Plan
    theta: dict[str, float]
    cov: np.ndarray
    values: dict[str, float]
    stderr: dict[str, float]
    model: dict[str, np.ndarray]
    residual_sd: float
    dof: int
    n_obs: int
    condition: float
    notes: list[str] = field(default_factory=list)


def _start(imp: Impacts, nu: float, pl: Plan) -> np.ndarray:
    s = np.clip(s_of_k(np.minimum(imp.K, 1.0 - 1e-9)), S_LO, S_HI)
    phi = similarity_parameter(1.0, 1.0, imp.ball_radius_m, imp.speed_m_s, nu,
                               M=imp.ball_mass_kg)
    lnP = float(np.median(np.log(s / phi)))
    tau = universal.tau_i_of_s(s)
    t_obs = imp.contact_time_s
    if pl.law == "constant":
        if pl.params == ("ln_P",):
            return np.array([lnP])
        if pl.modulus is not None:
            return np.array([lnP + 0.6 * math.log(pl.modulus)])
        ht = imp.has_time
        G = float(np.median(3.0 * (1.0 - nu) / 8.0 * (tau[ht] * imp.mass_speed[ht]
                                                        / t_obs[ht]) ** 2.5))
        return np.array([math.log(G), lnP + 0.6 * math.log(G)])
    q = 0.4
    beta = s / tau
    c = 0.4 * math.log(8.0 / (3.0 * (1.0 - nu)))
    L = float(np.median(np.log(imp.mass_speed) - c + np.log(beta) / q + np.log(tau)
                        - 0.4 * (1.0 - q) / q * np.log1p(beta)))
    if pl.params == ("q", "ln_TC25"):
        return np.array([q, L])
    if pl.modulus is not None:
        return np.array([q, L - 0.4 * math.log(pl.modulus)])
    ht = imp.has_time
    lnT = float(np.median(np.log(t_obs[ht]) + np.log(beta[ht]) / q))
    return np.array([q, lnT, (L - lnT) / 0.4])


def fit_restitution(imp: Impacts, nu: float, law: str = "spectrum",
                    modulus: float | None = None) -> RestitutionFit:
    """Fit what the impacts identify (:func:`plan`) by least squares in ln K and ln t_i
    (:func:`.fit.fit`, forward model ``approx7``).

    Raises :class:`MeasurementsError` if the fit does not converge (with the last iterate), if
    its Jacobian is rank deficient (condition > MAX_CONDITION: not identifiable from these
    data), or if the fitted q leaves (0, 1)."""
    pl = plan(imp, law, modulus)
    fixed = {}
    if pl.modulus is not None:
        fixed["ln_C" if pl.law == "spectrum" else "ln_G"] = math.log(pl.modulus)
    r = fit(imp, nu, "approx7", PARAMETRISATION[law], pl.params, _start(imp, nu, pl),
            fixed=fixed, times=pl.params not in (("q", "ln_TC25"), ("ln_P",)),
            not_identifiable="give impacts over a wider range of X = (M^2/(R U0))^(1/5), a "
            "modulus (modulus_Pa) or contact times",
            bound_hint="try law: constant" if law == "spectrum" else "")
    values, stderr = derived(pl, r.theta, r.cov)
    notes = []
    if pl.not_identifiable:
        notes.append(f"not identifiable: {', '.join(pl.not_identifiable)}: {pl.reason}")
    if pl.modulus is not None:
        notes.append(f"fixed: {'C' if law == 'spectrum' else 'G_i'} = {pl.modulus:.6g} Pa "
                     "(given modulus_Pa, shear)")
    return RestitutionFit(pl, r.theta, r.cov, values, stderr, r.values, r.residual_sd, r.dof,
                          r.n_obs, r.condition, notes)


def approx7_scenes(law, imp: Impacts, nu: float) -> np.ndarray:
    """The ladder's bound of the error of (7) at each impact of ``imp`` on the Eq. (10)
    ``law`` (:func:`.full.approx7_bounds`), at (7)'s self-consistent t_i and G_i there
    (:func:`forward`, the universal curve)."""
    th = {"q": law.q, "ln_T": math.log(law.T), "ln_C": math.log(law.C)}
    m = forward(th, imp, nu, "spectrum")
    return approx7_bounds(law, m["t_i"], m["G_i"])


def model_choice(fit: RestitutionFit, imp: Impacts, nu: float, model: str,
                 tol: float) -> tuple[RestitutionFit, dict, np.ndarray]:
    """The fit that serves ``model`` (:mod:`.full`), what decided it, and the per-impact bounds
    of (7): the (7) fit ``fit`` itself, or the full model's from it (law spectrum: where
    ``model`` is ``full``, or ``auto`` and the ladder bounds the error of (7) above ``tol`` at
    an impact).  For law constant (7) is exact (a spring and a dashpot: Eqs. 8-9 are the full
    model), bound 0."""
    pl = fit.plan
    if pl.law == "constant":
        bounds = np.zeros(imp.n)
        served = "approx7"
        note = ("constant moduli: (7) is exact (G_i, eta_i are a spring and a dashpot, whose "
                "full model is Eqs. 8-9), whatever the model chosen")
    else:
        bounds = approx7_scenes(law_of(fit.theta), imp, nu)
        served = served_model(model, float(bounds.max()), tol)
        note = ""
    bound = float(bounds.max())
    choice = {"model": model, "model_served": served, "model_tolerance": tol,
              "approx7_error_bound": bound,
              "approx7_warning": approx7_warning(bound, tol, served), "model_note": note}
    out = fit
    if served == "full":
        fixed = {"ln_C": math.log(pl.modulus)} if pl.modulus is not None else {}
        ff = fit_full(imp, nu, pl.params, [fit.theta[k] for k in pl.params], fixed)
        values, stderr = derived(pl, ff.theta, ff.cov)
        mod = dict(forward(ff.theta, imp, nu, pl.law))
        mod["K"], mod["t_i"] = ff.K, ff.t_i
        out = RestitutionFit(pl, ff.theta, ff.cov, values, stderr, mod, ff.residual_sd,
                             ff.dof, ff.n_obs, ff.condition,
                             [*fit.notes, f"through the full model, Eqs. (1)-(6) ({ff.nfev} "
                              f"evaluations, {ff.seconds:.3g} s); the (7) fit: "
                              + ", ".join(f"{k} = {v:.6g} +- {fit.stderr[k]:.2g}"
                                          for k, v in fit.values.items())])
        choice["full_seconds"] = ff.seconds
        choice.update({f"approx7_{k}": v for k, v in fit.values.items()})
        choice.update({f"approx7_{k}_stderr": v for k, v in fit.stderr.items()})
    return out, choice, bounds


def uses_identify(imp: Impacts, entry: Mapping) -> bool:
    """True if a measurement entry goes through this module (rows without contact times, a
    given modulus, or the constant-moduli law), False for the paper's inversion of
    :mod:`.invert` (every row with its contact time)."""
    return (not imp.all_times or entry.get("modulus_Pa") is not None
            or entry.get("law", "spectrum") == "constant")


def entry_modulus(entry: Mapping) -> float | None:
    """The shear modulus (Pa) an entry gives, if any (modulus_Pa, modulus_kind)."""
    m = entry.get("modulus_Pa")
    if m is None:
        return None
    return shear_modulus(float(m), entry.get("modulus_kind", "shear"),
                         float(entry["poisson_ratio"]))


def _restitution_attrs(imp: Impacts, entry: Mapping, name: str | None, fit: RestitutionFit,
                       choice: dict, law: str, nu: float) -> dict:
    """The global attributes of restitution_fit.nc (without the fitted values)."""
    from .. import __version__
    from ..paper import PAPER

    return {
        "title": "Impacts inverted from their restitution (contact times optional)",
        "measurement": name if name is not None else str(entry.get("name", imp.path)),
        "paper": PAPER,
        "inversion": "restitution",
        "law": law,
        "equations": ("constant: K = K(1, s), s = eta_i/G_i^(3/5) phi(M, R, U0, nu) (Eqs. 8-9),"
                      " t_i of Eq. (14)" if law == "constant" else
                      "Eq. (10): beta = (T/t_i)^q, G_i = C (1 + beta)^((1-q)/q), t_i "
                      "self-consistent by Eq. (14), K = K(beta) (Eqs. 8-9)"),
        "solver": (("full model: viscoimpact.solve_hereditary_fast_batch on the Prony series of "
                    "Eq. (10) (viscoimpact.fit_full.eq10_full_model, local rtol "
                    f"{FIT_RTOL:g}), started from the (7) fit: " if choice["model_served"]
                    == "full" else "")
                   + "K(s), tau_i(1, s) from viscoimpact.universal (interpolant, <= 1e-11); "
                   "Eq. (14) root by bracketed Newton in ln s "
                   "(viscoimpact.universal.monotone_root); scipy least_squares (trf)"),
        "fit": ("least squares in ln K (every impact) and ln t_i (impacts with a contact time),"
                " equal weights; covariance s^2 (J'J)^-1, s^2 = RSS/(n - p); derived "
                "quantities by the delta method"),
        "parameters": ", ".join(fit.plan.params),
        "not_identifiable": ", ".join(fit.plan.not_identifiable) or "none",
        "notes": "; ".join(fit.notes) or "none",
        "cov": fit.cov.ravel(),
        "residual_sd": fit.residual_sd, "dof": fit.dof, "n_obs": fit.n_obs,
        **{k: (v if v != "" else "none") for k, v in choice.items()},
        "n_impacts": imp.n, "n_contact_times": int(imp.has_time.sum()),
        "jacobian_condition": fit.condition,
        "poisson_ratio": nu,
        "speed_source": imp.speed_source, "restitution_source": imp.restitution_source,
        "gravity_m_s2": imp.gravity_m_s2,
        "source_file": str(imp.path),
        "synthetic": "all" if imp.synthetic.all() else ("some" if imp.synthetic.any()
                                                        else "none"),
        "package_version": __version__,
    }


def restitution_dataset(imp: Impacts, entry: Mapping, name: str | None = None):
    """The fit of :func:`fit_restitution` for a measurement entry as an xarray Dataset
    (results/measurements/<name>/restitution_fit.nc)."""
    import xarray as xr

    nu = float(entry["poisson_ratio"])
    law = entry.get("law", "spectrum")
    model, tol = entry_model(entry)
    fit = fit_restitution(imp, nu, law, entry_modulus(entry))
    fit, choice, bounds = model_choice(fit, imp, nu, model, tol)
    if choice["approx7_warning"]:
        warnings.warn(f"{imp.path}: {choice['approx7_warning']}", MeasurementsWarning,
                      stacklevel=2)
    m = fit.model

    t_ok = "ln_T" in fit.theta or "ln_G" in fit.theta
    nan = np.full(imp.n, np.nan)
    attrs = _restitution_attrs(imp, entry, name, fit, choice, law, nu)
    for k, val in fit.values.items():
        attrs[k] = val
        attrs[f"{k}_stderr"] = fit.stderr[k]
    return xr.Dataset(
        cf_vars({
            "line": (imp.line, "line of the impact in the input file", "1"),
            "ball_diameter": (imp.ball_diameter_m, "ball diameter", "m"),
            "ball_density": (imp.ball_density_kg_m3, "ball density", "kg m-3"),
            "speed": (imp.speed_m_s, f"impact speed U0 (from {imp.speed_source})", "m s-1"),
            "K": (imp.K, "measured restitution coefficient K (energy ratio)", "1"),
            "contact_time": (imp.contact_time_s, "measured contact time (NaN: none)", "s"),
            "mass_speed": (imp.mass_speed, "X = (M^2/(R U0))^(1/5), Eq. (14)",
                           "kg2/5 s1/5 m-2/5"),
            "synthetic": (imp.synthetic.astype(np.int8), "1 if generated, not measured", "1"),
            "K_fit": (m["K"], "K of the fitted model (the full model where it served)", "1"),
            "s_fit": (m["s"], "s of the fitted model", "1"),
            "beta_fit": (m["beta"], "beta = eta_i/(G_i t_i) of the fitted model", "1"),
            "t_fit": (m["t_i"] if t_ok else nan, "t_i of the fitted model, Eq. (14) or the "
                      "full model where it served (NaN: not identifiable)", "s"),
            "approx7_bound": (bounds, "ladder's bound of the error of (7) in K and "
                              "t_i at this impact on the (7)-fitted law", "1"),
        }, "impact"),
        coords={"impact": ("impact", np.arange(imp.n), {"long_name": "impact index",
                                                        "units": "1"})},
        attrs=attrs,
    )
