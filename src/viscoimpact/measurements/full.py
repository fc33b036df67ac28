"""Users' impacts through the full hereditary model, and the ladder's choice of model.

A measurement entry's ``model`` (docs/own-data.md) says how the law of Eq. (10) is fitted:

* ``approx7``: the paper's inversion through approximation (7) and the universal curve
  (:mod:`.invert`, :mod:`.identify`);
* ``full``: through the full hereditary model, Eqs. (1)-(6), with the spectrum of Eq. (10) as a
  Prony series (:func:`viscoimpact.fit_full.eq10_full_model`, solved by
  :func:`viscoimpact.solve_hereditary_fast_batch`): least squares in ln K and ln t_i over the
  parameters that :func:`.identify.plan` says the data identify (the same rules as for (7):
  the full model, like (7), depends on ball and speed through X = (M^2/(R U0))^(1/5) and on T,
  C through T C^(2/5) once times are scaled by Hertz's t0 with modulus C), started from the (7)
  fit;
* ``auto``: the (7) fit, then the ladder's bound of the error (7) makes
  (:func:`viscoimpact.ladder.approx7_bound` of the indicator at each impact of the fitted
  material, at (7)'s t_i and G_i); if any exceeds ``model_tolerance`` the full model serves.

Whatever serves, the (7) fit's bound is recorded, and an ``approx7`` inversion where it exceeds
the tolerance carries a warning (:func:`approx7_warning`).  For the constant-moduli law
(G_i, eta_i constant: a spring and a dashpot) (7) is no approximation: Eqs. (8)-(9) are then the
full model, and every choice serves the same fit (bound 0).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from ..ladder import TOL_RANGE, Eq10Law, approx7_bounds_of, approx7_indicators
from ..scales import scales
from .fit import (
    C_REF,
    FIT_RTOL,
    FORWARD_MODELS,
    MAX_CONDITION,
    Q_BOUNDS,
    FitResult,
    covariance,
    fit,
    law_of,
)
from .read import Impacts, MeasurementsError

__all__ = ["C_REF", "MAX_CONDITION", "Q_BOUNDS", "law_of"]  # their home is .fit

#: the entry's ``model`` choices
MODELS = ("approx7", "full", "auto")
#: the default of ``model`` (workflow/schemas/measurements.schema.yaml; docs/own-data.md says
#: why: (7) is the paper's approximation, served where the ladder bounds its error within the
#: tolerance; elsewhere the full model serves)
DEFAULT_MODEL = "auto"
#: the default of ``model_tolerance``: relative error of (7) in K and t_i that the ladder allows
DEFAULT_TOLERANCE = 1e-2
#: relative step of the finite-difference Jacobian (the solver's own error at FIT_RTOL is
#: ~3e-8, so the default sqrt(eps) step would difference its noise)
DIFF_STEP = FORWARD_MODELS["full"].options["diff_step"]
#: iterations (function evaluations, Jacobians not counted) before the fit gives up
MAX_NFEV = FORWARD_MODELS["full"].options["max_nfev"]


#: the covariance of a least-squares fit (its home: :func:`.fit.covariance`)
fit_covariance = covariance


def check_model(model, tolerance, where: str = "") -> tuple[str, float]:
    """``(model, tolerance)`` checked: ``model`` in :data:`MODELS`, ``tolerance`` a number in
    the ladder's :data:`viscoimpact.ladder.TOL_RANGE`.  Raises :class:`MeasurementsError`
    naming the key (prefixed by ``where``)."""
    if not (isinstance(model, str) and model in MODELS):
        raise MeasurementsError(f"{where}model: must be one of {', '.join(MODELS)}; got "
                                f"{model!r}")
    lo, hi = TOL_RANGE
    ok = isinstance(tolerance, (int, float, np.floating)) and not isinstance(tolerance, bool)
    if not (ok and math.isfinite(float(tolerance)) and lo <= float(tolerance) <= hi):
        raise MeasurementsError(
            f"{where}model_tolerance: must be a number in [{lo:g}, {hi:g}] (the relative error "
            f"of (7) in K and t_i the ladder can bound); got {tolerance!r}")
    return model, float(tolerance)


def entry_model(entry: Mapping, where: str = "") -> tuple[str, float]:
    """The checked ``model`` and ``model_tolerance`` of a measurement entry (defaults
    :data:`DEFAULT_MODEL`, :data:`DEFAULT_TOLERANCE`)."""
    return check_model(entry.get("model", DEFAULT_MODEL),
                       entry.get("model_tolerance", DEFAULT_TOLERANCE), where)


def approx7_bounds(law: Eq10Law, t_i, G_i) -> np.ndarray:
    """The ladder's bound of the error (7) makes in K and t_i (SAFETY A7 I^P7,
    :func:`viscoimpact.ladder.approx7_bound`) at impacts on ``law`` whose (7) duration and
    modulus are ``t_i`` (s) and ``G_i`` (Pa): the indicator I on the law's Prony series about
    each t_i (:func:`viscoimpact.ladder.prony_of`).  The (7) values come from
    :func:`.identify.approx7_scenes` (the self-consistent t_i of Eq. 14 on the universal
    curve, as :func:`viscoimpact.ladder.impact_approx7` finds with the solver)."""
    return approx7_bounds_of(approx7_indicators(law, t_i, G_i))


def served_model(model: str, bound: float, tolerance: float) -> str:
    """The model that serves: ``model`` itself, or for ``auto`` ``full`` where the bound of
    (7) exceeds the tolerance, else ``approx7``."""
    if model != "auto":
        return model
    return "full" if bound > tolerance else "approx7"


def approx7_warning(bound: float, tolerance: float, served: str) -> str:
    """The warning an inversion served by (7) carries where the ladder bounds its error above
    the tolerance ("" where none)."""
    if served != "approx7" or not bound > tolerance:
        return ""
    return (f"approximation (7) may be off by up to {bound:.3g} (relative, in K and t_i) at "
            f"these impacts on the fitted material, above model_tolerance {tolerance:g}: the "
            "(7) inversion's T, q, C may be biased; invert with model: full (or auto)")


#: the full-model fit's result (its home: :class:`.fit.FitResult`, ``K``, ``t_i``, ``jac_lnK``,
#: ``jac_lnt``, ``res_lnK``, ``res_lnt`` per impact)
FullFit = FitResult


def _t_range(imp: Impacts, law: Eq10Law, nu: float) -> tuple[float, float]:
    """Durations the Prony series must cover: Hertz's t0 with the relaxed modulus C (the
    longest an impact on the law can last, up to tau_i ~ 3.3) and the measured t_i."""
    t0 = np.asarray(scales(law.C, imp.ball_radius_m, imp.speed_m_s, nu,
                           M=imp.ball_mass_kg).t0, float)
    t = imp.contact_time_s[imp.has_time]
    lo = min(float(t0.min()), float(t.min()) if t.size else math.inf)
    hi = max(4.0 * float(t0.max()), float(t.max()) if t.size else 0.0)
    return lo, hi


def fit_full(imp: Impacts, nu: float, params: Sequence[str], x0: Sequence[float],
             fixed: Mapping[str, float] | None = None, use: np.ndarray | None = None,
             rtol: float = FIT_RTOL, max_nfev: int = MAX_NFEV) -> FitResult:
    """Fit the law of Eq. (10) to the impacts through the full hereditary model, Eqs. (1)-(6)
    (:func:`.fit.fit`, forward model ``full``, parametrisation ``eq10``).

    Least squares in ln K (impacts in ``use``, default all) and ln t_i (those with a contact
    time, when ``params`` include ``ln_T``), residuals weighted alike; ``params`` from
    :func:`.identify.plan` (``q`` first), started at ``x0`` (the (7) fit), ``fixed`` the rest
    (``ln_C`` of a given modulus).  Covariance ``s^2 (J'J)^-1``, ``s^2 = RSS/(n - p)``.

    Raises :class:`MeasurementsError` if the fit does not converge (with the last iterate), is
    not identifiable (condition of the scaled Jacobian > :data:`MAX_CONDITION`) or runs q to a
    bound."""
    params = tuple(params)
    if not params or params[0] != "q" or not set(params) <= {"q", "ln_T", "ln_C", "ln_TC25"}:
        raise ValueError(f"params must be q then ln_T, ln_C or ln_TC25; got {params}")
    fixed = dict(fixed or {})
    x0 = np.asarray(x0, float).copy()
    x0[0] = min(max(x0[0], Q_BOUNDS[0] + 1e-3), Q_BOUNDS[1] - 1e-3)
    start = {**dict(zip(params, (float(v) for v in x0), strict=True)), **fixed}
    t_range = _t_range(imp, law_of(start), nu)
    return fit(imp, nu, "full", "eq10", params, x0, fixed=fixed, use=use,
               times="ln_T" in params or "ln_T" in fixed,
               settings={"t_range": t_range, "rtol": rtol}, options={"max_nfev": max_nfev},
               bound_margin=1e-6)


def bootstrap_full(jac_lnK, jac_lnt, res_lnK, res_lnt, x, n_resamples: int, seed: int,
                   chunk: int = 1000,
                   progress: Callable[[int, int], None] | None = None) -> np.ndarray:
    """One-step (linearised) pairs bootstrap of a full-model fit: resample impacts with
    replacement (``numpy.random.default_rng(seed)``, the draws of the (7) bootstrap) and take
    one Gauss-Newton step from the fit ``x`` on the resampled rows, x* = x - (J'WJ)^-1 J'W r
    (W the multiplicities), with the Jacobian and residuals at the fit: no solver call, exact
    to first order in the resampling's shift.  Returns x* (resample x parameter); resamples
    whose J'WJ is singular give NaN."""
    jK, jt = np.asarray(jac_lnK, float), np.asarray(jac_lnt, float)
    rK, rt = np.asarray(res_lnK, float), np.asarray(res_lnt, float)
    x = np.asarray(x, float)
    n, p = jK.shape
    A_i = np.einsum("ip,iq->ipq", jK, jK) + np.einsum("ip,iq->ipq", jt, jt)
    b_i = jK * rK[:, None] + jt * rt[:, None]
    rng = np.random.default_rng(seed)
    out = np.full((n_resamples, p), np.nan)
    done = 0
    while done < n_resamples:
        m = min(chunk, n_resamples - done)
        idx = rng.integers(0, n, size=(m, n))
        w = np.zeros((m, n))
        np.add.at(w, (np.repeat(np.arange(m), n), idx.ravel()), 1.0)
        A = np.einsum("mi,ipq->mpq", w, A_i)
        b = np.einsum("mi,ip->mp", w, b_i)
        ok = np.linalg.cond(A) < 1e12
        dx = np.full((m, p), np.nan)
        if ok.any():
            dx[ok] = np.linalg.solve(A[ok], b[ok][..., None])[..., 0]
        out[done:done + m] = x - dx
        done += m
        if progress is not None:
            progress(done, n_resamples)
    return out


#: residual scale (rms ln) beyond which a law's fit is called far above the data's scatter
#: when the file has no repeated impacts to measure that scatter (impact data scatter 1-5 %)
MISFIT_ABSOLUTE = 0.10
#: ... and the factor over the scatter of repeated impacts when it has them
MISFIT_FACTOR = 3.0


def law_misfit_message(diameter, speed, res_lnK, res_lnt, residual_sd: float,
                       law: str = "Eq. (10)") -> str | None:
    """A sentence with the numbers when a law's fit leaves residuals far above the data's
    scatter, pointing to the Prony law; None otherwise.  The scatter is that of repeated
    impacts (same ball diameter and speed: pooled sd of ln K and ln t_i about their group
    means) when there are at least 3 degrees of freedom of repeats, else the fit must stay
    below MISFIT_ABSOLUTE."""
    d = np.round(np.log(np.asarray(diameter, float)), 6)
    u = np.round(np.log(np.asarray(speed, float)), 6)
    keys = {}
    for i, key in enumerate(zip(d, u, strict=True)):
        keys.setdefault(key, []).append(i)
    ss, dof = 0.0, 0
    # residuals about the group means measure the repeats' scatter (the law cancels)
    for idx in keys.values():
        if len(idx) < 2:
            continue
        for r in (np.asarray(res_lnK, float)[idx], np.asarray(res_lnt, float)[idx]):
            if np.all(r == 0):  # not fitted
                continue
            ss += float(np.sum((r - r.mean()) ** 2))
            dof += len(idx) - 1
    tail = (f"the {law} law cannot represent this material; `viscoimpact invert --law prony` "
            "(law: prony in a measurement entry) fits a spectrum without a family")
    if dof >= 3:
        scatter = math.sqrt(ss / dof)
        if residual_sd > MISFIT_FACTOR * max(scatter, 1e-12):
            return (f"the fit leaves rms ln residual {residual_sd:.3g}, "
                    f"{residual_sd / max(scatter, 1e-12):.2g} times the scatter of the "
                    f"repeated impacts ({scatter:.3g}, {dof} dof): {tail}")
        return None
    if residual_sd > MISFIT_ABSOLUTE:
        return (f"the fit leaves rms ln residual {residual_sd:.3g}, above "
                f"{MISFIT_ABSOLUTE:g} (impact data scatter by 1-5 %): {tail}")
    return None
