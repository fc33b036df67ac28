"""Kelvin-Voigt Hertz impact: the paper's stage-1 force kept through unloading, as in DEM codes.

The paper's loading stage (Eq. 8) is the viscoelastic Hertz force of Kuwabara & Kono (1987) and
Brilliantov et al. (Phys. Rev. E 53, 5382, 1996) that discrete-element codes use for viscoelastic
spheres throughout the contact.  In the paper's variables (u the speed toward the barrier, it
turns negative on rebound; y the displacement)::

    du/dtau = -g1 y^{3/2} - (3/2) g2 y^{1/2} u,   dy/dtau = u,   u(0) = 1, y(0) = 0,

for the whole contact, with two ways of ending it:

* ``end="force"``: the total force ``y^{1/2} (g1 y + (3/2) g2 u)`` may not pull, so the particle
  leaves when it vanishes, ``g1 y = -(3/2) g2 u`` (Schwager & Poschel, Phys. Rev. E 78, 051304,
  2008: "delayed recovery", the surface has not yet come back when the contact ends);
* ``end="contact"``: the force may turn attractive and the contact ends at ``y = 0``.

The restitution coefficient is ``eps = |u|`` at the end, ``K = eps^2``; ``tau_c`` is the contact
time, ``beta = g2 / (g1 tau_c)`` the paper's parameter built on it.

Numerics: the same regularisation and Taylor-series method as :mod:`viscoimpact.model`.  With
``p = sqrt(y)`` and ``dtau = 2 p dsigma`` the system is the polynomial one of the paper's stage 1::

    dp/dsigma = u,   du/dsigma = -2 g1 p^4 - 3 g2 p^2 u,   dtau/dsigma = 2 p,

integrated on one lane of the solver's own kernels (``_phase``): the Taylor coefficients of
:func:`viscoimpact.simd.vtaylor`, the Jorba-Zou step rule :func:`viscoimpact.simd.vstep`,
Horner's rule and the Newton root of :mod:`viscoimpact.model.kernels`, with the lanes' rescaling
of the expansion step.  Loading ends at ``u = 0``; unloading continues the same series to the
end event, again a root of a step polynomial: ``p = 0`` for ``end="contact"`` and
``e = g1 p^2 + (3/2) g2 u = 0`` for ``end="force"``, with ``e`` integrated as a component of its
own (``de/dsigma = 2 g1 p u - 3 g2 p^2 e``, in the step control too), which keeps the event time
well conditioned when the impact is strongly damped.  After ``u = 0`` both ``u`` and ``p``
decrease monotonically in sigma, so each event is the first sign change.  Measured against an
independent 20-digit reference (tests/reference_kv.py, which integrates in tau with the event
variables as independent variables; tests/unit/test_kelvin_voigt.py): relative error <= 5e-15 in K
and tau_c for s in [1e-6, 1e6] (force) and [1e-6, 10] (contact).

Mapping to the DEM literature (derived in the module's tests and in :func:`v_star`): the DEM
force ``F = rho xi^{3/2} + (3/2) A rho xi^{1/2} dxi/dt``, ``m d^2xi/dt^2 = -F``, is the equation
above with ``xi = U0 t0 y``, ``t = t0 tau``, and ``g1 = (rho/m) U0^{1/2} t0^{5/2}``,
``g2 = A (rho/m) U0^{1/2} t0^{3/2}``, so that::

    s = g2 / g1^{3/5} = A (rho/m)^{2/5} U0^{1/5}.

Schwager & Poschel (2008) and Muller & Poschel (Phys. Rev. E 84, 021302, 2011) write the
restitution coefficient in ``v* = beta_SP^{1/2} U0^{1/10}`` with
``beta_SP = (3/2) A (rho/m)^{2/5}``: hence ``v*^2 = (3/2) s``.  For the paper's material law
(``rho = 8 G_i R^{1/2} / (3 (1 - nu))``, ``A = eta_i / G_i``) the two parametrisations describe
the same particle, which is what makes the comparison with Eqs. (8)-(9) at equal s meaningful.

Closed forms from the literature (``end="force"``, the case they treat):

* the series ``eps = 1 + sum_k h_k v*^k``: ``h_1 = 0`` and
  ``h_2 = -(4/5)^{2/5} B(3/2, 3/5) = -1.15345`` exactly (the viscous work along the Hertz path:
  the paper's ``K = 1 - 3.460 s`` before Eq. 11, with ``eps = sqrt(K)``, ``v*^2 = 3 s/2``),
  ``h_3 = 0``, ``h_4 = 0.79826`` (Ramirez, Poschel, Brilliantov & Schwager, Phys. Rev. E 60,
  4465, 1999, who give ``eps = 1 - C1 ... + C2 ...``, C1 = 1.15344, C2 = 0.79826).  No public
  code giving the h_k of Schwager & Poschel (2008) was found; the h_k used here are the Taylor
  coefficients of the Pade approximants below (their first ones reproduce C1, C2), and the tests
  check the solver against the exact h_2 and a fitted h_4.
* Pade approximants ``eps = sum a_i v*^i / sum b_i v*^i`` of Muller & Poschel (2011) as coded
  in public DEM software:

  - [1/4], ``a = (1, 0.501086)``, ``b = (1, 0.501086, 1.15345, 0.577977, 0.532178)``: the script
    getA.py ("[1/4] pade approximant (see PRE 84 021302 (2011))") in the repository
    cdelv/Granulars.jl (found with the code-search tool of this project's library);
  - [3/6], ``a = (1, 1.07232, 0.574198, 0.141552)``,
    ``b = (1, 1.07232, 1.72765, 1.37842, 1.19449, 0.467273, 0.235585)``: Yade DEM,
    pkg/dem/HertzMindlin.cpp, ``restitutionCoefficient(v_star)`` ("using Pade approximation,
    as in [Mueller2011]"; the feature of Yade merge request !977), with the same
    ``beta = v*^2 U0^{-1/5}``.

  Both codes use them for the no-attraction contact (the force is clipped at zero).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange
from scipy.special import beta as _beta_fn

from . import _numba_cache
from .model import _MAXSTEPS, _OK, DEFAULT_RTOL, MAX_STEPS, ORDER, _check_array
from .model.constants import _MAX_RETRIES, _NOSTEP
from .model.kernels import _horner_lane, _root_lane
from .simd import vstep, vtaylor

_numba_cache.listen()  # a notice on stderr when these kernels compile

#: The two ways a Kelvin-Voigt contact ends (see the module docstring).
ENDS = ("force", "contact")
#: Largest s = g2/g1^{3/5} accepted per end.  Tested against the reference up to s = 1e6
#: (force) and 10 (contact).  With attraction the overdamped creep back after u = 0 is stiff
#: for the explicit Taylor method (steps grow like s^{5/3}; 6e3 at s = 300, where K ~ 1e-25).
S_MAX_KV = {"force": 1e8, "contact": 300.0}
_END_CODE = {"force": 0, "contact": 1}

#: h_2 of eps = 1 + sum h_k v*^k: -(4/5)^{2/5} B(3/2, 3/5) (viscous work along the Hertz path)
H2_EXACT = -((4.0 / 5.0) ** 0.4) * float(_beta_fn(1.5, 0.6))
#: Ramirez et al. (1999) C1, C2: eps = 1 - C1 v*^2 + C2 v*^4 + ... in v*^2 = (3/2) s
RAMIREZ_C1, RAMIREZ_C2 = 1.15344, 0.79826

#: Muller & Poschel (2011) Pade approximants of eps(v*), as coded in public DEM software
PADE = {
    "1/4": ((1.0, 0.501086), (1.0, 0.501086, 1.15345, 0.577977, 0.532178)),
    "3/6": ((1.0, 1.07232, 0.574198, 0.141552),
            (1.0, 1.07232, 1.72765, 1.37842, 1.19449, 0.467273, 0.235585)),
}
PADE_SOURCES = {
    "1/4": "cdelv/Granulars.jl, getA.py (getEpsOfVStar): '[1/4] pade approximant (see PRE 84 "
           "021302 (2011))'",
    "3/6": "Yade DEM, pkg/dem/HertzMindlin.cpp, restitutionCoefficient(): Pade approximation "
           "'as in [Mueller2011]' (Yade merge request !977)",
}


@njit(cache=True)
def _coeffs_force(e0, g1, g2, H, n, P, U, A, E):
    """Taylor coefficients (in sigma/H) of the force per unit p, e = g1 p^2 + (3/2) g2 u.

    e is carried as a state of its own, de/dsigma = 2 g1 p u - 3 g2 p^2 e (from Eq. 8), not
    formed from p and u: near the end of a strongly damped impact e -> 0 while g1 p^2 and
    (3/2) g2 u stay large, and their difference would fix the event time only to
    ~1e-16 y/|u| (1e-8 relative at s = 1e6).  ``A`` holds the coefficients of p^2 (from
    ``simd.vtaylor``); all series are one-lane columns ``(n + 1, 1)``.
    """
    E[0, 0] = e0
    for k in range(n):
        b = 0.0
        c = 0.0
        for j in range(k + 1):
            b += P[j, 0] * U[k - j, 0]
            c += A[j, 0] * E[k - j, 0]
        E[k + 1, 0] = H * (2.0 * g1 * b - 3.0 * g2 * c) / (k + 1)


@njit(cache=True, error_model="numpy")
def _phase(unload, p, g1, g2, eps, n, max_steps, end, work, S, V):
    """Eq. (8) on one lane of the solver's kernels (:mod:`viscoimpact.model.kernels`):
    loading from p = 0, u = 1 to u = 0 (``unload`` False), or unloading from u = 0 at p = p_m
    to the end event (end 0: force = 0, 1: p = 0).

    Returns (p, u, dtau) at the event, the steps taken and the status.  The force g1 p^2 +
    (3/2) g2 u is even in p, so a step that crosses p = 0 could carry it from positive to
    positive: the root of p is located first and bounds the search for the force's.
    """
    P, U, T, A, W, E = work[0], work[1], work[2], work[3], work[4], work[5]
    u = 0.0 if unload else 1.0
    e = g1 * p * p
    tau = 0.0
    force = unload and end == 0
    two = False
    shift = math.log2(eps) / (n + 1) - 0.7 / (n - 1) / math.log(2.0)
    # natural sigma scale: loading from p ~ sigma, unloading from the rates at p = p_m, u = 0
    if unload:
        H = (g1 * p**3) ** -0.5
        if g2 > 0.0:
            H = min(H, 1.0 / (g2 * p * p))
    else:
        H = min(g1**-0.2, g2 ** (-1.0 / 3.0)) if g2 > 0.0 else g1**-0.2
    steps = 0
    retry = 0
    while True:
        # the stage-1 system of solve_impact's lanes (model.kernels), in one lane
        S[0, 0] = H
        S[1, 0] = 0.0
        S[2, 0] = -2.0
        S[3, 0] = -3.0 * (g2 / g1)
        S[4, 0] = g1 * H
        S[5, 0] = 2.0 * H
        P[0, 0] = p
        U[0, 0] = u
        T[0, 0] = 0.0
        vtaylor(P, U, T, A, W, S, n, two, 1)
        vstep(V, 0, P, U, n, shift, 1)
        h = V[0, 0]
        if force:
            _coeffs_force(e, g1, g2, H, n, P, U, A, E)
            vstep(V, 1, E, U, n, shift, 1)
            h = min(h, V[1, 0])
        ph = _horner_lane(P, n, 0, h)
        uh = _horner_lane(U, n, 0, h)
        if not (0.05 <= h <= 20.0 and np.isfinite(ph) and np.isfinite(uh)):
            retry += 1  # H far from the step: rescale and redo the coefficients (as the lanes)
            if h > 20.0:
                H *= min(h, 1e4)
            elif h < 0.05:
                H *= max(h, 1e-4)
            else:
                H *= 0.5 * h
            if retry > _MAX_RETRIES:
                return p, u, tau, steps, _NOSTEP
            continue
        retry = 0
        steps += 1
        if not unload:
            if uh <= 0.0:
                h = _root_lane(U, n, 0, h)
                return _horner_lane(P, n, 0, h), 0.0, tau + _horner_lane(T, n, 0, h), steps, _OK
        else:
            if ph <= 0.0:
                # p = 0 in the step; the force, 1.5 g2 u < 0 there, also vanished
                h = _root_lane(P, n, 0, h)
                if end == 1:
                    return (0.0, _horner_lane(U, n, 0, h), tau + _horner_lane(T, n, 0, h),
                            steps, _OK)
            if force and _horner_lane(E, n, 0, h) <= 0.0:
                h = _root_lane(E, n, 0, h)
                return (_horner_lane(P, n, 0, h), _horner_lane(U, n, 0, h),
                        tau + _horner_lane(T, n, 0, h), steps, _OK)
        if steps >= max_steps:
            return p, u, tau, steps, _MAXSTEPS
        p = ph
        u = uh
        if force:
            e = _horner_lane(E, n, 0, h)
        tau += _horner_lane(T, n, 0, h)
        H *= h


@njit(cache=True, error_model="numpy")
def _solve_one_kv(g1, g2, eps, n, max_steps, end):
    """Loading (to u = 0) then unloading for one g1 > 0, g2 >= 0.

    Returns tau_m, p_m, tau_c, p_end, u_end, steps, status.
    """
    work = np.zeros((6, n + 1, 1))
    S = np.zeros((6, 1))
    V = np.zeros((4, 1))
    pm, _, tau_m, st1, stat = _phase(False, 0.0, g1, g2, eps, n, max_steps, end, work, S, V)
    if stat != _OK:
        return tau_m, pm, np.nan, np.nan, np.nan, st1, stat
    if g2 == 0.0:
        end = 1  # Hertz: the force g1 p^3 vanishes only at p = 0 (a double root of g1 p^2)
    pe, ue, dtau, st2, stat = _phase(True, pm, g1, g2, eps, n, max_steps, end, work, S, V)
    return tau_m, pm, tau_m + dtau, pe, ue, st1 + st2, stat


@njit(cache=True, parallel=True)
def _solve_batch_kv(g1, g2, eps, n, max_steps, end, out, steps, status):
    for i in prange(g1.size):
        tau_m, pm, tau_c, pe, ue, st, stat = _solve_one_kv(g1[i], g2[i], eps, n, max_steps, end)
        out[0, i] = tau_m
        out[1, i] = pm
        out[2, i] = tau_c
        out[3, i] = pe
        out[4, i] = ue
        steps[i] = st
        status[i] = stat


@dataclass(frozen=True)
class KVResult:
    """Kelvin-Voigt impact for broadcast (g1, g2); arrays (0-d for scalar input).

    ``tau_m``, ``y_m``: time and displacement of maximal compression (u = 0);
    ``tau_c``: contact time; ``y_end``: displacement when contact ends (0 for ``end="contact"``,
    the not-yet-recovered indentation for ``end="force"``); ``u_end``: velocity then (negative:
    away from the barrier); ``eps = |u_end|``; ``K = eps^2``; ``beta = g2/(g1 tau_c)``;
    ``s = g2/g1^{3/5}``; ``v_star = sqrt(3 s/2)`` (Muller & Poschel's variable); ``steps``.
    """

    end: str
    g1: np.ndarray
    g2: np.ndarray
    s: np.ndarray
    v_star: np.ndarray
    tau_m: np.ndarray
    y_m: np.ndarray
    tau_c: np.ndarray
    y_end: np.ndarray
    u_end: np.ndarray
    eps: np.ndarray
    K: np.ndarray
    beta: np.ndarray
    steps: np.ndarray


def solve_kelvin_voigt(g1, g2, end: str = "force", rtol: float = DEFAULT_RTOL) -> KVResult:
    """Solve the Kelvin-Voigt Hertz impact (module docstring) for broadcast ``g1 > 0, g2 >= 0``.

    ``end`` is ``"force"`` (no attraction: contact ends where the force vanishes) or
    ``"contact"`` (attraction allowed: contact ends at y = 0).  ``rtol`` is the local relative
    tolerance of a Taylor step, as in :func:`viscoimpact.model.solve_impact`.  Raises
    ValueError for bad input (naming the argument) and RuntimeError if a solve fails.
    """
    if end not in ENDS:
        raise ValueError(f"end must be one of {ENDS}; got {end!r}")
    a1 = _check_array("g1", g1)
    a2 = _check_array("g2", g2)
    if not (isinstance(rtol, float | int) and 1e-16 <= float(rtol) < 1e-2):
        raise ValueError(f"rtol must be a number in [1e-16, 1e-2); got {rtol!r}")
    b1, b2 = np.broadcast_arrays(a1, a2)
    if np.any(b1 == 0):
        j = int(np.flatnonzero((b1 == 0).ravel())[0])
        raise ValueError(f"g1 must be > 0 (no elastic force: no rebound); got g1=0 at flat "
                         f"index {j}")
    big = b2 > S_MAX_KV[end] * b1**0.6
    if np.any(big):
        j = int(np.flatnonzero(big.ravel())[0])
        raise ValueError(f"s = g2/g1^(3/5) must not exceed {S_MAX_KV[end]:g} for end={end!r}; "
                         f"got g1="
                         f"{b1.ravel()[j]!r}, g2={b2.ravel()[j]!r}")
    shape = b1.shape
    f1 = np.ascontiguousarray(b1, dtype=float).ravel()
    f2 = np.ascontiguousarray(b2, dtype=float).ravel()
    out = np.empty((5, f1.size))
    steps = np.zeros(f1.size, dtype=np.int64)
    status = np.zeros(f1.size, dtype=np.int64)
    _solve_batch_kv(f1, f2, float(rtol), ORDER, MAX_STEPS, _END_CODE[end], out, steps, status)
    if np.any(status != _OK):
        j = int(np.flatnonzero(status != _OK)[0])
        raise RuntimeError(f"solve_kelvin_voigt did not converge for g1={f1[j]!r}, "
                           f"g2={f2[j]!r} (status {int(status[j])} after {int(steps[j])} steps)")
    tau_m, pm, tau_c, pe, ue = out
    eps = np.abs(ue)
    s = f2 / f1**0.6

    def r(x):
        return np.asarray(x).reshape(shape)

    return KVResult(
        end=end, g1=r(f1), g2=r(f2), s=r(s), v_star=r(np.sqrt(1.5 * s)), tau_m=r(tau_m),
        y_m=r(pm * pm), tau_c=r(tau_c), y_end=r(pe * pe), u_end=r(ue), eps=r(eps),
        K=r(eps * eps), beta=r(f2 / (f1 * tau_c)), steps=r(steps),
    )


def v_star(s) -> np.ndarray:
    """Muller & Poschel's v* = beta_SP^{1/2} U0^{1/10} for the similarity parameter s:
    sqrt(3 s / 2) (module docstring)."""
    return np.sqrt(1.5 * np.asarray(s, dtype=float))


def s_of_v_star(vs) -> np.ndarray:
    """Inverse of :func:`v_star`: s = (2/3) v*^2."""
    return 2.0 / 3.0 * np.asarray(vs, dtype=float) ** 2


def eps_pade(vs, which: str = "3/6") -> np.ndarray:
    """Muller & Poschel (2011) Pade approximant of eps(v*) (``which`` "1/4" or "3/6")."""
    if which not in PADE:
        raise ValueError(f"which must be one of {tuple(PADE)}; got {which!r}")
    a, b = PADE[which]
    x = np.asarray(vs, dtype=float)
    return np.polyval(a[::-1], x) / np.polyval(b[::-1], x)


def pade_series(which: str, order: int) -> np.ndarray:
    """Taylor coefficients h_0..h_order of a Pade approximant (eps = sum h_k v*^k)."""
    a, b = (np.zeros(order + 1), np.zeros(order + 1))
    na, nb = PADE[which]
    a[: min(len(na), order + 1)] = na[: order + 1]
    b[: min(len(nb), order + 1)] = nb[: order + 1]
    h = np.zeros(order + 1)
    for k in range(order + 1):  # a = b * h, b_0 = 1
        h[k] = a[k] - np.dot(b[1 : k + 1], h[k - 1 :: -1][:k]) if k else a[0]
    return h


def eps_series(vs, coeffs) -> np.ndarray:
    """eps = sum_k h_k v*^k for coefficients ``coeffs`` = (h_0, h_1, ...)."""
    return np.polyval(np.asarray(coeffs, dtype=float)[::-1], np.asarray(vs, dtype=float))
