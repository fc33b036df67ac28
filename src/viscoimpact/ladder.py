"""The ladder one level up: approximation (7) or the full hereditary model, per scene.

:func:`restitution` serves K, e, t_i and the energy lost for a rigid ball of mass M and radius R
at speed U0 on a viscoelastic half-space given as a Prony series (:class:`viscoimpact.Prony`)
or as the (T, q, C) law of Eq. (10) (:class:`Eq10Law`), from the cheapest level that meets a
relative tolerance:

1. **approximation (7)** (the paper's): G_i = G(t_i) elastic, eta_i = int_0^{t_i} H dlambda
   viscous, t_i self-consistent, then K(beta) from the cheapest of Eq. (11), Eq. (12), the
   universal-curve interpolant or the solver (:func:`viscoimpact.universal.k_to_tolerance`);
2. **the loss-tangent rule** (:mod:`viscoimpact.loss_tangent`, after Willert 2020): (7) with
   G_i = G'(omega_i), eta_i = G''(omega_i)/omega_i at omega_i = C_OMEGA/t_i, bounded by
   :func:`loss_tangent_bound` (calibrated: :func:`loss_tangent_calibration_set`);
3. **the full hereditary model**, Eqs. (1)-(6) (:func:`viscoimpact.solve_hereditary_fast`).

The rungs are tried in the order of :data:`RUNGS`.

Which one serves is decided by an **error indicator of (7)**.  (7) splits the spectrum at
lambda = t_i: modes much faster than the impact act as a dashpot of viscosity G_k lambda_k
(exact as lambda_k/t_i -> 0, error O(lambda_k/t_i)), modes much slower as a spring of
modulus G_k (exact as t_i/lambda_k -> 0, error O(t_i/lambda_k)).  Only modes with lambda ~ t_i
are misrepresented, so the indicator is the weight of the spectrum near t_i relative to the
modulus that carries the impact.  A fast mode's dashpot carries beta_k = (G_k/G_i) x_k
(x_k = lambda_k/t_i) with a relative error O(x_k): its error in K is O((G_k/G_i) x_k^2); a slow
mode's spring carries G_k with a relative error O(1/x_k).  Hence::

    I = sum_k G_k w(lambda_k/t_i) / G_i,   w(x) = x^2 (W_FAST + x)/(1 + x)^4

(~W_FAST x^2 and ~1/x at the ends; W_FAST = 27 makes both ends of the one-mode solid follow the
same law).

at the (7) values t_i, G_i (cheap: one pass over the modes).  Calibrated against the full model
(:func:`calibration_set`: one-mode solids with G_1/G_inf = 0.1-10 over lambda/t_i = 1e-3-1e3,
the Eq. (10) law with q = 0.2-0.8 over t_i/T = 1e-3-1e3, and the BR balls and speeds of the
paper), the error of (7), ``max(|K_7/K_full - 1|, |t_7/t_full - 1|)``, follows
``A7 * I^P7``; the bound served is :data:`SAFETY` times that, which covers every calibration
point (the indicator's own accuracy, stated in :data:`INDICATOR_ACCURACY`).  Where the bound
exceeds the tolerance the full model serves, with its own error bound :data:`FULL_BOUND`
(Prony discretisation of an Eq. 10 law at 3 modes per decade plus the solver at rtol 1e-8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .hereditary_fast import solve_hereditary_fast
from .laws import PER_DECADE, ConstantLaw, Eq10Law, Prony  # noqa: F401 - Eq10Law's old home
from .scales import impact as _impact_89
from .spectrum import spectrum as _spectrum
from .universal import MODELS, k_to_tolerance

#: the error of (7), max(|K_7/K_full - 1|, |t_7/t_full - 1|) ~ A7 I^P7: least squares in logs
#: over the 69 scenes of calibration_set() with 1e-6 < error < 0.3 (calibrate(): A 0.6551,
#: P 0.9478)
A7, P7 = 0.6551, 0.9478
#: the served bound is SAFETY A7 I^P7: the largest ratio min(error, 0.3)/(A7 I^P7) over all 141
#: calibration scenes (3.061), rounded up
SAFETY = 3.1
#: how well the indicator predicts the error of (7) over the calibration set (calibrate())
INDICATOR_ACCURACY = (
    "error of (7) / (A7 I^P7) in [0.34, 3.06], median 0.91, over the 69 calibration scenes with "
    "1e-6 < error < 0.3; the bound SAFETY A7 I^P7 is above every calibration error (capped at "
    "0.3), by a median factor 3.4 (at most 9.0): at tol 1e-2 it accepts (7) on 27 of the 35 "
    "scenes where (7) is within 1e-2, at 1e-1 on 46 of 55, and never where (7) is not"
)
#: relative error bound of the full model as served: Prony discretisation of an Eq. (10) law
#: (3 modes per decade on [1e-8, 1e8] t_i, tails lumped: 3.5e-6 in K for BR against 8 per
#: decade on [1e-10, 1e10]) and the solver (~3e-10 at FULL_RTOL)
FULL_BOUND = 1e-5
#: local tolerance of the fast solver when the full model serves (~3e-10 in K and t_i)
FULL_RTOL = 1e-8
#: w(x) = x^2 (W_FAST + x)/(1 + x)^4: W_FAST x^2 for fast modes, 1/x for slow ones; W_FAST
#: from the one-mode limits (error/I -> 27 as lambda/t_i -> 0 with W_FAST = 1, -> 0.9 as
#: lambda/t_i -> inf): the two ends weighted alike
W_FAST = 27.0
#: tolerances the ladder can meet: the full model's bound below, a meaningful bound above
TOL_RANGE = (1e-4, 0.3)
#: Prony discretisation of an Eq. (10) law: the span around t_i (PER_DECADE: viscoimpact.laws)
SPAN_BELOW, SPAN_ABOVE = 1e-8, 1e8


@dataclass(frozen=True)
class Restitution:
    """One impact as served by :func:`restitution` (SI units).

    ``K`` restitution coefficient (energy ratio), ``e = sqrt(K)``, ``t_i`` impact duration (s),
    ``energy_lost = (1 - K) M U0^2/2`` (J); ``level``: ``"approx7:<model>"`` (the model of
    :data:`viscoimpact.universal.MODELS` that served K under (7)) or ``"full"``; ``bound``: the
    relative error bound of K and t_i served; ``indicator``: I of the module docstring;
    ``approx7_bound``: the estimated error of (7) for this scene (SAFETY A7 I^P7); ``beta_7``,
    ``t_7``, ``K_7``: (7)'s beta, t_i and K."""

    K: float
    e: float
    t_i: float
    energy_lost: float
    level: str
    bound: float
    indicator: float
    approx7_bound: float
    beta_7: float
    t_7: float
    K_7: float
    #: the estimated error of the loss-tangent rule for this scene (SAFETY_LT A_LT I^P_LT)
    loss_tangent_bound: float = math.nan


def _check_material(material):
    if isinstance(material, Eq10Law):
        return material
    if isinstance(material, Prony):
        G, lam = np.asarray(material.G, float), np.asarray(material.lam, float)
        if G.size == 0:
            raise ValueError("material: the Prony series is empty (no modes); an elastic solid "
                             "is Hertz's impact (viscoimpact.impact with eta_i = 0)")
        if not (math.isfinite(material.g_inf) and material.g_inf > 0):
            raise ValueError(f"material: Prony g_inf must be finite and > 0; got "
                             f"{material.g_inf!r}")
        bad = np.flatnonzero(~np.isfinite(G) | (G < 0) | ~np.isfinite(lam) | (lam <= 0))
        if bad.size:
            k = int(bad[0])
            raise ValueError(f"material: Prony mode {k} has G = {G[k]!r} Pa, lam = {lam[k]!r} "
                             "s; moduli must be finite and >= 0, times finite and > 0")
        return material
    raise ValueError(f"material must be a viscoimpact.Prony or a viscoimpact.Eq10Law; got "
                     f"{material!r}")


def _check_scalar(name: str, v, lo: float = 0.0, hi: float = math.inf,
                  lo_open: bool = True) -> float:
    from .checks import real_scalar

    return real_scalar(name, v, lo, hi, low_open=lo_open)


def approx7_moduli(material):
    """(G_i(t), eta_i(t)) of approximation (7) for ``material`` (callables of t in s): Eq. (10)
    for an :class:`Eq10Law`, :meth:`Prony.approx7` (modes slower than t elastic, faster
    viscous) for a Prony series, the constants of a :class:`~viscoimpact.laws.ConstantLaw`."""
    return material.approx7_moduli()


def impact_approx7(G_i, eta_i, M: float, R: float, U0: float, nu: float,
                   bracket: tuple[float, float] = (1e-12, 1e6)) -> dict:
    """Approximation (7): t_i solving t_i = t_i^{(8)-(9)}(G_i(t_i), eta_i(t_i)) (brentq in
    ln t over ``bracket`` s), and K, beta, s there.  ``G_i``, ``eta_i``: callables of t (SI)."""

    def duration(t):
        return float(_impact_89(G_i(t), eta_i(t), R, U0, nu, M=M).t_i)

    def res(lt):
        return np.log(duration(np.exp(lt))) - lt

    lo, hi = np.log(bracket[0]), np.log(bracket[1])
    lt = brentq(res, lo, hi, xtol=1e-14, rtol=1e-14)
    t = float(np.exp(lt))
    r = _impact_89(G_i(t), eta_i(t), R, U0, nu, M=M)
    return {"t_i": float(r.t_i), "K": float(r.K), "beta": float(r.beta), "s": float(r.s),
            "G_i": float(G_i(t)), "eta_i": float(eta_i(t))}


def _weight(x):
    return x * x * (W_FAST + x) / (1.0 + x) ** 4


def approx7_indicator(prony: Prony, t_i: float, G_i: float) -> float:
    """I = sum_k G_k w(lambda_k/t_i)/G_i, w(x) = x^2 (W_FAST + x)/(1+x)^4: the weight of the
    spectrum near
    the impact time, relative to the modulus G_i of (7) (module docstring)."""
    return float(np.sum(prony.G * _weight(prony.lam / t_i)) / G_i)


def prony_of(material, t_i: float) -> Prony:
    """The Prony series the full model solves: the series itself, or an Eq. (10) law
    discretised at PER_DECADE modes per decade on [SPAN_BELOW, SPAN_ABOVE] t_i."""
    if isinstance(material, Prony):
        return material
    return material.prony(SPAN_BELOW * t_i, SPAN_ABOVE * t_i)


#: impacts per chunk of :func:`approx7_indicators` (~50 modes: ~2 MB a temporary)
_CHUNK = 5000


def approx7_indicators(material, t_i, G_i) -> np.ndarray:
    """:func:`approx7_indicator` on :func:`prony_of` at many impacts at once (``t_i`` s,
    ``G_i`` Pa, arrays): no Prony series built per impact.  For an :class:`Eq10Law` the modes
    of prony_of sit at fixed lambda/t_i, so their moduli come from H at once and the lumped
    fast mode's viscosity C T + int_0^lam_min H dlambda in closed form,
    C T (1 + (lam_min/T)^q)^((1-q)/q) - C T + [C T if the dashpot is kept] (Eq. 10)."""
    t = np.atleast_1d(np.asarray(t_i, float))
    G = np.atleast_1d(np.asarray(G_i, float))
    if t.size > _CHUNK:  # bounded memory: (impacts x modes) arrays a chunk at a time
        return np.concatenate([approx7_indicators(material, t[i:i + _CHUNK], G[i:i + _CHUNK])
                               for i in range(0, t.size, _CHUNK)])
    if isinstance(material, Prony):
        return np.sum(material.G * _weight(material.lam / t[:, None]), axis=-1) / G
    law = material
    lam_min, lam_max = SPAN_BELOW * t, SPAN_ABOVE * t
    ratio = lam_max / lam_min
    n = np.ceil(np.log10(ratio) * PER_DECADE).astype(int)  # as prony_from_spectrum
    d = np.log(ratio) / n
    out = np.empty(t.size)
    T, q, C = law.T, law.q, law.C
    for m in np.unique(n):
        k = n == m
        lam = lam_min[k, None] * np.exp((np.arange(m) + 0.5) * d[k, None])
        Gk = np.asarray(_spectrum(lam, T, q, C), float) * d[k, None]
        eta = (C * T if law.dashpot else 0.0) + C * T * np.expm1(
            (1.0 - q) / q * np.log1p((lam_min[k] / T) ** q))
        lf = lam_min[k] / 10
        G_all = np.concatenate([(eta / lf)[:, None], Gk], axis=1)
        lam_all = np.concatenate([lf[:, None], lam], axis=1)
        out[k] = np.sum(G_all * _weight(lam_all / t[k, None]), axis=-1) / G[k]
    return out


def approx7_bounds_of(indicator) -> np.ndarray:
    """:func:`approx7_bound` of an array of indicators."""
    i = np.asarray(indicator, float)
    return np.where(i > 0, SAFETY * A7 * np.where(i > 0, i, 1.0) ** P7, 0.0)


def approx7_bound(indicator: float) -> float:
    """The error bound of (7) from its indicator: SAFETY A7 I^P7."""
    return SAFETY * A7 * float(indicator) ** P7 if indicator > 0 else 0.0


def restitution(material, M: float, R: float, U0: float, nu: float,
                tol: float = 1e-2) -> Restitution:
    """K, e, t_i and the energy lost from the cheapest level whose error is within ``tol``.

    Parameters
    ----------
    material : Prony or Eq10Law
        Relaxation modulus of the half-space: a Prony series (Pa, s; at least one mode) or the
        (T, q, C) law of Eq. (10).
    M, R, U0 : float
        Mass (kg) and radius (m) of the rigid ball, impact speed (m/s); > 0.
    nu : float
        Poisson ratio, in [0, 0.5].
    tol : float
        Relative error allowed in K and t_i, in :data:`TOL_RANGE`.

    Returns
    -------
    Restitution
        With the level that served and its bound, the first rung of :data:`RUNGS` within
        ``tol``: (7) if ``approx7_bound(I) + curve bound <= tol`` (K from
        :func:`~viscoimpact.universal.k_to_tolerance` at beta of (7)), else the loss-tangent
        rule if ``loss_tangent_bound(I) + curve bound <= tol``
        (:mod:`viscoimpact.loss_tangent`), else the full model (bound :data:`FULL_BOUND`).
    """
    mat = _check_material(material)
    M = _check_scalar("M", M)
    R = _check_scalar("R", R)
    U0 = _check_scalar("U0", U0)
    nu = _check_scalar("nu", nu, 0.0, 0.5, lo_open=False)
    lo, hi = TOL_RANGE
    if not (isinstance(tol, (int, float, np.floating)) and math.isfinite(tol)
            and lo <= tol <= hi):
        raise ValueError(f"tol must lie in [{lo:g}, {hi:g}] (the full model's bound "
                         f"{FULL_BOUND:g} below); got {tol!r}")
    a7 = impact_approx7(*approx7_moduli(mat), M, R, U0, nu)
    prony = prony_of(mat, a7["t_i"])
    ind = approx7_indicator(prony, a7["t_i"], a7["G_i"])
    scene = _Scene(M, R, U0, nu, tol, a7, prony, ind, approx7_bound(ind),
                   loss_tangent_bound(ind), 0.5 * M * U0 * U0)
    for _name, rung in RUNGS:
        served = rung(scene)
        if served is not None:
            return served
    raise AssertionError("the last rung (full) always serves")  # pragma: no cover


@dataclass(frozen=True)
class _Scene:
    """What every rung sees: the inputs, (7)'s solution, the series the full model solves, the
    indicator I and the bounds of (7) and of the loss-tangent rule."""

    M: float
    R: float
    U0: float
    nu: float
    tol: float
    a7: dict
    prony: Prony
    ind: float
    b7: float
    b_lt: float
    energy0: float

    def served(self, K: float, t_i: float, level: str, bound: float) -> Restitution:
        a7 = self.a7
        return Restitution(K=K, e=math.sqrt(K), t_i=t_i, energy_lost=(1 - K) * self.energy0,
                           level=level, bound=bound, indicator=self.ind, approx7_bound=self.b7,
                           beta_7=a7["beta"], t_7=a7["t_i"], K_7=a7["K"],
                           loss_tangent_bound=self.b_lt)


def _curve_rung(sc: _Scene, bound: float, beta: float, t_i: float, level: str):
    """K from the universal curve at ``beta`` if ``bound`` leaves room within the tolerance."""
    if not bound < sc.tol:
        return None
    kt = k_to_tolerance(np.array([beta]), min(sc.tol - bound, 0.1 * sc.tol))
    K = float(kt["K"][0])
    # the curve's K within its bound of the rule's K; t_i is the rule's self-consistent one
    return sc.served(K, t_i, f"{level}:{MODELS[int(kt['model'][0])]}",
                     bound + float(kt["bound"][0]))


def _rung_approx7(sc: _Scene):
    return _curve_rung(sc, sc.b7, sc.a7["beta"], sc.a7["t_i"], "approx7")


def _rung_loss_tangent(sc: _Scene):
    if not sc.b_lt < sc.tol:
        return None
    lt = impact_loss_tangent(sc.prony, sc.M, sc.R, sc.U0, sc.nu, t_guess=sc.a7["t_i"])
    return _curve_rung(sc, sc.b_lt, lt["beta"], lt["t_i"], "loss_tangent")


def _rung_full(sc: _Scene):
    h = solve_hereditary_fast(sc.prony, sc.M, sc.R, sc.U0, sc.nu, rtol=FULL_RTOL)
    return sc.served(float(h.K), float(h.t_i), "full", FULL_BOUND)


#: the ladder's rungs, cheapest first: each serves the scene within its tolerance or passes
#: (returns None); the last always serves
RUNGS = [("approx7", _rung_approx7), ("loss_tangent", _rung_loss_tangent), ("full", _rung_full)]


def calibration_set(log=None) -> dict[str, np.ndarray]:
    """The scenes the indicator is calibrated on, each solved by (7) and by the full model
    (rtol 1e-8): one-mode solids G_inf (1 + g1 exp(-t/lambda)), g1 = 0.1, 0.3, 1, 3, 10, a 2.54
    cm steel ball at 0.3 m/s on G_inf = 4e5 Pa, lambda over ~1e-3-1e3 t_i; Eq. (10) laws with
    C = 4.06e5 Pa and q = 0.2, 0.4, 0.6, 0.8 over t_i/T ~ 1e-3-1e3 (the same ball); and the BR
    law of the paper (both dashpot readings) for the balls 0.64-5.08 cm at 0.03-1.7 m/s.
    Returns arrays: ``family`` (0 one mode, 1 Eq. 10 law, 2 BR), ``indicator``, ``err7``
    (max(|K_7/K_full - 1|, |t_7/t_full - 1|)), ``err_K``, ``err_t``, ``t_over_lambda``
    (t_i/lambda, t_i/T for the laws), ``K_full``, ``K_7``."""
    from .scales import scales, sphere_mass

    rows = []
    M, R, U0, nu, ginf = 0.0343, 0.0127, 0.3, 0.5, 4.0e5
    t0 = float(scales(ginf, R, U0, nu, M=M).t0)
    cases = [(0, Prony(ginf, [g1 * ginf], [lam * t0]), M, R, U0, lam)
             for g1 in (0.1, 0.3, 1.0, 3.0, 10.0) for lam in np.logspace(-3, 3, 13)]
    cases += [(1, Eq10Law(T=r * t0, q=q, C=ginf), M, R, U0, r)
              for q in (0.2, 0.4, 0.6, 0.8) for r in np.logspace(-3, 3, 13)]
    br = Eq10Law(T=1.517e-3, q=0.362, C=0.87 * 1.4e6 / 3)
    for dashpot in (True, False):
        law = Eq10Law(br.T, br.q, br.C, dashpot)
        for d in (0.0064, 0.0127, 0.0254, 0.0508):
            for v in (0.03, 0.2, 1.7):
                cases.append((2, law, float(sphere_mass(d / 2, 7.8e3)), d / 2, v, br.T))
    for n, (fam, mat, Mb, Rb, Ub, lam) in enumerate(cases):
        a7 = impact_approx7(*approx7_moduli(mat), Mb, Rb, Ub, nu)
        prony = prony_of(mat, a7["t_i"])
        ind = approx7_indicator(prony, a7["t_i"], a7["G_i"])
        h = solve_hereditary_fast(prony, Mb, Rb, Ub, nu, rtol=FULL_RTOL)
        eK, et = abs(a7["K"] / h.K - 1), abs(a7["t_i"] / h.t_i - 1)
        lam_s = lam * t0 if fam < 2 else lam
        rows.append((fam, ind, max(eK, et), eK, et, h.t_i / lam_s, h.K, a7["K"]))
        if log is not None and (n + 1) % 40 == 0:
            log.info("calibration: %d/%d scenes", n + 1, len(cases))
    a = np.array(rows)
    names = ("family", "indicator", "err7", "err_K", "err_t", "t_over_lambda", "K_full", "K_7")
    return {k: a[:, i] for i, k in enumerate(names)}


def calibrate(cal: dict[str, np.ndarray], floor: float = 1e-6,
              cap: float | None = None) -> dict[str, float]:
    """Fit err7 = A I^P (least squares in logs over the scenes with ``floor`` < err7 < ``cap``:
    above the full model's own error, below the saturation of large errors) and the safety
    factor: the largest ratio min(err7, cap)/(A I^P) over all scenes, so that SAFETY A I^P
    bounds every calibration error below ``cap`` and reaches ``cap`` wherever the error does.
    Also the spread of err7/(A I^P) (the indicator's accuracy).  ``cap``: TOL_RANGE[1]."""
    cap = TOL_RANGE[1] if cap is None else float(cap)
    ind, err = cal["indicator"], cal["err7"]
    m = (err > floor) & (err < cap) & (ind > 0)
    P, lnA = np.polyfit(np.log(ind[m]), np.log(err[m]), 1)
    fit = np.exp(lnA) * ind ** P
    ok = ind > 0
    ratio = err[m] / fit[m]
    return {"A": float(np.exp(lnA)), "P": float(P),
            "safety": float(np.max(np.minimum(err[ok], cap) / fit[ok])),
            "ratio_median": float(np.median(ratio)), "ratio_min": float(ratio.min()),
            "ratio_max": float(ratio.max()), "n": int(m.sum()), "n_all": int(ok.sum())}


# --- the loss-tangent rung (issue 22; viscoimpact.loss_tangent) --------------------------------

#: the error of the loss-tangent rule, max(|K_lt/K_full - 1|, |t_lt/t_full - 1|) ~ A_LT I^P_LT
#: in the indicator I of (7): least squares in logs over the 90 of the 96 scenes of
#: loss_tangent_calibration_set() (with the pyvisco material of ../shared/data/dma) with
#: 1e-6 < error < 0.3 (calibrate(): A 0.0585, P 0.7687).  A weight of its own for slow modes,
#: x^2 (27 + S x)/(1 + x)^4 with S = 0.05-0.5, widened the rung's band by 2 scenes of 96 at
#: tol 1e-2: the indicator of (7) is kept
A_LT, P_LT = 0.0585, 0.7687
#: the served bound is SAFETY_LT A_LT I^P_LT: the largest ratio min(error, 0.3)/(A_LT I^P_LT)
#: over the 96 scenes (8.181), rounded up
SAFETY_LT = 8.2
#: the rule's accuracy over the calibration set, beside (7)'s (loss_tangent_calibration_set())
LOSS_TANGENT_ACCURACY = (
    "largest error in K or t_i against the full model, the rule (C_OMEGA = 3.425) / (7): "
    "one-mode solids 0.254 / 0.999, BR (Eq. 10) 0.606 / 0.687, the pyvisco master curve "
    "(2-50 mm steel balls, 0.1-1 m/s) 0.085 / 0.740, two-peak spectra 0.091 / 0.842; "
    "error / (A_LT I^P_LT) in [0.081, 8.18], median 1.20")


def loss_tangent_bound(indicator: float) -> float:
    """The error bound of the loss-tangent rule from the indicator I: SAFETY_LT A_LT I^P_LT."""
    return SAFETY_LT * A_LT * float(indicator) ** P_LT if indicator > 0 else 0.0


def impact_loss_tangent(prony: Prony, M: float, R: float, U0: float, nu: float,
                        c_omega: float | None = None, t_guess: float | None = None) -> dict:
    """The loss-tangent rule (:mod:`viscoimpact.loss_tangent`): approximation (7)'s
    self-consistent impact with G_i = G'(c/t_i), eta_i = G''(c/t_i) t_i/c, c = ``c_omega``
    (default :data:`viscoimpact.loss_tangent.C_OMEGA`); the bracket is 1e-4..1e4 times
    ``t_guess`` (s) if given.  Returns impact_approx7's dict."""
    from .loss_tangent import C_OMEGA, loss_tangent_moduli

    c = C_OMEGA if c_omega is None else float(c_omega)
    bracket = (1e-12, 1e6) if t_guess is None else (1e-4 * t_guess, 1e4 * t_guess)
    return _self_consistent_universal(*loss_tangent_moduli(prony, c), M, R, U0, nu, bracket)


def _self_consistent_universal(G_i, eta_i, M: float, R: float, U0: float, nu: float,
                               bracket: tuple[float, float]) -> dict:
    """impact_approx7's self-consistent t_i, with t_i and K of Eqs. (8)-(9) from the universal
    curve's interpolants (<= 1e-11; the solver outside their range) instead of the solver at
    every step: t_i = t0(G_i) tau_i(1, s), K = K(s), s = g2/g1^(3/5) (the scaling after
    Eq. 9).  ~5x faster than impact_approx7 on a 25-mode series (bench.material)."""
    from .scales import scales, similarity_parameter
    from .universal import k_of_s, tau_i_of_s

    def duration(t):
        G, eta = G_i(t), eta_i(t)
        sv = float(similarity_parameter(G, eta, R, U0, nu, M=M))
        return float(scales(G, R, U0, nu, M=M).t0) * float(tau_i_of_s(sv)), G, eta, sv

    def res(lt):
        return math.log(duration(math.exp(lt))[0]) - lt

    lt = brentq(res, math.log(bracket[0]), math.log(bracket[1]), xtol=1e-14, rtol=1e-14)
    t_i, G, eta, sv = duration(math.exp(lt))
    return {"t_i": t_i, "K": float(k_of_s(sv)), "beta": eta / (G * t_i), "s": sv,
            "G_i": G, "eta_i": eta}


def two_peak_prony(ginf: float, g1: float, g2: float, lam1: float, lam2: float,
                   width: float = 0.5, per_decade: int = 8) -> Prony:
    """A two-peak spectrum: log-normal peaks of weights ``g1``, ``g2`` (x ginf) at ``lam1``,
    ``lam2`` (s), ``width`` decades (sd), discretised at ``per_decade`` over +-3 widths."""
    lam, G = [], []
    for g, lc in ((g1, lam1), (g2, lam2)):
        x = np.arange(-3 * width, 3 * width + 1e-12, 1.0 / per_decade)
        w = np.exp(-0.5 * (x / width) ** 2)
        lam.append(lc * 10.0 ** x)
        G.append(g * ginf * w / w.sum())
    lam, G = np.concatenate(lam), np.concatenate(G)
    order = np.argsort(lam)
    return Prony(ginf, G[order], lam[order])


def _loss_tangent_cases(extra=(), families=(0, 2, 3, 4)) -> list[tuple]:
    from .scales import scales, sphere_mass

    M, R, U0, nu, ginf = 0.0343, 0.0127, 0.3, 0.5, 4.0e5
    t0 = float(scales(ginf, R, U0, nu, M=M).t0)
    cases = [(0, Prony(ginf, [g1 * ginf], [lam * t0]), M, R, U0, nu, lam * t0)
             for g1 in (0.1, 0.3, 1.0, 3.0, 10.0) for lam in np.logspace(-3, 3, 13)]
    cases += [(4, two_peak_prony(ginf, 1.0, 3.0, r * t0, 100 * r * t0), M, R, U0, nu, r * t0)
              for r in np.logspace(-4, 2, 13)]
    br = Eq10Law(T=1.517e-3, q=0.362, C=0.87 * 1.4e6 / 3)
    for d in (0.0064, 0.0127, 0.0254, 0.0508):
        for v in (0.03, 0.2, 1.7):
            cases.append((2, br, float(sphere_mass(d / 2, 7.8e3)), d / 2, v, nu, br.T))
    cases += [(*c, math.nan) for c in extra]
    return [c for c in cases if c[0] in families]


def loss_tangent_calibration_set(extra=(), c_omega: float | None = None, log=None,
                                 families=(0, 2, 3, 4)) -> dict[str, np.ndarray]:
    """Scenes of the loss-tangent rung, each solved by (7), the rule and the full model
    (rtol 1e-8): the one-mode solids and the BR balls of :func:`calibration_set`, two-peak
    spectra (:func:`two_peak_prony`: weights 1 and 3 x G_inf, peaks 2 decades apart, the
    impact swept across both), and ``extra``: (family code, Prony, M, R, U0, nu) tuples (the
    pyvisco material when present: family 3).  Returns arrays ``family`` (0 one mode, 2 BR,
    3 extra, 4 two peaks), ``indicator``, ``err_lt``, ``err7``, ``x`` (t_i/lambda; t_i/T for BR),
    ``K_full``, ``K_lt``, ``K_7``."""
    cases = _loss_tangent_cases(extra, families)
    rows = []
    for n, (fam, mat, Mb, Rb, Ub, nub, lam) in enumerate(cases):
        a7 = impact_approx7(*approx7_moduli(mat), Mb, Rb, Ub, nub)
        prony = prony_of(mat, a7["t_i"])
        ind = approx7_indicator(prony, a7["t_i"], a7["G_i"])
        lt = impact_loss_tangent(prony, Mb, Rb, Ub, nub, c_omega, t_guess=a7["t_i"])
        h = solve_hereditary_fast(prony, Mb, Rb, Ub, nub, rtol=FULL_RTOL)
        e_lt = max(abs(lt["K"] / h.K - 1), abs(lt["t_i"] / h.t_i - 1))
        e7 = max(abs(a7["K"] / h.K - 1), abs(a7["t_i"] / h.t_i - 1))
        rows.append((fam, ind, e_lt, e7, h.t_i / lam, h.K, lt["K"], a7["K"]))
        if log is not None and (n + 1) % 40 == 0:
            log.info("loss-tangent calibration: %d/%d scenes", n + 1, len(cases))
    a = np.array(rows)
    names = ("family", "indicator", "err_lt", "err7", "x", "K_full", "K_lt", "K_7")
    return {k: a[:, i] for i, k in enumerate(names)}
