"""One fitting path for every inversion of impacts: a least-squares driver, a covariance with
its identifiability check, and two registries it loops over.

As scipy's ``solve_ivp`` keeps its ``METHODS`` dict and one integration loop, :func:`fit` is
the one loop and the two registries say what it fits:

* :data:`PARAMETRISATIONS` (:class:`Parametrisation`): how a material law is written in fit
  parameters.  ``constant`` (constant moduli G_i, eta_i: ``ln_G``, ``ln_eta``, or ``ln_P`` for
  eta_i/G_i^(3/5) alone), ``eq10`` (Eq. (10)'s ``q``, ``ln_T``, ``ln_C``, or ``ln_TC25`` for
  T C^(2/5) alone; Newtonian part C T kept) and ``eq10_no_dashpot`` (C T dropped).
* :data:`FORWARD_MODELS` (:class:`ForwardModel`): what predicts K and t_i at the impacts:
  ``approx7`` (approximation (7) and the universal curve of Eqs. 8-9, vectorised) and
  ``full`` (the full hereditary model, Eqs. (1)-(6), on the law's Prony series).  Each carries
  the least-squares settings that suit it (:attr:`ForwardModel.options`: the full model's own
  error, ~3e-8 at FIT_RTOL, needs a coarser difference step than (7)'s interpolant).

:func:`fit` takes impacts (:class:`~viscoimpact.measurements.read.Impacts`, or arrays through
:func:`scenes`), a forward model, a parametrisation, the parameters to fit (the rest
``fixed``) and a start, and returns a :class:`FitResult`: least squares in ln K (and ln t_i
where ``times``), covariance ``s^2 (J'J)^-1`` with ``s^2 = RSS/(n - p)`` (:func:`covariance`,
which refuses a Jacobian whose column-scaled condition number exceeds :data:`MAX_CONDITION`).
Packaging a result as a Dataset is the callers' (``measurements.dataset``,
``measurements.identify``, ``replication.br_full``), not the fit's.

A new parametrisation (for instance the weights of a Prony spectrum) plugs in with::

    register(Parametrisation(
        name="prony_weights", params=("ln_g0", "ln_g1", ...),
        law=lambda theta: Prony(...),            # a law of viscoimpact.laws
        bounds={"ln_g0": (-50.0, 50.0)},        # optional; default unbounded
        approx7=None))                           # optional vectorised (7); default per impact

``law(theta)`` returns a material of :mod:`viscoimpact.laws`; ``full`` solves its Prony series
(a :class:`~viscoimpact.laws.Prony` itself, or ``law.prony(...)`` over the impacts' durations),
and ``approx7`` calls the parametrisation's vectorised ``approx7(theta, imp, nu)`` when it
has one, else :func:`viscoimpact.ladder.impact_approx7` impact by impact on
``law.approx7_moduli()``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from .. import universal
from ..hereditary_fast import solve_hereditary_fast_batch
from ..ladder import SPAN_ABOVE, SPAN_BELOW, impact_approx7
from ..laws import PER_DECADE, ConstantLaw, Eq10Law, Prony
from ..scales import similarity_parameter
from .read import Impacts, MeasurementsError

#: condition number of the column-scaled Jacobian beyond which a fit counts as not identifiable
MAX_CONDITION = 1e8
#: local tolerance of the fast solver in the full model's fits (~3e-8 in K, t_i: below any
#: data error)
FIT_RTOL = 1e-6
#: the C (Pa) at which a law known only through T C^(2/5) is evaluated (K does not depend on it)
C_REF = 1.0e6
#: s range of the universal interpolant (K and tau_i to 1e-11), where (7)'s roots lie
S_LO, S_HI = 1e-6, 1e6
#: bounds of q in the fits of Eq. (10)
Q_BOUNDS = (0.02, 0.98)
#: seconds between the progress lines of a fit (:func:`reporting`)
PROGRESS_SECONDS = 2.0
_PROGRESS: ContextVar[Callable[[str], object] | None] = ContextVar("viscoimpact_fit_progress",
                                                                   default=None)


@contextmanager
def reporting(say: Callable[[str], object]) -> Iterator[None]:
    """Within the block, every :func:`fit` that runs longer than :data:`PROGRESS_SECONDS`
    tells ``say`` a line (evaluations, seconds, cost) every PROGRESS_SECONDS."""
    token = _PROGRESS.set(say)
    try:
        yield
    finally:
        _PROGRESS.reset(token)


# --- covariance and identifiability -------------------------------------------------------


def covariance(J: np.ndarray, fun: np.ndarray, dof: int,
               not_identifiable: Callable[[float], str],
               s2: float | None = None) -> tuple[np.ndarray, float, float]:
    """Covariance ``s^2 (J'J)^{-1}`` of a least-squares fit (``s^2 = RSS/dof`` unless given:
    1 for residuals already divided by known standard deviations), its ``s^2`` and the
    condition number of the column-scaled Jacobian; MeasurementsError with
    ``not_identifiable(condition)`` if that exceeds :data:`MAX_CONDITION`."""
    scale = np.linalg.norm(J, axis=0)
    cond = math.inf if np.any(scale == 0) else float(np.linalg.cond(J / scale))
    if not cond < MAX_CONDITION:
        raise MeasurementsError(not_identifiable(cond))
    if s2 is None:
        s2 = float(fun @ fun) / dof
    return s2 * np.linalg.inv(J.T @ J), s2, cond


# --- parametrisations ----------------------------------------------------------------------


@dataclass(frozen=True)
class Parametrisation:
    """How a material law is written in fit parameters.

    ``name``: its key in :data:`PARAMETRISATIONS`.  ``params``: every parameter name it knows
    (a fit takes a subset, the rest fixed).  ``law(theta)``: the material of
    :mod:`viscoimpact.laws` for a parameter dict ``theta``.  ``bounds``: (lower, upper) of
    bounded parameters.  ``approx7(theta, imp, nu)``: optional vectorised (7) at the impacts,
    a dict of arrays with at least ``K`` and ``t_i``.  ``units``: how :meth:`describe` shows a
    parameter: ``ln_X`` as X = exp(value) with its unit."""

    name: str
    params: tuple[str, ...]
    law: Callable[[Mapping[str, float]], object]
    bounds: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    approx7: Callable[[Mapping[str, float], Impacts, float], dict] | None = None
    units: Mapping[str, str] = field(default_factory=dict)

    def bounds_of(self, params: Sequence[str],
                  override: Mapping[str, tuple[float, float]] | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) arrays of ``params``: ``override``, else :attr:`bounds`, else
        unbounded."""
        b = {**self.bounds, **(override or {})}
        lb = np.array([b.get(p, (-np.inf, np.inf))[0] for p in params], float)
        ub = np.array([b.get(p, (-np.inf, np.inf))[1] for p in params], float)
        return lb, ub

    def describe(self, theta: Mapping[str, float]) -> str:
        """``theta`` in physical terms (``T = 0.0015 s, q = 0.36, ...``)."""
        out = []
        for k, v in theta.items():
            if k.startswith("ln_") and k in self.units:
                out.append(f"{k[3:]} = {math.exp(v):.6g}{self.units[k]}")
            else:
                out.append(f"{k} = {v:.6g}")
        return ", ".join(out)


PARAMETRISATIONS: dict[str, Parametrisation] = {}


def register(par: Parametrisation) -> Parametrisation:
    """Add ``par`` to :data:`PARAMETRISATIONS` (under ``par.name``) and return it."""
    if not par.params:
        raise ValueError(f"parametrisation {par.name!r}: no parameters")
    PARAMETRISATIONS[par.name] = par
    return par


def _constant_law(theta: Mapping[str, float]) -> ConstantLaw:
    if "ln_P" in theta:  # eta_i/G_i^(3/5) alone: K is that of G_i = 1 Pa
        return ConstantLaw(1.0, math.exp(theta["ln_P"]))
    return ConstantLaw(math.exp(theta["ln_G"]), math.exp(theta["ln_eta"]))


def _constant_approx7(theta: Mapping[str, float], imp: Impacts, nu: float) -> dict:
    """(7) for constant moduli, exact (Eqs. 8-9): s from the similarity parameter, t_i of
    Eq. (14)."""
    law = _constant_law(theta)
    G, eta = law.G, law.eta
    X = imp.mass_speed
    s = np.clip(similarity_parameter(G, eta, imp.ball_radius_m, imp.speed_m_s, nu,
                                     M=imp.ball_mass_kg), S_LO, S_HI)
    tau = universal.tau_i_of_s(s)
    t = tau * (3.0 * (1.0 - nu) / (8.0 * G)) ** 0.4 * X
    return {"s": s, "beta": s / tau, "K": universal.k_of_s(s), "t_i": t,
            "G_i": np.full(X.shape, G), "eta_i": np.full(X.shape, eta)}


def law_of(theta: Mapping[str, float], dashpot: bool = True) -> Eq10Law:
    """The Eq. (10) law of a parameter set (``q`` and ``ln_T``, ``ln_C``, or ``ln_TC25`` alone:
    then C = :data:`C_REF`, T = T C^(2/5)/C_REF^(2/5), which gives the same K)."""
    q = float(theta["q"])
    if "ln_T" in theta and "ln_C" in theta:
        return Eq10Law(math.exp(theta["ln_T"]), q, math.exp(theta["ln_C"]), dashpot)
    return Eq10Law(math.exp(theta["ln_TC25"]) / C_REF**0.4, q, C_REF, dashpot)


def eq10_root(lnX: np.ndarray, q: float, L: float, nu: float) -> np.ndarray:
    """ln s solving the self-consistent duration of Eq. (14) under Eq. (10), ln X(s) = ln X
    (``L = ln(T C^(2/5))``), in [ln S_LO, ln S_HI]: :func:`viscoimpact.universal.monotone_root`
    (the ends where no root lies inside)."""
    c = 0.4 * math.log(8.0 / (3.0 * (1.0 - nu)))

    def minus_lnx(ls):  # ln X falls with s: its negative rises
        s = np.exp(ls)
        tau = universal.tau_i_of_s(s)
        lb = ls - np.log(tau)
        return -(L + c - lb / q - np.log(tau) + 0.4 * (1.0 - q) / q * np.log1p(np.exp(lb)))

    lo, hi = math.log(S_LO), math.log(S_HI)
    y = -np.asarray(lnX, float)
    ends = minus_lnx(np.array([lo, hi]))
    out = np.where(y <= ends[0], lo, hi)
    inside = (y > ends[0]) & (y < ends[1])
    if np.any(inside):
        out[inside] = universal.monotone_root(minus_lnx, y[inside], lo, hi)
    return out


def _eq10_approx7(theta: Mapping[str, float], imp: Impacts, nu: float) -> dict:
    """(7) under Eq. (10): the self-consistent s of Eq. (14) (:func:`eq10_root`), then K(s),
    t_i = T beta^(-1/q), G_i and eta_i of Eq. (10) there."""
    q = theta["q"]
    L = theta["ln_TC25"] if "ln_TC25" in theta else theta["ln_T"] + 0.4 * theta["ln_C"]
    s = np.exp(eq10_root(np.log(imp.mass_speed), q, L, nu))
    tau = universal.tau_i_of_s(s)
    beta = s / tau
    lnT = theta.get("ln_T", L)  # without T, t_i is that of T = T C^(2/5) (unused)
    t = np.exp(lnT - np.log(beta) / q)
    Gr = math.exp((L - lnT) / 0.4) if "ln_TC25" not in theta else 1.0
    G = Gr * (1.0 + beta) ** ((1.0 - q) / q)
    return {"s": s, "beta": beta, "K": universal.k_of_s(s), "t_i": t, "G_i": G,
            "eta_i": beta * G * t}


_EQ10_UNITS = {"ln_T": " s", "ln_C": " Pa", "ln_TC25": " s Pa^(2/5)"}
register(Parametrisation("constant", ("ln_G", "ln_eta", "ln_P"), _constant_law,
                         approx7=_constant_approx7,
                         units={"ln_G": " Pa", "ln_eta": " Pa s", "ln_P": " Pa^(2/5) s"}))
register(Parametrisation("eq10", ("q", "ln_T", "ln_C", "ln_TC25"), law_of,
                         bounds={"q": Q_BOUNDS}, approx7=_eq10_approx7, units=_EQ10_UNITS))
register(Parametrisation("eq10_no_dashpot", ("q", "ln_T", "ln_C", "ln_TC25"),
                         lambda theta: law_of(theta, dashpot=False), bounds={"q": Q_BOUNDS},
                         units=_EQ10_UNITS))


# --- forward models ------------------------------------------------------------------------


@dataclass(frozen=True)
class ForwardModel:
    """What predicts the impacts: ``evaluate(par, theta, imp, nu, **settings)`` returns a dict
    of arrays over the impacts with at least ``K`` and ``t_i`` (s); ``options``: the keyword
    arguments of scipy's ``least_squares`` that fits through it take by default."""

    name: str
    evaluate: Callable[..., dict]
    options: Mapping[str, object]
    doc: str = ""


FORWARD_MODELS: dict[str, ForwardModel] = {}


def _approx7(par: Parametrisation, theta: Mapping[str, float], imp: Impacts, nu: float,
             **_settings) -> dict:
    if par.approx7 is not None:
        return par.approx7(theta, imp, nu)
    law = par.law(theta)
    rows = [impact_approx7(*law.approx7_moduli(), float(m), float(r), float(u), nu)
            for m, r, u in zip(imp.ball_mass_kg, imp.ball_radius_m, imp.speed_m_s,
                               strict=True)]
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


def as_prony(law, t_range: tuple[float, float]) -> Prony:
    """The Prony series the full model solves for ``law``: the series itself, or the law's
    discretisation at PER_DECADE modes per decade over ``t_range`` (s) widened by
    SPAN_BELOW, SPAN_ABOVE."""
    if isinstance(law, Prony):
        return law
    return law.prony(SPAN_BELOW * t_range[0], SPAN_ABOVE * t_range[1], PER_DECADE)


def full_model(law, diameter, density, speed, nu: float, t_range: tuple[float, float],
               rtol: float = FIT_RTOL) -> tuple[np.ndarray, np.ndarray]:
    """K and t_i (s) of the full hereditary model, Eqs. (1)-(6), for ``law`` (a law of
    :mod:`viscoimpact.laws` with a Prony series) at each impact of a ball of ``diameter`` m and
    ``density`` kg/m^3 at ``speed`` m/s (:func:`viscoimpact.solve_hereditary_fast_batch`, local
    tolerance ``rtol``); the series covers ``t_range`` (s) (:func:`as_prony`)."""
    from ..scales import sphere_mass

    R = np.asarray(diameter, float) / 2
    M = sphere_mass(R, np.asarray(density, float))
    b = solve_hereditary_fast_batch(as_prony(law, t_range), M, R, np.asarray(speed, float), nu,
                                    rtol=rtol)
    return b.K, b.t_i


def _full(par: Parametrisation, theta: Mapping[str, float], imp: Impacts, nu: float,
          t_range: tuple[float, float], rtol: float = FIT_RTOL) -> dict:
    law = par.law(theta)
    if isinstance(law, ConstantLaw):  # a spring and a dashpot: (7) is the full model
        return _approx7(par, theta, imp, nu)
    K, t = full_model(law, imp.ball_diameter_m, imp.ball_density_kg_m3, imp.speed_m_s, nu,
                      t_range, rtol)
    return {"K": K, "t_i": t}


FORWARD_MODELS["approx7"] = ForwardModel(
    "approx7", _approx7,
    {"x_scale": "jac", "xtol": 1e-12, "ftol": 1e-12, "gtol": 1e-12, "max_nfev": 2000,
     "diff_step": 1e-7},
    "approximation (7) and the universal curve K(s), tau_i(1, s) (interpolant, <= 1e-11)")
FORWARD_MODELS["full"] = ForwardModel(
    "full", _full,
    {"x_scale": "jac", "xtol": 1e-10, "ftol": 1e-10, "gtol": 1e-10, "max_nfev": 60,
     "diff_step": 1e-4},
    "the full hereditary model, Eqs. (1)-(6), solve_hereditary_fast_batch at rtol FIT_RTOL; "
    "relative difference step 1e-4 (the solver's own error, ~3e-8, would be differenced at "
    "sqrt(eps))")


# --- the driver ----------------------------------------------------------------------------


def _per_impact(attr: str, timed: bool, doc: str) -> property:
    """A FitResult property: the rows of ``attr`` (``jac``, ``fun``) of ln K (ln t_i if
    ``timed``) spread over the impacts (0 where none)."""
    return property(lambda self: self._rows(getattr(self, attr), timed), doc=doc)


@dataclass(frozen=True)
class FitResult:
    """A least-squares fit of :func:`fit`.

    ``params`` (fitted, in order) and their values ``x``; ``theta``: every parameter with the
    fixed ones; ``cov``: covariance of ``x``; ``values``: the forward model at the solution
    (``K``, ``t_i``, ... over every impact); ``use``/``timed``: the impacts whose ln K / ln t_i
    entered; ``jac``, ``fun``: Jacobian and residuals (rows: ln K of ``use``, then ln t_i of
    ``timed``); ``residual_sd`` = sqrt(s^2); ``dof`` = rows - params; ``condition``: of the
    column-scaled Jacobian; scipy's ``nfev``, ``njev``, ``cost``, ``status``, ``message``;
    ``seconds`` of the iteration."""

    model: str
    parametrisation: str
    params: tuple[str, ...]
    x: np.ndarray
    theta: dict[str, float]
    cov: np.ndarray
    values: dict[str, np.ndarray]
    use: np.ndarray
    timed: np.ndarray
    jac: np.ndarray
    fun: np.ndarray
    residual_sd: float
    dof: int
    n_obs: int
    condition: float
    nfev: int
    njev: int
    cost: float
    status: int
    message: str
    seconds: float
    #: the parametrisation itself (None: look ``parametrisation`` up in the registry)
    par: Parametrisation | None = field(default=None, repr=False, compare=False)

    @property
    def law(self):
        """The fitted material (:mod:`viscoimpact.laws`)."""
        par = self.par if self.par is not None else PARAMETRISATIONS[self.parametrisation]
        return par.law(self.theta)

    @property
    def K(self) -> np.ndarray:
        """K of the forward model at the solution, every impact."""
        return self.values["K"]

    @property
    def t_i(self) -> np.ndarray:
        """t_i (s) of the forward model at the solution, every impact."""
        return self.values["t_i"]

    def _rows(self, a: np.ndarray, timed: bool) -> np.ndarray:
        n_use = int(self.use.sum())
        mask = self.timed if timed else self.use
        out = np.zeros((mask.size, *a.shape[1:]))
        out[mask] = a[n_use:] if timed else a[:n_use]
        return out

    jac_lnK = _per_impact("jac", False, "Jacobian of ln K per impact (impact x parameter; 0: "
                          "impact not fitted).")
    jac_lnt = _per_impact("jac", True, "Jacobian of ln t_i per impact (0: no contact time "
                          "fitted).")
    res_lnK = _per_impact("fun", False, "Residual ln K_model - ln K per impact (0: not fitted).")
    res_lnt = _per_impact("fun", True, "Residual ln t_model - ln t_i per impact (0: not "
                          "fitted).")

    @property
    def stderr(self) -> dict[str, float]:
        """Standard errors of the fitted parameters, by name."""
        return dict(zip(self.params, np.sqrt(np.diag(self.cov)).tolist(), strict=True))


def _reporting(resid: Callable[[np.ndarray], np.ndarray], what: str,
               start: float) -> Callable[[np.ndarray], np.ndarray]:
    """``resid`` telling the :func:`reporting` callable, if any, a line every
    PROGRESS_SECONDS (evaluations, seconds, cost)."""
    say = _PROGRESS.get()
    if say is None:
        return resid
    count = {"n": 0, "next": start + PROGRESS_SECONDS}

    def wrapped(x):
        r = resid(x)
        count["n"] += 1
        now = time.perf_counter()
        if now >= count["next"]:
            say(f"{what}: {count['n']} evaluations, {now - start:.1f} s, cost "
                f"{0.5 * float(r @ r):.4g}")
            count["next"] = now + PROGRESS_SECONDS
        return r

    return wrapped


def _judged(res, par: Parametrisation, model: str, params: tuple[str, ...], bounds, known_sigma,
            where: str, not_identifiable: str, bound_hint: str, bound_margin: float, last: str,
            error: type[Exception]) -> tuple[np.ndarray, float, float]:
    """:func:`covariance` of a fit that converged (else ``error``), with a degree of freedom
    left and identifiable parameters, none within ``bound_margin`` of its bound;
    MeasurementsError naming the model, the parametrisation and the last iterate otherwise."""
    if not res.success:
        raise error(f"{where}: the {model} fit of {par.name} did not converge in {res.nfev} "
                    f"evaluations ({res.message}); last iterate {last}; no result written")
    m, p = res.jac.shape
    if m - p <= 0:
        raise MeasurementsError(f"{where}: {m} data for {p} parameters {tuple(params)}: no "
                                "degree of freedom left for the errors")
    out = covariance(res.jac, res.fun, m - p, lambda c: (
        f"{where}: the parameters {params} are not identifiable through the {model} model "
        f"from these impacts (condition number {c:.3g} of the fit's Jacobian)"
        + (f": {not_identifiable}" if not_identifiable else "")),
        s2=1.0 if known_sigma else None)
    for i, name in enumerate(params):
        lo, hi, x = (float(v[i]) for v in (*bounds, res.x))
        if (np.isfinite(lo) and x <= lo + bound_margin) or \
                (np.isfinite(hi) and x >= hi - bound_margin):
            raise MeasurementsError(
                f"{where}: the {model} fit runs to {name} = {x:.3g} at the bound ({lo:g}, "
                f"{hi:g}): these impacts do not follow the {par.name} law"
                + (f"; {bound_hint}" if bound_hint else "") + f"; last iterate {last}")
    return out


def _resolve(model: str, parametrisation: str | Parametrisation,
             params: Sequence[str]) -> tuple[Parametrisation, ForwardModel, tuple[str, ...]]:
    """The registry entries of a fit and its parameters, checked (ValueError naming them)."""
    if model not in FORWARD_MODELS:
        raise ValueError(f"model must be one of {', '.join(FORWARD_MODELS)}; got {model!r}")
    if isinstance(parametrisation, str) and parametrisation not in PARAMETRISATIONS:
        raise ValueError(f"parametrisation must be one of {', '.join(PARAMETRISATIONS)}; got "
                         f"{parametrisation!r}")
    par = PARAMETRISATIONS[parametrisation] if isinstance(parametrisation, str) \
        else parametrisation
    params = tuple(params)
    if not params or set(params) - set(par.params):
        raise ValueError(f"params must be parameters of {par.name} {par.params}; got {params}")
    return par, FORWARD_MODELS[model], params


def fit(imp: Impacts, nu: float, model: str, parametrisation: str | Parametrisation,
        params: Sequence[str], x0: Sequence[float], *, fixed: Mapping[str, float] | None = None,
        use: np.ndarray | None = None, times: bool = True,
        weights: tuple[float, float] = (1.0, 1.0), known_sigma: bool = False,
        bounds: Mapping[str, tuple[float, float]] | None = None,
        settings: Mapping[str, object] | None = None,
        options: Mapping[str, object] | None = None, where: str | None = None,
        not_identifiable: str = "", bound_hint: str = "", bound_margin: float = 0.0,
        error: type[Exception] = MeasurementsError) -> FitResult:
    """Fit ``params`` of a parametrisation to impacts through a forward model.

    Parameters
    ----------
    imp, nu : Impacts, float
        The impacts (:func:`viscoimpact.read_impacts` or :func:`scenes`); Poisson ratio.
    model, parametrisation : str
        Keys of :data:`FORWARD_MODELS` and :data:`PARAMETRISATIONS` (or a Parametrisation).
    params, x0 : sequence
        Names of the fitted parameters and their start; ``fixed``: values of the others.
    use, times : bool array (default all), bool
        Impacts whose ln K enters; fit ln t_i beside it where they have a contact time.
    weights, known_sigma : (w_K, w_t), bool
        Factors (1/sigma) of the ln K and ln t_i residuals; ``known_sigma``: s^2 = 1.
    bounds, settings, options : mapping, optional
        (lower, upper) of parameters over the parametrisation's; keyword arguments of the
        forward model (``full``: ``t_range`` s, ``rtol``); scipy ``least_squares`` keywords
        over :attr:`ForwardModel.options`.
    where, not_identifiable, bound_hint, bound_margin
        Prefix of the errors (default the impacts' path); hints appended to the
        not-identifiable and at-a-bound errors; a bounded parameter within ``bound_margin``
        of its bound counts as at it.
    error : exception class
        Raised when the iteration does not converge (RuntimeError for the library's
        :func:`viscoimpact.fit_full.fit_eq10_full`).

    Returns
    -------
    FitResult

    Raises
    ------
    MeasurementsError
        The forward model refuses an iterate, no degree of freedom is left, the parameters
        are not identifiable (condition > :data:`MAX_CONDITION`) or one ends at its bound.
    """
    par, fm, params = _resolve(model, parametrisation, params)
    where = str(imp.path) if where is None else where
    fixed, settings = dict(fixed or {}), dict(settings or {})
    use = np.ones(imp.n, bool) if use is None else np.asarray(use, bool)
    timed = imp.has_time & use if times else np.zeros(imp.n, bool)
    lnK, lnt = np.log(imp.K), np.log(np.where(timed, imp.contact_time_s, 1.0))
    wK, wt = (float(w) for w in weights)

    def theta(x) -> dict[str, float]:
        return {**dict(zip(params, (float(v) for v in x), strict=True)), **fixed}

    def resid(x):
        m = fm.evaluate(par, theta(x), imp, nu, **settings)
        return np.concatenate([wK * (np.log(m["K"]) - lnK)[use],
                               wt * (np.log(m["t_i"]) - lnt)[timed]])

    lb, ub = par.bounds_of(params, bounds)
    start = time.perf_counter()
    try:
        res = least_squares(_reporting(resid, f"{where}: {model} fit of {par.name} "
                                              f"({imp.n} impacts)", start),
                            np.asarray(x0, float), bounds=(lb, ub),
                            **{**fm.options, **(options or {})})
    except ValueError as err:  # the forward model refused an iterate (e.g. a modulus overflow)
        raise MeasurementsError(f"{where}: the {model} fit failed: {err}") from None
    seconds = time.perf_counter() - start
    cov, s2, cond = _judged(res, par, model, params, (lb, ub), known_sigma, where,
                            not_identifiable, bound_hint, bound_margin,
                            par.describe(theta(res.x)), error)
    values = fm.evaluate(par, theta(res.x), imp, nu, **settings)
    m, p = res.jac.shape
    return FitResult(fm.name, par.name, params, res.x.copy(), theta(res.x), cov, values, use,
                     timed, res.jac, res.fun, math.sqrt(s2), m - p, m, cond, int(res.nfev),
                     int(res.njev or 0), float(res.cost), int(res.status), str(res.message),
                     seconds, par)


def scenes(diameter, density, speed, K, t_i=None, path: str = "<arrays>") -> Impacts:
    """Impacts from arrays (SI: ball diameter m, density kg/m^3, speed m/s, K, optional
    contact time s; NaN where none), for :func:`fit` without a file.  ``density`` may be one
    number for all."""
    d = np.atleast_1d(np.asarray(diameter, float))
    n = d.size
    t = np.full(n, np.nan) if t_i is None else np.atleast_1d(np.asarray(t_i, float))
    return Impacts(path=path, line=np.arange(1, n + 1), ball_diameter_m=d,
                   ball_density_kg_m3=np.broadcast_to(np.asarray(density, float), (n,)).copy(),
                   speed_m_s=np.atleast_1d(np.asarray(speed, float)), contact_time_s=t,
                   K=np.atleast_1d(np.asarray(K, float)), restitution_source="K",
                   synthetic=np.zeros(n, bool))
