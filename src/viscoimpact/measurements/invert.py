"""The inversion of impacts as the paper does for BR: beta(K), the law beta = (T/t_i)^q,
G_i from Eq. (14), C and H from Eq. (10)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import universal
from ..materials import load_materials, quantity
from ..scales import HERTZ_TAU_I
from ..spectrum import beta_power_law
from ..universal import s_of_k
from .fit import covariance
from .read import MIN_DISTINCT_TIMES, PERCENT_HINT, Impacts, MeasurementsError


def modulus_from_duration(tau_i_1s, t_i, X, nu) -> np.ndarray:
    """G_i from Eq. (14) and the measured t_i: (3(1-nu)/8) [X tau_i(1, s)/t_i]^{5/2}."""
    return (3.0 * (1.0 - np.asarray(nu, float)) / 8.0
            * (np.asarray(X, float) * np.asarray(tau_i_1s, float)
               / np.asarray(t_i, float)) ** 2.5)


@dataclass(frozen=True)
class BetaFit:
    """beta = (T/t_i)^q fitted as ln beta = a + b ln t_i (b = -q, a = q ln T) by least squares.

    ``cov_ab`` is the covariance of (a, b) from the residual variance with ``dof = n - 2``;
    ``cov`` that of (ln T, q) by the delta method (Jacobian of ln T = -a/b, q = -b);
    ``T_stderr = T sqrt(cov[0, 0])``, ``q_stderr = sqrt(cov[1, 1])``.
    """

    T: float
    q: float
    T_stderr: float
    q_stderr: float
    a: float
    b: float
    cov_ab: np.ndarray
    cov: np.ndarray
    residual_sd: float
    n: int
    dof: int

    def beta(self, t) -> np.ndarray:
        return beta_power_law(t, self.T, self.q)

    def ln_beta_stderr(self, t) -> np.ndarray:
        """Standard error of the fitted ln beta at t (of the mean, not of a new impact)."""
        x = np.log(np.asarray(t, float))
        c = self.cov_ab
        return np.sqrt(np.maximum(c[0, 0] + 2 * x * c[0, 1] + x * x * c[1, 1], 0.0))


def fit_beta_law(t, beta) -> BetaFit:
    """Least squares of ln beta on ln t_i (Fig. 4b's power law), with standard errors.

    The model is linear in (a, b): solved in closed form (centred sums), its covariance and
    identifiability from :func:`.fit.covariance`, as every fit of the package."""
    x = np.log(np.asarray(t, float))
    y = np.log(np.asarray(beta, float))
    n = x.size
    if np.unique(x).size < MIN_DISTINCT_TIMES:
        raise ValueError(f"need >= {MIN_DISTINCT_TIMES} distinct t_i; got {np.unique(x).size}")
    xm, ym = x.mean(), y.mean()
    sxx = float(np.sum((x - xm) ** 2))
    b = float(np.sum((x - xm) * (y - ym)) / sxx)
    a = float(ym - b * xm)
    dof = n - 2
    cov_ab, s2, _ = covariance(
        np.column_stack([np.ones(n), x]), y - a - b * x, dof,
        lambda c: f"the times t_i do not identify the law beta = (T/t_i)^q (condition number "
        f"{c:.3g} of the fit of ln beta on ln t_i): give impacts over a wider range of t_i")
    q = -b
    lnT = -a / b
    J = np.array([[-1.0 / b, a / b**2], [0.0, -1.0]])
    cov = J @ cov_ab @ J.T
    T = math.exp(lnT) if lnT < 709.0 else math.inf
    return BetaFit(T=T, q=q, T_stderr=T * math.sqrt(cov[0, 0]), q_stderr=math.sqrt(cov[1, 1]),
                   a=a, b=b, cov_ab=cov_ab, cov=cov, residual_sd=math.sqrt(s2), n=n, dof=dof)


def _check_q(q: float, q_se: float) -> None:
    if not 0 < q < 1:
        raise MeasurementsError(
            f"the fit gives q = {q:.4g} +- {q_se:.2g}: Eq. (10) needs 0 < q < 1 (beta falling "
            "with t_i, a positive spectrum H): the Eq. (10) law cannot fit these impacts; "
            "`viscoimpact invert --law prony` (or law: prony) fits a spectrum without a "
            f"family. Unless K is mis-scaled: {PERCENT_HINT}"
        )


def _log_law(t, T, q) -> np.ndarray:
    """ln(G_i/C) = ((1-q)/q) ln(1 + (T/t_i)^q)."""
    return (1.0 - q) / q * np.log1p(beta_power_law(t, T, q))


def fit_constant(t, beta, G, fit: BetaFit) -> tuple[float, float]:
    """C of Eq. (10) from G_i(t_i): ln C = mean of r_i = ln G_i - ((1-q)/q) ln(1 + (T/t_i)^q)
    over the impacts of the beta fit, and its standard error.

    Linearised about the fit: var(ln C) = s_r^2/n + g' Cov(a, b) g + 2 s_er g_a / n, with g the
    gradient of mean(r) in (a, b), s_r^2 the variance of r_i and s_er the covariance of r_i
    with the residuals of ln beta (both come from the same K_i and t_i)."""
    t = np.asarray(t, float)
    r = np.log(np.asarray(G, float)) - _log_law(t, fit.T, fit.q)
    eps = np.log(np.asarray(beta, float)) - fit.a - fit.b * np.log(t)
    n = r.size
    lnC = float(r.mean())
    q = fit.q
    bt = beta_power_law(t, fit.T, q)
    w = bt / (1.0 + bt)
    # gradient of mean(r) in (ln T, q), then in (a, b) through ln T = -a/b, q = -b
    g_lq = np.array([-float(np.mean((1.0 - q) * w)),
                     float(np.mean(np.log1p(bt) / q**2 - (1.0 - q) / q * np.log(fit.T / t) * w))])
    J = np.array([[-1.0 / fit.b, fit.a / fit.b**2], [0.0, -1.0]])
    g = J.T @ g_lq
    s_rr = float(np.sum((r - lnC) ** 2)) / (n - 1)
    s_er = float(np.sum(eps * (r - lnC))) / fit.dof
    var = s_rr / n + float(g @ fit.cov_ab @ g) + 2.0 * s_er * g[0] / n
    C = math.exp(lnC)
    return C, C * math.sqrt(max(var, 0.0))


@dataclass(frozen=True)
class Inversion:
    """Per-impact results of :func:`invert_impacts` and the fitted law."""

    s: np.ndarray
    tau_i_1s: np.ndarray
    beta: np.ndarray
    G_i: np.ndarray
    eta_i: np.ndarray
    in_fit: np.ndarray
    fit: BetaFit
    C: float
    C_stderr: float


def invert_impacts(imp: Impacts, nu: float) -> Inversion:
    """beta_i, G_i, eta_i of each impact and the fitted T, q, C (steps 1-4 of the module doc).

    Impacts with K = 1 (beta = 0) are elastic: their G_i (Hertz, tau_i(1, 0)) is reported, but
    they enter neither the log fit of beta nor that of C."""
    s = s_of_k(imp.K)
    elastic = s == 0.0
    tau = np.where(elastic, HERTZ_TAU_I, universal.tau_i_of_s(np.where(elastic, 1.0, s)))
    beta = s / tau
    G = modulus_from_duration(tau, imp.contact_time_s, imp.mass_speed, nu)
    in_fit = ~elastic
    fit = fit_beta_law(imp.contact_time_s[in_fit], beta[in_fit])
    _check_q(fit.q, fit.q_stderr)
    t = imp.contact_time_s
    try:
        C, C_se = fit_constant(t[in_fit], beta[in_fit], G[in_fit], fit)
    except OverflowError:
        C, C_se = math.inf, math.inf
    out = Inversion(s=s, tau_i_1s=tau, beta=beta, G_i=G, eta_i=beta * G * imp.contact_time_s,
                    in_fit=in_fit, fit=fit, C=C, C_stderr=C_se)
    _check_finite(imp, out)
    return out


def _check_finite(imp: Impacts, inv: Inversion) -> None:
    """Refuse results that are not finite, positive numbers (garbage must not reach a plot)."""
    for name in ("G_i", "eta_i", "beta"):
        v = getattr(inv, name)
        bad = ~np.isfinite(v) | (v < 0) | ((v == 0) & (name == "G_i"))
        if np.any(bad):
            j = int(np.flatnonzero(bad)[0])
            raise MeasurementsError(
                f"{imp.path}:{int(imp.line[j])}: the inversion gives {name} = {v[j]!r} for this "
                "impact, outside double precision: check its columns' units (SI)")
    f = inv.fit
    for name, v in (("T", f.T), ("q", f.q), ("C", inv.C), ("T_stderr", f.T_stderr),
                    ("C_stderr", inv.C_stderr)):
        if not (math.isfinite(v) and v >= 0) or (name in ("T", "C") and v == 0):
            raise MeasurementsError(
                f"{imp.path}: the fit gives {name} = {v!r}, not a finite positive number: check "
                "the columns' units (SI) and ranges")


#: defaults of the config's materials.poisson_ratio_rubber and materials.density_steel, which
#: the paper does not give (reasons in workflow/schemas/materials.schema.yaml)
NU_RUBBER = 0.5


RHO_STEEL = 7.8e3


def paper_br_law(data: dict | None = None, nu: float = NU_RUBBER) -> dict[str, float]:
    """The paper's BR spectrum: T, q (Fig. 4b), C = 0.87 G_e with G_e = E/(2(1+nu)) the shear
    minute modulus (E = 1.4e6 Pa tensile, nu = 0.5: G_e = E/3; see viscoimpact.spectrum)."""
    d = data if data is not None else load_materials()
    Ge = float(quantity(d, "materials.BR.tensile_modulus_minute")) / (2.0 * (1.0 + nu))
    return {"T": float(quantity(d, "materials.BR.beta_T")),
            "q": float(quantity(d, "materials.BR.beta_q")),
            "C": float(quantity(d, "materials.BR.C_over_Ge")) * Ge, "nu": nu, "G_e": Ge}
