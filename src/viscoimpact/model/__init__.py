"""The two-stage impact solver of Eqs. (8)-(9).

Dimensionless problem (paper, Eqs. 8-9), u the speed, y the displacement, y_e = x^2 the squared
contact radius:

* stage 1 (loading, ``0 <= tau <= tau_m``), Eq. (8)::

      du/dtau = -g1 y^{3/2} - (3/2) g2 y^{1/2} u,   dy/dtau = u,   u(0) = 1, y(0) = 0,

  ending at ``u = 0`` (``tau = tau_m``, ``y = y_m``);
* stage 2 (unloading, ``tau > tau_m``), Eq. (9)::

      du/dtau = g1 y_e^{3/2},   dy_e/dtau = -u - g2 y_e^{3/2},   u(tau_m) = 0, y_e(tau_m) = y_m,

  ending at detachment ``y_e = 0`` (``tau = tau_i``); the restitution coefficient is
  ``K = u^2`` there and ``beta = g2 / (g1 tau_i)``.

How the singular ends are handled
---------------------------------
The right-hand sides carry ``y^{1/2}`` at ``tau = 0`` and ``y_e^{3/2}`` at detachment, which drop
the order of any Runge-Kutta method and let steps wander into ``y < 0``.  With the contact radius
``p = sqrt(y)`` (stage 1) or ``p = sqrt(y_e)`` (stage 2) and the new time ``dtau = 2 p dsigma``
both stages become *polynomial* systems, regular at both ends::

    stage 1:  dp/dsigma = u,            du/dsigma = -2 g1 p^4 - 3 g2 p^2 u,   dtau/dsigma = 2 p
    stage 2:  dp/dsigma = -u - g2 p^3,  du/dsigma = 2 g1 p^4,                 dtau/dsigma = 2 p

starting from ``p = 0, u = 1`` (stage 1) and ``p = sqrt(y_m), u = 0`` (stage 2).  They are
integrated by the Taylor-series method: the Taylor coefficients of a polynomial right-hand side
follow exactly from Cauchy-product recurrences, so there are no method coefficients to get wrong,
the order is high (``ORDER``) and each step carries its own polynomial dense output.  The step
size follows Jorba & Zou (Exp. Math. 14, 2005) from the last five coefficients of every
component (five, because with g2 = 0 the series are lacunary with period 5), each relative to
its own size in the step, so that even ``u ~ 1e-10`` at large viscosity keeps full relative
accuracy.  Both events are roots of a step's Taylor polynomial (``u(sigma) = 0`` and
``p(sigma) = 0``, each monotone in its stage), found by safeguarded Newton iteration on that
polynomial, so the solver lands *on* each event rather than interpolating across it.

Many points at once
-------------------
:func:`solve_impact` runs this method on ``NL`` points in lockstep, one per SIMD lane
(:mod:`viscoimpact.simd` emits the row arithmetic as LLVM vector instructions): both stages are
written as one polynomial system with per-lane coefficients, every lane keeps its own point,
stage, state and expansion scale, and a lane whose point is done takes the next one, so no
lane waits for another.  The step rule is the same Jorba-Zou rule (sizes refined once, its
logarithms to ~1e-3, well inside its safety factor), the events the same polynomial roots.  A
point's result does not depend on the batch it is solved in: every lane performs the same
floating-point operations, so :func:`trajectory` samples the very steps of
:func:`solve_impact` (the same lanes on one point), and :mod:`viscoimpact.kelvin_voigt` builds
its unloading from the same pieces on one lane (coefficients, step rule, Horner, roots).
Every loop is bounded: a point that finds no step size or takes
more than ``MAX_STEPS`` steps in a stage raises RuntimeError.

Where the code runs: the kernels are numba functions (:mod:`viscoimpact.model.kernels`,
constants in :mod:`viscoimpact.model.constants`).  :func:`solve_impact` calls the SIMD lanes as
native code loaded without importing numba (:mod:`viscoimpact.model.native`: a fresh process
solves in ~0.5 s instead of ~2 s), and numba's own compiled kernel where that object cannot be
built or loaded; both give the same bits.

Limits: ``g2 = 0`` is Hertz's elastic impact (``K = 1``); ``g1 = 0`` has no elastic force: the
particle creeps to rest and never rebounds (``K = 0``, ``tau_m = tau_i = inf``,
``y_m = g2^{-2/3}`` from the first integral ``u = 1 - g2 y^{3/2}``, ``beta = inf``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import bounded
from .constants import (  # noqa: F401 - the solver's constants, public here as before
    _MAXSTEPS,
    _OK,
    _STATUS,
    DEFAULT_RTOL,
    MAX_STEPS,
    NL,
    NL_SMALL,
    ORDER,
    S_MAX,
)

#: how the solver works, for the provenance attributes of the results
SOLVER = (
    f"viscoimpact.solve_impact: Taylor series of order {ORDER} in the contact radius "
    "p = sqrt(y) and time dtau = 2 p dsigma (polynomial right-hand sides), Jorba-Zou step "
    "control per component, 16 points in SIMD lanes, events u = 0 and y_e = 0 as roots of the "
    "step polynomial"
)




@dataclass(frozen=True)
class ImpactResult:
    """Solution of Eqs. (8)-(9) for broadcast (g1, g2); all fields are numpy arrays or floats.

    ``tau_m``, ``y_m``: time and displacement at the end of stage 1 (u = 0);
    ``tau_i``: dimensionless impact duration (y_e = 0); ``u_e``: rebound speed;
    ``K = u_e**2``: restitution coefficient (kinetic-energy ratio); ``beta = g2/(g1 tau_i)``;
    ``s = g2/g1**(3/5)``: the single parameter K depends on; ``steps``: Taylor steps taken.
    """

    g1: np.ndarray
    g2: np.ndarray
    s: np.ndarray
    tau_m: np.ndarray
    y_m: np.ndarray
    tau_i: np.ndarray
    u_e: np.ndarray
    K: np.ndarray
    beta: np.ndarray
    steps: np.ndarray


#: how far above 1 rounding may push the rebound speed u_e (then clipped to 1: K <= 1)
U_E_ROUNDING = 1e-12


def _check_array(name: str, x) -> np.ndarray:
    """``x`` as a float array: real (no complex, datetime, string, bool, masked), finite and
    >= 0 (:func:`viscoimpact.checks.bounded`)."""
    return bounded(name, x, 0.0, index="flat")


def _run_batch(g1, g2, eps, tau_m, y_m, tau_i, u_end, steps, status) -> None:
    """The SIMD lanes on every point: the native object where it loads (no numba import,
    :mod:`viscoimpact.model.native`), else numba's ``_solve_batch`` (the same code)."""
    from . import native

    kern = native.kernel()
    if kern is not None and kern.solve(g1, g2, eps, ORDER, MAX_STEPS, tau_m, y_m, tau_i,
                                       u_end, steps, status):
        return
    from numba import get_num_threads

    from .kernels import _solve_batch

    _solve_batch(g1, g2, eps, ORDER, MAX_STEPS, tau_m, y_m, tau_i, u_end, steps, status,
                 get_num_threads())


def solve_impact(g1, g2, rtol: float = DEFAULT_RTOL) -> ImpactResult:
    """Solve the two-stage impact, Eqs. (8)-(9), for ``g1 = G_i/G_0``, ``g2 = eta_i/(G_0 t_0)``.

    ``g1`` and ``g2`` are floats or arrays, broadcast together.  ``rtol`` is the local relative
    tolerance of a Taylor step (see the module docstring); the default gives a global relative
    error below 1e-12 in K and tau_i for s = g2/g1^{3/5} in [1e-6, 1e6] (tested against an
    independent 30-digit reference).  Returns an :class:`ImpactResult`; scalars in give 0-d
    arrays out.  Raises ValueError for NaN, infinite or negative input, naming the argument.
    """
    a1 = _check_array("g1", g1)
    a2 = _check_array("g2", g2)
    if not (isinstance(rtol, float | int) and 1e-16 <= float(rtol) < 1e-2):
        raise ValueError(f"rtol must be a number in [1e-16, 1e-2); got {rtol!r}")
    b1, b2 = np.broadcast_arrays(a1, a2)
    both0 = (b1 == 0) & (b2 == 0)
    if np.any(both0):
        raise ValueError("g1 and g2 are both zero: no contact force, the particle never stops")
    with np.errstate(divide="ignore", over="ignore"):
        big = (b1 > 0) & (b2 > S_MAX * b1**0.6)
    if np.any(big):
        j = np.flatnonzero(big.ravel())[0]
        raise ValueError(
            f"s = g2/g1^(3/5) must not exceed {S_MAX:g} (K < 1e-100: use Eq. 12); got g1="
            f"{b1.ravel()[j]!r}, g2={b2.ravel()[j]!r}"
        )
    shape = b1.shape
    f1 = np.ascontiguousarray(b1, dtype=float).ravel()
    f2 = np.ascontiguousarray(b2, dtype=float).ravel()
    m = f1.size
    tau_m = np.empty(m)
    y_m = np.empty(m)
    tau_i = np.empty(m)
    u_end = np.empty(m)
    steps = np.zeros(m, dtype=np.int64)
    status = np.zeros(m, dtype=np.int64)
    live = f1 > 0
    idx = np.flatnonzero(live)
    if idx.size:
        out = [np.empty(idx.size) for _ in range(4)]
        st = np.zeros(idx.size, dtype=np.int64)
        stat = np.zeros(idx.size, dtype=np.int64)
        _run_batch(f1[idx], f2[idx], float(rtol), *out, st, stat)
        tau_m[idx], y_m[idx], tau_i[idx], u_end[idx] = out
        steps[idx] = st
        status[idx] = stat
    dead = ~live  # g1 = 0: purely viscous, stage 1 never ends (u decays to 0 only as tau -> inf)
    tau_m[dead] = np.inf
    tau_i[dead] = np.inf
    u_end[dead] = 0.0
    with np.errstate(divide="ignore"):
        y_m[dead] = f2[dead] ** (-2.0 / 3.0)
    if np.any(status != _OK):
        j = int(np.flatnonzero(status != _OK)[0])
        raise RuntimeError(
            f"solve_impact did not converge for g1={f1[j]!r}, g2={f2[j]!r} "
            f"({_STATUS[int(status[j])]} after {int(steps[j])} steps)"
        )
    # the exact rebound speed is at most the impact speed (the contact force does work >= 0
    # over the impact: K <= 1); at g1 near the top of the double range the Taylor sums round
    # it a few ulp above 1 (u_e = 1 + 4e-16 at g1 = 1.8e308): clip that, refuse more
    over = u_end > 1.0 + U_E_ROUNDING
    if np.any(over):
        j = int(np.flatnonzero(over)[0])
        raise RuntimeError(f"solve_impact: rebound speed u_e = {u_end[j]!r} > 1 at g1={f1[j]!r}, "
                           f"g2={f2[j]!r}: more than rounding (report this)")
    np.minimum(u_end, 1.0, out=u_end)
    K = u_end * u_end
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(f1 > 0, f2 / np.where(f1 > 0, f1, 1.0) ** 0.6, np.inf)
        beta = np.where(f1 > 0, f2 / (np.where(f1 > 0, f1, 1.0) * tau_i), np.inf)

    def r(x):
        return x.reshape(shape)

    return ImpactResult(
        g1=r(f1), g2=r(f2), s=r(s), tau_m=r(tau_m), y_m=r(y_m), tau_i=r(tau_i),
        u_e=r(u_end), K=r(K), beta=r(beta), steps=r(steps),
    )


def trajectory(g1: float, g2: float, nodes: int = 12, rtol: float = DEFAULT_RTOL) -> dict:
    """The solution of Eqs. (8)-(9) along the path, at ``nodes`` Gauss-Legendre points per step
    of :func:`solve_impact`'s own solution of (g1, g2) (the same lane kernel on one point).

    Returns arrays over the samples: ``sigma`` (regularised time, dtau = 2 p dsigma) and the
    Gauss ``weight`` in sigma (so ``sum(weight * f)`` integrates f dsigma over the impact to
    the order of the steps), ``tau``, ``x`` = p (contact radius a/a0 = sqrt(y), or sqrt(y_e) in
    stage 2), ``u``, ``y`` (displacement: y = p^2 in stage 1, y = y_e + (g2/g1) u in stage 2,
    Eq. 9), ``stage`` (1 or 2); plus the scalars of :func:`solve_impact`.
    """
    g1 = float(_check_array("g1", g1))
    g2 = float(_check_array("g2", g2))
    if g1 == 0:
        raise ValueError("g1 = 0: stage 1 never ends (no rebound), there is no finite trajectory")
    if not isinstance(nodes, int) or nodes < 1:
        raise ValueError(f"nodes must be a positive integer; got {nodes!r}")
    r = solve_impact(g1, g2, rtol=rtol)
    x, w = np.polynomial.legendre.leggauss(nodes)
    xs, ws = 0.5 * (x + 1.0), 0.5 * w
    from .kernels import _solve_traced

    # the lanes again on this one point, sampling each of the steps solve_impact took
    rec = np.empty((int(r.steps) * nodes, 6))
    out = np.empty((4, 1))
    st = np.zeros(1, dtype=np.int64)
    stat = np.zeros(1, dtype=np.int64)
    nrec = _solve_traced(np.array([g1]), np.array([g2]), float(rtol), ORDER, MAX_STEPS, out,
                         st, stat, xs, ws, rec)
    if stat[0] != _OK or nrec != rec.shape[0]:  # pragma: no cover - solve_impact succeeded
        raise RuntimeError(f"trajectory did not converge for g1={g1!r}, g2={g2!r} "
                           f"({_STATUS[int(stat[0])]} after {int(st[0])} steps)")
    stage = rec[:, 5].astype(np.int8)
    p, u = rec[:, 3], rec[:, 4]
    # stage-2 sigma restarts at 0: continue it from the end of stage 1
    s1 = stage == 1
    sigma = rec[:, 0].copy()
    sigma[~s1] += sigma[s1][-1] + 0.5 * rec[s1, 1][-1] if np.any(s1) else 0.0
    y = np.where(s1, p * p, p * p + g2 / g1 * u)
    return {
        "sigma": sigma, "weight": rec[:, 1], "tau": rec[:, 2], "x": p, "u": u, "y": y,
        "stage": stage, "tau_m": float(r.tau_m), "y_m": float(r.y_m),
        "tau_i": float(r.tau_i), "K": float(r.K),
    }
