"""Speed against accuracy: the methods one could use for Eqs. (8)-(9), side by side.

Every method returns, for points given by the paper's coefficients ``(g1, g2)``, the restitution
coefficient ``K`` and the impact duration in the universal scaling, ``tau_i(1, s) =
g1^{2/5} tau_i(g1, g2)`` (paper, text after Eq. 9), with a raw status and diagnostics:

* ``rk2``: the paper's own method, "the Runge-Kutta method of second order" with a fixed step
  in tau on Eqs. (8)-(9) as written, stage 1 ended at ``u = 0`` and stage 2 at ``y_e = 0``; the
  events are located by linear interpolation between the two steps around them, as a naive
  code would.  Heun's method (explicit trapezoid); compiled with numba so that the comparison
  measures the method, not the interpreter.
* ``rk45``, ``dop853``, ``radau``, ``lsoda``: ``scipy.integrate.solve_ivp`` on Eqs. (8)-(9) with
  terminal events ``u = 0`` (stage 1) and ``y_e = 0`` (stage 2), ``atol = ATOL_FACTOR * rtol``
  (the rebound speed is ~1e-13 at s = 1e8, so the absolute tolerance must be tiny), Radau with
  its finite-difference Jacobian.
* ``taylor``: the project's solver, :func:`viscoimpact.model.solve_impact`.
* ``interpolant``: :func:`viscoimpact.universal.k_of_s` and ``tau_i_of_s``.
* ``eq11``, ``eq12``: the paper's asymptotes for small and large s.

The right-hand sides contain ``y^{1/2}`` and ``y_e^{3/2}``; a step or a trial stage that
overshoots into ``y < 0`` must do something there.  ``guard="clamp"`` takes the root of
``max(y, 0)`` (what a careful naive code does), ``guard="nan"`` takes it of ``y`` and gets NaN
(what ``numpy.sqrt`` gives); the method names with the suffix ``_nan`` use the latter.  Every
evaluation at ``y < 0`` is counted (``negative``), whichever the guard.

Raw status (:data:`RAW_STATUS`): ``finished``; ``missed_event`` (the integration ended without
the stop it should find); ``failed`` (the integrator gave up or raised); ``dnf`` (did not
finish within the budget of steps or right-hand-side evaluations or seconds).
:func:`classify` turns it into :data:`STATUS` by comparing with a reference.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable, Sequence

import numpy as np
from numba import njit

from .peers import PEER_METHODS

#: raw outcome of one solve, before comparison with the reference
RAW_STATUS = ("finished", "missed_event", "failed", "dnf")


FINISHED, MISSED, FAILED, DNF = range(4)


#: outcome after comparison with the reference (:func:`classify`); the order is the priority
STATUS = ("ok", "inaccurate", "wrong_event", "nan", "missed_event", "failed", "dnf")


OK, INACCURATE, WRONG, NAN, S_MISSED, S_FAILED, S_DNF = range(7)


#: a stop further than this (relative) from the reference's is a wrong event, not an inaccuracy
WRONG_EVENT_REL = 0.1


#: scipy's methods as the benchmark names them
SCIPY_METHODS = {"rk45": "RK45", "dop853": "DOP853", "radau": "Radau", "lsoda": "LSODA"}



#: every method name the benchmark knows; ``<name>_nan`` is the same method with guard="nan"
METHODS = (
    "rk2", "rk2_nan", "rk45", "rk45_nan", "dop853", "dop853_nan", "radau", "radau_nan",
    "lsoda", "lsoda_nan", "taylor", "interpolant", "eq11", "eq12", *PEER_METHODS,
)


#: what each method's setting is: a step size, a tolerance, or nothing
SETTING_KIND = {
    **{m: "dt" for m in ("rk2", "rk2_nan")},
    **{m: "rtol" for m in METHODS if m.split("_")[0] in SCIPY_METHODS},
    "taylor": "rtol", "interpolant": "none", "eq11": "none", "eq12": "none",
    **{m: "rtol" for m in PEER_METHODS},
}


#: absolute tolerance of the scipy methods in units of rtol (u at detachment is ~1e-13 at
#: s = 1e8 and ~2e-7 at s = 1e4, so atol must be far below rtol for a relative error in K)
ATOL_FACTOR = 1e-6


#: end of the integration interval given to scipy: far beyond any stop (tau_i < 1e6 here)
T_END = 1e12


def paper_coefficients(s) -> tuple[np.ndarray, np.ndarray]:
    """``(g1, g2)`` with ``g1 + g2 = 1`` and ``g2 / g1^{3/5} = s``.

    The paper takes the modulus scale ``G0 = G_i + eta_i/t0`` so that ``g1 + g2 = 1`` (text
    after Eq. 12).  With ``z = ln(g2/g1)``, ``ln s = z - (2/5) ln(1 + e^z)``, whose derivative
    lies in [3/5, 1]: Newton's method from ``z = ln s`` converges in a few steps.
    """
    ls = np.log(np.asarray(s, dtype=float))
    z = ls.copy()
    for _ in range(60):
        f = z - 0.4 * np.logaddexp(0.0, z) - ls
        dz = f / (1.0 - 0.4 / (1.0 + np.exp(-z)))
        z = z - dz
        if np.all(np.abs(dz) <= 1e-15 * np.maximum(1.0, np.abs(z))):
            break
    g1 = 1.0 / (1.0 + np.exp(z))
    g2 = 1.0 / (1.0 + np.exp(-z))
    return g1, g2


def s_of(g1, g2) -> np.ndarray:
    """The single parameter ``s = g2 / g1^{3/5}`` of K (paper, after Eq. 9)."""
    return np.asarray(g2, dtype=float) / np.asarray(g1, dtype=float) ** 0.6


@njit(cache=True)
def _root(y, clamp):
    if y >= 0.0:
        return math.sqrt(y)
    return 0.0 if clamp else np.nan


@njit(cache=True)
def _rk2_rhs(stage2, g1, g2, y, u, clamp):
    """Eq. (8), ``dy = u, du = -g1 y^{3/2} - (3/2) g2 y^{1/2} u`` (stage 1), or Eq. (9),
    ``dy_e = -u - g2 y_e^{3/2}, du = g1 y_e^{3/2}`` (stage 2), and 1 if y < 0 (counted)."""
    r = _root(y, clamp)
    if stage2:
        w = y * r
        return -u - g2 * w, g1 * w, int(y < 0.0)
    return u, -g1 * y * r - 1.5 * g2 * r * u, int(y < 0.0)


@njit(cache=True)
def _rk2_stage(stage2, g1, g2, dt, tau, y, u, steps, max_steps, clamp, neg):
    """Heun steps of one stage from (tau, y, u) until its event (u = 0 in stage 1, y_e = 0 in
    stage 2), located by linear interpolation between the two steps around it.

    Returns tau, y, u at the event, the steps, the evaluations at y < 0 and a status: 0 at
    the event, 1 at a NaN (a naive loop ``while u > 0`` just stops), 3 out of steps.
    """
    while True:
        if steps >= max_steps:
            return np.nan, np.nan, np.nan, steps, neg, 3
        k1y, k1u, n1 = _rk2_rhs(stage2, g1, g2, y, u, clamp)
        yp = y + dt * k1y
        up = u + dt * k1u
        k2y, k2u, n2 = _rk2_rhs(stage2, g1, g2, yp, up, clamp)
        neg += n1 + n2
        yn = y + 0.5 * dt * (k1y + k2y)
        un = u + 0.5 * dt * (k1u + k2u)
        steps += 1
        if not (un == un and yn == yn):
            return np.nan, np.nan, np.nan, steps, neg, 1
        e, en = (y, yn) if stage2 else (u, un)
        if en <= 0.0:
            th = e / (e - en)
            return tau + th * dt, y + th * (yn - y), u + th * (un - u), steps, neg, 0
        tau, y, u = tau + dt, yn, un


@njit(cache=True)
def _rk2_one(g1, g2, dt, max_steps, clamp):
    """Heun's method on Eqs. (8)-(9) with a fixed step ``dt``; events by linear interpolation.

    Returns tau_m, y_m, tau_i, u_e, steps, raw status, evaluations at y < 0.
    """
    tau_m, y_m, _, steps, neg, st = _rk2_stage(False, g1, g2, dt, 0.0, 0.0, 1.0, 0, max_steps,
                                               clamp, 0)
    if st != 0:  # stage 1 out of steps (dnf) or at a NaN (finished, NaN results)
        return np.nan, np.nan, np.nan, np.nan, steps, DNF if st == 3 else FINISHED, neg
    tau_i, _, u_e, steps, neg, st = _rk2_stage(True, g1, g2, dt, tau_m, y_m, 0.0, steps,
                                               max_steps, clamp, neg)
    if st != 0:
        return tau_m, y_m, np.nan, np.nan, steps, DNF if st == 3 else FINISHED, neg
    return tau_m, y_m, tau_i, u_e, steps, FINISHED, neg


def solve_rk2(g1, g2, dt: float, guard: str = "clamp", max_steps: int = 10**7) -> dict:
    """The paper's fixed-step second-order Runge-Kutta (Heun) on Eqs. (8)-(9), per point."""
    return _per_point(
        lambda a, b: _rk2_one(a, b, float(dt), int(max_steps), guard == "clamp"), g1, g2
    )


class _OutOfBudget(Exception):
    pass


class _Budget:
    """Counts right-hand-side evaluations and wall time; raises once either is exhausted."""

    def __init__(self, max_nfev: int, max_seconds: float):
        self.max_nfev = max_nfev
        self.deadline = time.perf_counter() + max_seconds
        self.nfev = 0
        self.negative = 0

    def tick(self):
        self.nfev += 1
        if self.nfev > self.max_nfev or (
            self.nfev % 64 == 0 and time.perf_counter() > self.deadline
        ):
            raise _OutOfBudget


def _scipy_one(method, g1, g2, rtol, guard, max_nfev, max_seconds):
    from scipy.integrate import solve_ivp

    clamp = guard == "clamp"
    budget = _Budget(max_nfev, max_seconds)
    atol = ATOL_FACTOR * rtol
    nan = math.nan
    sqrt = math.sqrt

    def root(y):
        if y >= 0.0:
            return sqrt(y)
        budget.negative += 1
        return 0.0 if clamp else nan

    def f1(t, z):
        budget.tick()
        y, u = z[0], z[1]
        r = root(y)
        return [u, -g1 * y * r - 1.5 * g2 * r * u]

    def f2(t, z):
        budget.tick()
        ye, u = z[0], z[1]
        w = ye * root(ye)
        return [-u - g2 * w, g1 * w]

    def stop(t, z):
        return z[1]

    def detach(t, z):
        return z[0]

    stop.terminal = detach.terminal = True
    stop.direction = detach.direction = -1
    tau_m = y_m = nan
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s1 = solve_ivp(f1, (0.0, T_END), [0.0, 1.0], method=method, rtol=rtol, atol=atol,
                           events=stop)
            if s1.status == -1:
                return nan, nan, nan, nan, budget.nfev, FAILED, budget.negative
            if s1.t_events[0].size == 0:
                return nan, nan, nan, nan, budget.nfev, MISSED, budget.negative
            tau_m = float(s1.t_events[0][0])
            y_m = float(s1.y_events[0][0][0])
            # stage 2 scales: y_e <= y_m and u <= sqrt((4/5) g1 y_m^{5/2}), the rebound speed
            # if the stored elastic energy were all returned (energy balance of Eq. 9)
            scale2 = [y_m, math.sqrt(0.8 * g1 * y_m**2.5)]
            s2 = solve_ivp(f2, (tau_m, tau_m + T_END), [y_m, 0.0], method=method, rtol=rtol,
                           atol=[atol * c for c in scale2], events=detach)
    except _OutOfBudget:
        return tau_m, y_m, nan, nan, budget.nfev, DNF, budget.negative
    except (ValueError, ArithmeticError, RuntimeError):
        return tau_m, y_m, nan, nan, budget.nfev, FAILED, budget.negative
    if s2.status == -1:
        return tau_m, y_m, nan, nan, budget.nfev, FAILED, budget.negative
    if s2.t_events[0].size == 0:
        return tau_m, y_m, nan, nan, budget.nfev, MISSED, budget.negative
    return (tau_m, y_m, float(s2.t_events[0][0]), float(s2.y_events[0][0][1]), budget.nfev,
            FINISHED, budget.negative)


def solve_scipy(method: str, g1, g2, rtol: float, guard: str = "clamp",
                max_nfev: int = 200_000, max_seconds: float = 5.0) -> dict:
    """``scipy.integrate.solve_ivp`` (``method`` as scipy spells it) on Eqs. (8)-(9), per
    point, with terminal events and ``atol = ATOL_FACTOR * rtol``; each solve is bounded by
    ``max_nfev`` right-hand-side evaluations and ``max_seconds`` of wall time (-> ``dnf``)."""
    if method not in SCIPY_METHODS.values():
        raise ValueError(f"unknown scipy method {method!r}; known: {list(SCIPY_METHODS.values())}")
    return _per_point(
        lambda a, b: _scipy_one(method, a, b, float(rtol), guard, max_nfev, max_seconds), g1, g2
    )


def _per_point(solve_one: Callable, g1, g2) -> dict:
    g1 = np.atleast_1d(np.asarray(g1, dtype=float))
    g2 = np.atleast_1d(np.asarray(g2, dtype=float))
    n = g1.size
    out = {k: np.full(n, np.nan) for k in ("tau_m", "y_m", "tau_i", "u_e", "seconds")}
    out["steps"] = np.zeros(n, dtype=np.int64)
    out["raw"] = np.zeros(n, dtype=np.int8)
    out["negative"] = np.zeros(n, dtype=np.int64)
    for i in range(n):
        t0 = time.perf_counter()
        r = solve_one(g1[i], g2[i])
        out["seconds"][i] = time.perf_counter() - t0
        out["tau_m"][i], out["y_m"][i], out["tau_i"][i], out["u_e"][i] = r[:4]
        out["steps"][i], out["raw"][i], out["negative"][i] = r[4], r[5], r[6]
    return _finish(out, g1, g2)


def _finish(out: dict, g1: np.ndarray, g2: np.ndarray) -> dict:
    """K = u_e^2 and tau_i in the universal scaling tau_i(1, s) = g1^{2/5} tau_i(g1, g2)."""
    out["K"] = out["u_e"] ** 2
    out["tau_i1"] = out["tau_i"] * g1**0.4
    out["s"] = s_of(g1, g2)
    return out


def solve_taylor(g1, g2, rtol: float | None = None) -> dict:
    """The project's Taylor-series solver (:func:`viscoimpact.model.solve_impact`), per point
    (a point it rejects or where it does not converge is ``failed``)."""
    from ..model import DEFAULT_RTOL, solve_impact

    rtol = DEFAULT_RTOL if rtol is None else float(rtol)

    def one(a, b):
        try:
            r = solve_impact(a, b, rtol=rtol)
        except (ValueError, RuntimeError):
            return (np.nan,) * 4 + (0, FAILED, 0)
        return float(r.tau_m), float(r.y_m), float(r.tau_i), float(r.u_e), int(r.steps), 0, 0

    return _per_point(one, g1, g2)


def vector_method(method: str, rtol: float | None = None) -> Callable[[np.ndarray, np.ndarray],
                                                                      tuple]:
    """The vectorised call ``f(g1, g2) -> (K, tau_i(1, s))`` of ``taylor``, ``interpolant``,
    ``eq11`` or ``eq12`` (for timing a whole batch in one call)."""
    from .. import universal
    from ..asymptotics import TAU_I_ELASTIC, k_small_s, large_beta_mu
    from ..model import DEFAULT_RTOL, solve_impact

    if method == "taylor":
        tol = DEFAULT_RTOL if rtol is None else float(rtol)

        def f(g1, g2):
            r = solve_impact(g1, g2, rtol=tol)
            return r.K, r.tau_i * g1**0.4
    elif method == "interpolant":
        def f(g1, g2):
            s = s_of(g1, g2)
            return universal.k_of_s(s), universal.tau_i_of_s(s)
    elif method == "eq11":
        def f(g1, g2):
            k = k_small_s(s_of(g1, g2))
            return k, np.full(k.shape, TAU_I_ELASTIC)
    elif method == "eq12":
        def f(g1, g2):
            # (g1, g2) -> (1, s) -> mu = s^{-5/3}; tilde tau = g2^{2/3} tau at g1 = 1
            s = s_of(g1, g2)
            a = large_beta_mu(s ** (-5.0 / 3.0))
            return a["K"], a["tau_i"] * s ** (-2.0 / 3.0)
    else:
        raise ValueError(f"no vectorised form of method {method!r}")
    return f


def solve_vector(method: str, g1, g2, rtol: float | None = None) -> dict:
    """Run a vectorised method on the points (NaN where it is undefined, e.g. Eq. 11 at
    K <= 0); same output keys as the per-point methods."""
    g1 = np.atleast_1d(np.asarray(g1, dtype=float))
    g2 = np.atleast_1d(np.asarray(g2, dtype=float))
    f = vector_method(method, rtol)
    t0 = time.perf_counter()
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        k, tau1 = f(g1, g2)
    dt = time.perf_counter() - t0
    return _batch_result(g1, g2, np.asarray(k, dtype=float), np.asarray(tau1, dtype=float), dt)


def _batch_result(g1, g2, K, tau_i1, dt: float, tau_i=None, u_e=None, raw=None) -> dict:
    """The output keys of the per-point methods for a call on the whole batch that took
    ``dt`` seconds (no y_m, tau_m or step count: NaN, 0)."""
    n = g1.size
    nan = np.full(n, np.nan)
    return {
        "K": K, "tau_i1": tau_i1, "s": s_of(g1, g2), "tau_m": nan, "y_m": nan,
        "tau_i": nan if tau_i is None else tau_i, "u_e": nan if u_e is None else u_e,
        "seconds": np.full(n, dt / n), "steps": np.zeros(n, dtype=np.int64),
        "raw": np.zeros(n, dtype=np.int8) if raw is None else raw,
        "negative": np.zeros(n, dtype=np.int64),
    }


def solve_peer(method: str, g1, g2, rtol: float) -> dict:
    """A peer of :data:`PEER_METHODS` at ``rtol`` on the points, in the output format of the
    other methods (the peers do not report y_m, tau_m or a step count: NaN, 0)."""
    from . import peers

    name = PEER_METHODS[method]
    g1 = np.atleast_1d(np.asarray(g1, dtype=float))
    g2 = np.atleast_1d(np.asarray(g2, dtype=float))
    solve = {"heyoka": peers.solve_heyoka, "heyoka_batch": peers.solve_heyoka_batch,
             "lsoda": peers.solve_lsoda, "dop853": peers.solve_dop853}[name]
    if not float(rtol) >= peers.TIGHTEST[name]:
        raise ValueError(f"{method}: rtol {rtol!r} is below its tightest, "
                         f"{peers.TIGHTEST[name]:g}")
    t0 = time.perf_counter()
    r = solve(g1, g2, rtol=float(rtol))
    dt = time.perf_counter() - t0
    K, tau_i = np.asarray(r["K"], float), np.asarray(r["tau_i"], float)
    raw = np.where(np.asarray(r["status"]) == 0, FINISHED, FAILED).astype(np.int8)
    return _batch_result(g1, g2, K, tau_i * g1**0.4, dt, tau_i, np.sqrt(np.abs(K)), raw)


def peer_method_available(method: str) -> bool:
    """Whether the package of peer ``method`` (a key of :data:`PEER_METHODS`) is installed."""
    from .peers import peer_available

    return peer_available(PEER_METHODS[method])


def run_method(method: str, setting: float | None, g1, g2, max_steps: int = 10**7,
               max_nfev: int = 200_000, max_seconds: float = 5.0) -> dict:
    """Dispatch ``method`` (one of :data:`METHODS`) with its ``setting`` (step size ``dt`` for
    rk2, ``rtol`` for the scipy methods and taylor, ignored otherwise) on the points."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; known: {list(METHODS)}")
    if method in PEER_METHODS:
        return solve_peer(method, g1, g2, float(setting))
    base, _, suffix = method.partition("_")
    guard = "nan" if suffix == "nan" else "clamp"
    if base == "rk2":
        return solve_rk2(g1, g2, float(setting), guard=guard, max_steps=max_steps)
    if base in SCIPY_METHODS:
        return solve_scipy(SCIPY_METHODS[base], g1, g2, float(setting), guard=guard,
                           max_nfev=max_nfev, max_seconds=max_seconds)
    if method == "taylor":
        return solve_taylor(g1, g2, setting)
    return solve_vector(method, g1, g2)


def relative_error(x, ref) -> np.ndarray:
    """``|x - ref| / |ref|`` (NaN where x is not finite)."""
    x = np.asarray(x, dtype=float)
    ref = np.asarray(ref, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(x), np.abs(x - ref) / np.abs(ref), np.nan)


def classify(raw, err_k, err_tau, tolerance, err_y_m=None) -> np.ndarray:
    """:data:`STATUS` codes from the raw status and the relative errors against the reference.

    A finished solve is ``nan`` if K or tau_i is not finite; ``wrong_event`` if it stopped in
    the wrong state: y_m at the end of stage 1 or tau_i at detachment more than
    :data:`WRONG_EVENT_REL` away from the reference's (only for the methods that locate the
    events, those passing ``err_y_m``; tau_m itself is not used, it is ill-conditioned at large
    s where u creeps to 0); ``inaccurate`` if the error in K or tau_i exceeds ``tolerance``;
    else ``ok``.
    """
    raw = np.asarray(raw)
    err_k = np.asarray(err_k, dtype=float)
    err_tau = np.asarray(err_tau, dtype=float)
    err = np.fmax(err_k, err_tau)
    out = np.where(err > tolerance, INACCURATE, OK)
    if err_y_m is not None:
        with np.errstate(invalid="ignore"):
            wrong = (np.asarray(err_y_m) > WRONG_EVENT_REL) | (err_tau > WRONG_EVENT_REL)
        out = np.where(wrong, WRONG, out)
    out = np.where(~(np.isfinite(err_k) & np.isfinite(err_tau)), NAN, out)
    out = np.where(raw == MISSED, S_MISSED, out)
    out = np.where(raw == FAILED, S_FAILED, out)
    out = np.where(raw == DNF, S_DNF, out)
    return out.astype(np.int8)


def nominal_tolerance(method: str, setting: float | None, factor: float) -> float:
    """The error a method's setting asks for, times ``factor``: ``rtol`` for a tolerance,
    ``dt^2`` for the second-order fixed step (its nominal global error at unit time scale),
    ``INTERP_RTOL`` for the interpolant and 10 % (the paper's claim) for the asymptotes."""
    from ..universal import INTERP_RTOL

    kind = SETTING_KIND[method]
    if kind == "rtol":
        return factor * float(setting)
    if kind == "dt":
        return factor * float(setting) ** 2
    if method == "interpolant":
        return factor * INTERP_RTOL
    return 0.1


def first_reaching(errors: Sequence[float], target: float) -> int | None:
    """Index of the first setting (ordered from loose to tight) whose error is <= target."""
    for i, e in enumerate(errors):
        if np.isfinite(e) and e <= target:
            return i
    return None


class Progress:
    """Progress lines for a long loop: one log line at most every ``every`` seconds, and one
    at the end."""

    def __init__(self, log, total: int, what: str, every: float = 10.0):
        self.log, self.total, self.what, self.every = log, total, what, every
        self.t0 = self.last = time.perf_counter()
        self.done = 0

    def step(self, n: int = 1, note: str = ""):
        self.done += n
        now = time.perf_counter()
        if self.log is not None and (now - self.last >= self.every or self.done >= self.total):
            self.last = now
            width = 30
            fill = int(width * self.done / max(self.total, 1))
            self.log.info("%s [%s%s] %d/%d, %.1f s%s", self.what, "#" * fill, "." * (width - fill),
                          self.done, self.total, now - self.t0, f" ({note})" if note else "")
