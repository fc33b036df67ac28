"""The relaxation spectrum from impacts without a family: a regularised Prony inversion
through the full hereditary model (issue 23).

The spectrum is a set of non-negative weights ``G_k`` on a log-spaced grid of relaxation
times ``lambda_k`` (``per_decade`` per decade over the data's t_i range widened by ``pad``
each side), plus the equilibrium modulus ``G_inf`` and an optional Newtonian part ``eta`` (a
mode ``FAST_BELOW`` times faster than the grid, which the impacts see as a viscosity).  The
weights are fitted to ln K and ln t_i of every impact (to ln K alone when ``G_inf`` is given)
through the full model, Eqs. (1)-(6) (:func:`viscoimpact.hereditary_fast.
hereditary_sensitivities` gives the model and its Jacobian), with the Tikhonov penalty
``alpha |L w|^2`` on the second differences of the weights over ln lambda (a smooth H):

* **Gauss-Newton with non-negativity**: each step solves the linearised, penalised problem
  exactly as a non-negative least-squares problem (scipy ``nnls``, as pyvisco's Prony fit but
  linearised about the iterate), then halves the step until the penalised objective falls.
* **alpha by generalised cross-validation** (GCV, Golub-Heath-Wahba 1979) of the linearised
  problem about the current iterate: ``V(alpha) = m |r|^2 / (m - tr A)^2`` with ``A`` the
  influence matrix of the free (non-zero) weights; GCV is re-evaluated after each re-fit
  until alpha settles.  Why GCV: it needs no noise level (the users' data come without one)
  and estimates the prediction error, so its minimum is a defined number even on the few
  dozen data of an impact series; the L-curve's corner is ill-defined with the kinks the
  non-negativity puts into the curve, and pyReSpect's Bayesian criterion needs a prior on
  the noise and a sampling of the evidence that costs more Jacobians.  A minimum on the edge
  of the alpha grid is "no minimum found" (an error, nothing written); where V is flat (the
  penalty inactive), the largest alpha of the flat run (:func:`_gcv_choice`).
* **uncertainty**: a parametric bootstrap of the linearised, constrained problem at the
  chosen alpha: data redrawn with the residual scale ``s^2 = |r|^2 / (m - tr A)``, each draw
  solved by nnls (no model solves), their covariance gives the 1-sd bands on H, G_i, eta_i.
  Unlike the posterior covariance ``s^2 (J^T J + alpha L^T L)^{-1}`` it carries the
  non-negativity (which constrains a spectrum far more than a small alpha does); like it, it
  does not carry the smoothing bias (the band is that of the resolved spectrum).
* **the window the impacts sense**: where the averaging kernels of G(t) from the impacts'
  model-resolution matrix are faithful (:mod:`viscoimpact.measurements.prony_window`);
  outside it G(t) is set by the penalty (the prior: the smooth continuation), not the data.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from scipy.optimize import nnls

from ..cf import cf_vars
from ..hereditary import Prony
from ..hereditary_fast import hereditary_sensitivities, solve_hereditary_fast_batch
from ..scales import sphere_mass
from .fit import FORWARD_MODELS, Parametrisation, register, scenes
from .full import MISFIT_ABSOLUTE, MISFIT_FACTOR, law_misfit_message  # noqa: F401 (its home)
from .prony_window import WINDOW_BEYOND, _window, window_criteria  # noqa: F401 (re-export)

#: grid modes per decade and its widening beyond the data's t_i range (each side, factor)
PER_DECADE, PAD = 6.0, 100.0
#: the Newtonian mode sits this factor below the grid's fastest mode
FAST_BELOW = 1e3
#: solver tolerance of the fit (~3e-8 in K and t_i, far below any data error)
RTOL = 1e-6
#: alpha grid of the GCV scan, relative to trace(J^T J)/trace(L^T L)
ALPHA_GRID = np.geomspace(1e-9, 1e5, 57)
#: fewest impacts, and fewest per decade of the data's t_i range
MIN_IMPACTS, MIN_PER_DECADE = 6, 4
#: the t_i range must span at least this factor (one time scale gives no spectrum)
MIN_T_RATIO = 2.0
#: chord (Gauss-Newton with a held Jacobian) iterations per alpha, and GCV rounds
GN_ITER, GCV_ROUNDS = 8, 3
#: GCV values within this relative distance of its minimum count as equal (:func:`_gcv_choice`)
GCV_FLAT = 1e-3
#: draws of the band's bootstrap and its seed (bands reproducible)
BOOT_DRAWS, BOOT_SEED = 300, 23
#: lower bound of G_inf relative to the modulus scale (the solver needs G_inf > 0)
GINF_FLOOR = 1e-4


class SpectrumInversionError(ValueError):
    """The data cannot give a spectrum (too few impacts, one time scale, a grid outside the
    data, no GCV minimum); the message gives the numbers."""


@dataclass(frozen=True)
class PronyFit:
    """A spectrum found from impacts (SI units): the grid ``lam`` (s) and weights ``G`` (Pa),
    ``G_inf`` (Pa), ``eta`` (Pa s, the Newtonian part) with ``cov`` (of G..., G_inf, eta),
    the chosen ``alpha`` with the GCV curve (``alphas``, ``gcv``), the resolution diagonal
    ``resolution`` over the grid and the sensed ``window`` (s, s), the model at the solution
    (``K_fit``, ``t_fit``), the residuals (ln model - ln data, K then t_i), the residual scale
    ``sigma`` (of ln K, ln t_i), the number of Jacobians and the wall time (s)."""

    lam: np.ndarray
    G: np.ndarray
    G_inf: float
    eta: float
    lam_fast: float
    cov: np.ndarray
    alpha: float
    alphas: np.ndarray
    gcv: np.ndarray
    resolution: np.ndarray
    window: tuple[float, float]
    K_fit: np.ndarray
    t_fit: np.ndarray
    residuals: np.ndarray
    sigma: float
    dof: float
    n_jacobians: int
    seconds: float
    info: dict = field(default_factory=dict)

    @property
    def dln(self) -> float:
        """Grid spacing in ln lambda."""
        return float(np.log(self.lam[1] / self.lam[0]))

    def prony(self) -> Prony:
        """The spectrum as a Prony series (the Newtonian part as its fast mode)."""
        return to_prony(self.lam, self.G, self.G_inf, self.eta, self.lam_fast)

    def G_sd(self) -> np.ndarray:
        """The 1-sd band of the weights G_k (Pa)."""
        return np.sqrt(np.clip(np.diag(self.cov)[:self.lam.size], 0, None))

    def _sd(self, a: np.ndarray) -> np.ndarray:
        """The 1-sd band of ``a @ [G..., G_inf, eta]``, row by row."""
        return np.sqrt(np.clip(np.einsum("ij,jk,ik->i", a, self.cov, a), 0, None))

    def H(self) -> tuple[np.ndarray, np.ndarray]:
        """H(lambda_k) = G_k / dln lambda (Pa) and its 1-sd band."""
        return self.G / self.dln, self.G_sd() / self.dln

    def relaxation(self, t) -> tuple[np.ndarray, np.ndarray]:
        """The relaxation modulus G(t) = G_inf + sum G_k exp(-t/lam_k) (Pa) and its 1-sd
        band (the Newtonian part, a delta at t = 0, left out)."""
        t = np.atleast_1d(np.asarray(t, float))
        a = np.concatenate([np.exp(-t[:, None] / self.lam[None, :]), np.ones((t.size, 1)),
                            np.zeros((t.size, 1))], axis=1)
        return a @ np.concatenate([self.G, [self.G_inf, self.eta]]), self._sd(a)

    def moduli(self, t) -> dict[str, np.ndarray]:
        """G_i(t) = G_inf + sum_{lam_k >= t} G_k (Pa) and eta_i(t) = eta + sum_{lam_k < t}
        G_k lam_k (Pa s), approximation (7)'s split of the spectrum, with 1-sd bands."""
        t = np.atleast_1d(np.asarray(t, float))
        slow = self.lam[None, :] >= t[:, None]
        aG = np.concatenate([slow, np.ones((t.size, 1)), np.zeros((t.size, 1))], axis=1)
        aE = np.concatenate([np.where(slow, 0.0, self.lam[None, :]), np.zeros((t.size, 1)),
                             np.ones((t.size, 1))], axis=1)
        x = np.concatenate([self.G, [self.G_inf, self.eta]])
        return {"G_i": aG @ x, "G_i_sd": self._sd(aG), "eta_i": aE @ x, "eta_i_sd": self._sd(aE)}


def to_prony(lam, G, G_inf: float, eta: float, lam_fast: float) -> Prony:
    """A Prony series of grid weights, G_inf and the Newtonian part (mode at lam_fast)."""
    lam = np.asarray(lam, float)
    G = np.asarray(G, float)
    if eta > 0:
        return Prony(float(G_inf), np.concatenate([[eta / lam_fast], G]),
                     np.concatenate([[lam_fast], lam]))
    return Prony(float(G_inf), G, lam)


def prony_parametrisation(lam, lam_fast: float) -> Parametrisation:
    """The Prony-weights spectrum on the grid ``lam`` (s) as a parametrisation of the one
    fitting path (:mod:`.fit`), registered as ``prony_weights``: parameters ``G_0`` ...
    ``G_{n-1}`` (Pa, >= 0), ``G_inf`` (Pa, > 0) and ``eta`` (Pa s, >= 0, the Newtonian mode at
    ``lam_fast`` s); ``law(theta)`` is the :class:`~viscoimpact.laws.Prony` series.  The grid
    is the data's (:func:`grid_for`), so each inversion registers its own."""
    lam = np.asarray(lam, float)
    names = tuple(f"G_{k}" for k in range(lam.size)) + ("G_inf", "eta")

    def law(theta):
        return to_prony(lam, [theta[f"G_{k}"] for k in range(lam.size)], theta["G_inf"],
                        theta["eta"], lam_fast)

    return register(Parametrisation("prony_weights", names, law,
                                    bounds={k: (0.0, np.inf) for k in names},
                                    units={k: " Pa" for k in names[:-1]} | {"eta": " Pa s"}))


def grid_for(t_i, per_decade: float = PER_DECADE, pad: float = PAD,
             lam_range: tuple[float, float] | None = None) -> np.ndarray:
    """The log-spaced grid of relaxation times (s) for impact durations ``t_i`` (s): over
    [min t_i / pad, max t_i * pad], or ``lam_range``, which must contain the t_i range."""
    t = np.asarray(t_i, float)
    lo_t, hi_t = float(t.min()), float(t.max())
    if lam_range is None:
        lo, hi = lo_t / pad, hi_t * pad
    else:
        lo, hi = (float(v) for v in lam_range)
        if not (0 < lo < hi):
            raise SpectrumInversionError(f"lam_range must satisfy 0 < lo < hi; got {lam_range}")
        if lo > lo_t or hi < hi_t:
            raise SpectrumInversionError(
                f"the grid [{lo:.3g}, {hi:.3g}] s does not contain the data's window: impact "
                f"durations t_i from {lo_t:.3g} to {hi_t:.3g} s (the impacts sense relaxation "
                f"times around t_i); widen lam_range to include it")
    if not (isinstance(per_decade, (int, float)) and 1 <= per_decade <= 30):
        raise SpectrumInversionError(f"per_decade must lie in [1, 30]; got {per_decade!r}")
    n = max(int(math.ceil(math.log10(hi / lo) * per_decade)), 3)
    return np.geomspace(lo, hi, n)


def check_data(t_i, n_impacts: int, per_decade: float = PER_DECADE) -> None:
    """Bad data for a spectrum: too few impacts, or all at one time scale (the numbers)."""
    t = np.asarray(t_i, float)
    ratio = float(t.max() / t.min())
    if ratio < MIN_T_RATIO:
        raise SpectrumInversionError(
            f"the impacts are all at one time scale: t_i from {t.min():.4g} to {t.max():.4g} s "
            f"(ratio {ratio:.3g}, need >= {MIN_T_RATIO:g}); a spectrum needs impacts of "
            "different durations (balls of several sizes, a range of speeds)")
    dec = math.log10(ratio)
    need = max(MIN_IMPACTS, int(math.ceil(MIN_PER_DECADE * dec)))
    if n_impacts < need:
        raise SpectrumInversionError(
            f"too few impacts for a spectrum: {n_impacts} given; their t_i span {dec:.2f} "
            f"decades ({t.min():.3g}-{t.max():.3g} s), which needs at least {need} impacts "
            f"({MIN_PER_DECADE} per decade, at least {MIN_IMPACTS})")


def _prony_inputs(diameter, density, speed, K, t_i, nu, G_inf, per_decade) -> dict:
    """The impacts of :func:`invert_prony` checked (SpectrumInversionError naming the
    argument), the balls' R and M, and the durations the grid spans (the data's, or Hertz's
    at G_inf without them)."""
    d = np.atleast_1d(np.asarray(diameter, float))
    n_imp = d.size
    rho = np.broadcast_to(np.asarray(density, float), (n_imp,))
    u = np.broadcast_to(np.asarray(speed, float), (n_imp,))
    k = np.atleast_1d(np.asarray(K, float))
    given = {"diameter": d, "density": rho, "speed": u, "K": k}
    if t_i is not None:
        given["t_i"] = np.atleast_1d(np.asarray(t_i, float))
    for name, a in given.items():
        if a.shape != (n_imp,) or not np.all(np.isfinite(a) & (a > 0)):
            raise SpectrumInversionError(f"{name} must be {n_imp} finite values > 0")
    if np.any(k >= 1):
        i = int(np.argmax(k >= 1))
        raise SpectrumInversionError(f"K[{i}] must lie in (0, 1); got {k[i]!r}")
    R = d / 2
    M = sphere_mass(R, rho)
    if t_i is None and G_inf is None:
        raise SpectrumInversionError(
            "K alone does not fix the time scale of the spectrum: give the impact "
            "durations t_i or the equilibrium modulus G_inf")
    t_est = _hertz_duration(M, R, u, nu, G_inf) if t_i is None else given["t_i"]
    check_data(t_est, n_imp, per_decade)
    return dict(d=d, rho=rho, u=u, k=k, R=R, M=M, t_est=t_est, n_imp=n_imp)


def _dma_curve(dma: dict, t_est: np.ndarray, pad: float, lam_range):
    """The master curve (omega, G', G'', checked) and the grid's range widened to 1/omega."""
    om, Gs, Gl = (np.atleast_1d(np.asarray(dma[key], float))
                  for key in ("omega", "G_stor", "G_loss"))
    if not (om.shape == Gs.shape == Gl.shape and om.size >= 3
            and np.all(np.isfinite(np.concatenate([om, Gs, Gl])))
            and np.all(om > 0) and np.all(Gs > 0) and np.all(Gl > 0)):
        raise SpectrumInversionError(
            "dma: omega, G_stor, G_loss must be equal-length arrays of >= 3 finite values "
            f"> 0; got sizes {om.size}, {Gs.size}, {Gl.size}")
    if lam_range is None:
        t_lo, t_hi = float(t_est.min()) / pad, float(t_est.max()) * pad
        lam_range = (min(t_lo, 1.0 / float(om.max())), max(t_hi, 1.0 / float(om.min())))
    return (om, Gs, Gl), lam_range


class _Problem:
    """The linearised, penalised and bounded least squares of one inversion, in the scaled
    parameters x = [w_1..w_n, w_inf, w_N]: G_k = w_k G_ref, G_inf = w_inf G_ref, the
    Newtonian mode's weight w_N G_ref at lam_fast (eta = w_N G_ref lam_fast).  ``sigma``:
    the standard deviations of ln K, ln t_i and the master curve's ln G', ln G''."""

    def __init__(self, data: dict, t_i, nu, lam, G_inf, newtonian, sigma, rtol, curve):
        self.__dict__.update(data)  # the checked impacts (_prony_inputs): d, rho, u, k, ...
        n = self.n = lam.size
        self.lam, self.nu, self.rtol, self.timed, self.curve = lam, nu, rtol, t_i is not None, curve
        self.lam_fast = lf = float(lam[0] / FAST_BELOW)
        # the modulus scale: G_inf, or the elastic moduli whose Hertz impacts last t_i (~ G^-2/5)
        self.G_ref = float(G_inf) if G_inf is not None else float(np.median(
            (_hertz_duration(self.M, self.R, self.u, nu, 1.0) / self.t_est) ** 2.5))
        self.wK, self.wt, self.wd = (1.0 / (s or 1.0) for s in sigma)
        self.lb = np.concatenate([np.zeros(n), [GINF_FLOOR, 0.0]])
        self.free = np.array([True] * n + [G_inf is None, bool(newtonian)])
        self.L = np.diff(np.eye(n, n + 2), 2, axis=0)  # second differences of the grid
        self.n_jacobians, self.n_imp_rows = 0, self.n_imp * (2 if self.timed else 1)
        self.par = prony_parametrisation(lam, lf)
        self.imp = scenes(self.d, self.rho, self.u, self.k, t_i)
        self.t_range = (float(self.t_est.min()), float(self.t_est.max()))
        if curve is not None:  # the rows of ln G' and ln G'', G' and G'' linear in x
            wl = curve[0][:, None] * np.concatenate([lam, [0.0, lf]])[None, :]
            inf = np.arange(n + 2) == n
            self.A = self.G_ref * np.vstack([np.where(inf, 1.0, wl**2 / (1 + wl**2)),
                                             np.where(inf, 0.0, wl / (1 + wl**2))])
            self.lnG = np.log(np.concatenate(curve[1:]))

    def prony_of(self, x) -> Prony:
        # the Newtonian mode always present (weight 0 allowed): the Jacobian's column order
        n = self.n
        return Prony(float(x[n]) * self.G_ref, np.concatenate([[x[n + 1]], x[:n]]) * self.G_ref,
                     np.concatenate([[self.lam_fast], self.lam]))

    def theta_of(self, x) -> dict:
        v = x * self.G_ref
        v[-1] *= self.lam_fast  # eta = w_N G_ref lam_fast
        return dict(zip(self.par.params, map(float, v), strict=True))

    def residual(self, Km, tm, x):
        r = [self.wK * (np.log(Km) - np.log(self.k))]
        if self.timed:
            r.append(self.wt * (np.log(tm) - np.log(self.t_est)))
        if self.curve is not None:
            r.append(self.wd * (np.log(self.A @ x) - self.lnG))
        return np.concatenate(r)

    def evaluate(self, x):
        """The model at x through the fitting path's full forward model."""
        v = FORWARD_MODELS["full"].evaluate(self.par, self.theta_of(x), self.imp, self.nu,
                               t_range=self.t_range, rtol=self.rtol)
        return self.residual(v["K"], v["t_i"], x), v

    def jacobian(self, x):
        self.n_jacobians += 1
        M, R, u, nu, rtol, prony_of = self.M, self.R, self.u, self.nu, self.rtol, self.prony_of
        s = hereditary_sensitivities(prony_of(x), M, R, u, nu, rtol=rtol)
        # columns in x order: grid, G_inf, Newtonian mode
        dK = np.concatenate([s.dK_dG[:, 1:], s.dK_dginf[:, None], s.dK_dG[:, :1]], axis=1)
        dt = np.concatenate([s.dt_dG[:, 1:], s.dt_dginf[:, None], s.dt_dG[:, :1]], axis=1)
        rows = [self.wK * dK / s.K[:, None]]
        if self.timed:
            rows.append(self.wt * dt / s.t_i[:, None])
        J = np.concatenate(rows) * self.G_ref
        if self.curve is not None:
            J = np.vstack([J, self.wd * self.A / (self.A @ x)[:, None]])
        J[:, ~self.free] = 0.0
        return self.residual(s.K, s.t_i, x), J

    def solve_linear(self, J, r, x0, a):
        """argmin |r + J (x - x0)|^2 + a |L x|^2 over x >= lb (free ones; others fixed)."""
        free, lb, L = self.free, self.lb, self.L
        A = np.vstack([J[:, free], math.sqrt(a) * L[:, free]])
        xf = x0.copy()
        xf[free] = lb[free]
        b = np.concatenate([J @ x0 - r, np.zeros(L.shape[0])]) - \
            np.vstack([J, math.sqrt(a) * L]) @ xf
        z, _ = nnls(A, b, maxiter=50 * A.shape[1])
        out = xf.copy()
        out[free] = lb[free] + z
        return out

    def objective(self, r, x, a):
        return float(r @ r + a * np.sum((self.L @ x) ** 2))

    def gauss_newton(self, x, a, r, J, iters=GN_ITER):
        """Chord iterations with the Jacobian J of the start (each costs one evaluation of
        the model, the Jacobian ~3), then the Jacobian at the end."""
        for _ in range(iters):
            xn = self.solve_linear(J, r, x, a)
            phi = self.objective(r, x, a)
            step = 1.0
            while step > 1e-3:
                xt = x + step * (xn - x)
                rt, _ = self.evaluate(xt)
                if self.objective(rt, xt, a) <= phi:
                    break
                step *= 0.5
            else:
                break
            moved = np.max(np.abs(xt - x)) / max(np.max(np.abs(x)), 1e-12)
            x, r = xt, rt
            if moved < 1e-5:
                break
        r, J = self.jacobian(x)
        return x, r, J

    def influence_trace(self, J, act, a) -> float:
        """tr A of the influence matrix of the parameters ``act`` at penalty ``a``."""
        Jf, Lf = J[:, act], self.L[:, act]
        return float(np.trace(Jf @ np.linalg.pinv(Jf.T @ Jf + a * Lf.T @ Lf) @ Jf.T))

    def gcv_curve(self, J, r, x0, scale):
        m, n, free, lb = r.size, self.n, self.free, self.lb
        out = np.empty(ALPHA_GRID.size)
        for i, ar in enumerate(ALPHA_GRID):
            a = ar * scale
            xa = self.solve_linear(J, r, x0, a)
            rl = r + J @ (xa - x0)
            act = free & ((xa > lb + 1e-12 * max(1.0, np.max(xa))) | (np.arange(n + 2) >= n))
            out[i] = m * float(rl @ rl) / max(m - self.influence_trace(J, act, a), 1e-3) ** 2
        return out


def _gcv_choice(gcv) -> int:
    """The chosen alpha's index: the largest of the run up from V's minimum within GCV_FLAT
    of it (where the penalty no longer acts V is flat: the smoothest, not rounding's pick)."""
    i = int(np.argmin(gcv))
    while i + 1 < gcv.size and gcv[i + 1] <= gcv.min() * (1.0 + GCV_FLAT):
        i += 1
    return i


def _choose_alpha(pb: _Problem, x, alpha, say):
    """The fit at the penalty given (``alpha``) or chosen by GCV (re-fitted until it
    settles): x, r, J at the solution, the penalty a, the GCV curve and alpha_ref."""
    r0, J0 = pb.jacobian(x)
    scale = float(np.trace(J0.T @ J0) / np.trace(pb.L.T @ pb.L))
    if alpha is not None:
        a = float(alpha) * scale
        x, r, J = pb.gauss_newton(x, a, r0, J0)
        x, r, J = pb.gauss_newton(x, a, r, J)
        return x, r, J, a, pb.gcv_curve(J, r, x, scale), scale
    a = 1e-2 * scale
    x, r, J = pb.gauss_newton(x, a, r0, J0)
    gcv = pb.gcv_curve(J, r, x, scale)
    for rnd in range(GCV_ROUNDS):
        i = _gcv_choice(gcv)
        if i in (0, ALPHA_GRID.size - 1):
            raise SpectrumInversionError(
                f"GCV has no interior minimum on alpha/alpha_ref in [{ALPHA_GRID[0]:.0e}, "
                f"{ALPHA_GRID[-1]:.0e}] (minimum at the {'lower' if i == 0 else 'upper'} "
                f"end, V = {gcv[i]:.3g}; {r.size} data, {pb.n} weights): the data do not "
                "fix the penalty; no spectrum written")
        a, a_old = ALPHA_GRID[i] * scale, a
        say("GCV round %d: alpha/alpha_ref = %.3g", rnd, ALPHA_GRID[i])
        if rnd > 0 and abs(math.log(a / a_old)) < math.log(3.0):
            return x, r, J, a, gcv, scale
        x, r, J = pb.gauss_newton(x, a, r, J)
        gcv = pb.gcv_curve(J, r, x, scale)
    return x, r, J, a, gcv, scale


def _band(pb: _Problem, x, r, J, a):
    """A parametric bootstrap of the linearised, constrained problem at the chosen alpha
    (data redrawn with the residual scale, each draw solved by nnls: no new solves of the
    model), so the band carries the non-negativity; s^2 = |r|^2 / (m - tr A).  Returns the
    covariance (SI: G..., G_inf, eta), tr A, s^2, the resolution diagonal over the grid and
    the window's criteria (:func:`window_criteria`, from the impacts' rows)."""
    m, n, free = r.size, pb.n, pb.free
    act = free & ((x > pb.lb + 1e-12) | (np.arange(n + 2) >= n))
    tr = pb.influence_trace(J, act, a)
    s2 = float(r @ r) / max(m - tr, 1.0)
    rng = np.random.default_rng(BOOT_SEED)
    draws = np.array([pb.solve_linear(J, r - math.sqrt(s2) * rng.standard_normal(m), x, a)
                      for _ in range(BOOT_DRAWS)])
    cov_x = np.cov(draws.T)
    Jf, Lf = J[:pb.n_imp_rows][:, free], pb.L[:, free]  # the impacts' rows: the window sensed
    Rm = np.zeros((n + 2, n + 2))
    Rm[np.ix_(free, free)] = np.linalg.pinv(Jf.T @ Jf + a * Lf.T @ Lf) @ (Jf.T @ Jf)
    sd_ln = math.sqrt(s2 * np.mean(1 / np.array([pb.wK, pb.wt if pb.timed else pb.wK]) ** 2))
    crit = window_criteria(pb.lam, Rm, pb.t_range, x, cov_x, sd_ln)
    D = np.concatenate([np.full(n, pb.G_ref), [pb.G_ref, pb.G_ref * pb.lam_fast]])
    return cov_x * np.outer(D, D), tr, s2, np.diag(Rm)[:n].copy(), crit


def invert_prony(diameter, density, speed, K, t_i=None, nu: float = 0.5, G_inf: float | None = None,
              per_decade: float = PER_DECADE, pad: float = PAD,
              lam_range: tuple[float, float] | None = None, newtonian: bool = True,
              sigma_lnK: float | None = None, sigma_lnt: float | None = None,
              alpha: float | None = None, rtol: float = RTOL, dma: dict | None = None,
              sigma_dma: float | None = None, log=None) -> PronyFit:
    """The relaxation spectrum of a polymer from ball impacts (module docstring).

    Parameters
    ----------
    diameter, density, speed : array_like
        Ball diameter (m), density (kg/m^3, scalar or per impact), impact speed (m/s).
    K : array_like
        Restitution coefficient (energy ratio) of each impact, in (0, 1).
    t_i : array_like, optional
        Impact durations (s).  Without them ``G_inf`` (Pa) must be given (K alone does not
        fix the time scale) and the grid spans the durations the model gives.
    nu : float
        Poisson ratio of the polymer.
    G_inf : float, optional
        Equilibrium shear modulus (Pa), held fixed when given.
    per_decade, pad, lam_range : grid: modes per decade over [min t_i / pad, max t_i * pad] s
        or over ``lam_range`` (s, s), which must contain the t_i range.
    newtonian : bool
        Fit a Newtonian part (viscosity) below the grid.
    sigma_lnK, sigma_lnt : float, optional
        Standard deviations of ln K and ln t_i (relative weights of the two; equal by default).
    alpha : float, optional
        Penalty strength relative to trace(J^T J)/trace(L^T L); by default chosen by GCV.
    dma : dict, optional
        A master curve for a joint inversion: ``omega`` (rad/s), ``G_stor``, ``G_loss`` (shear,
        Pa; e.g. the ``curve`` of :func:`viscoimpact.read_material`).  Its ln G' and ln G''
        are fitted beside the impacts (linear in the weights: G' = G_inf + sum G_k w^2 l^2/
        (1 + w^2 l^2), G'' = eta w + sum G_k w l/(1 + w^2 l^2)) with standard deviation
        ``sigma_dma`` (default: that of ln K), and the grid widened to cover 1/omega.  The
        window stays the one the impacts sense (the resolution of their rows alone).

    Raises
    ------
    SpectrumInversionError
        Before any solve for bad data or grid; after the fit if GCV has no interior minimum.
    """
    t_start = time.perf_counter()
    say = log.info if log is not None else (lambda *_a: None)
    data = _prony_inputs(diameter, density, speed, K, t_i, nu, G_inf, per_decade)
    curve, lam_range = (None, lam_range) if dma is None else \
        _dma_curve(dma, data["t_est"], pad, lam_range)
    lam = grid_for(data["t_est"], per_decade, pad, lam_range)
    pb = _Problem(data, t_i, nu, lam, G_inf, newtonian,
                  (sigma_lnK, sigma_lnt, sigma_dma or sigma_lnK), rtol, curve)
    n = pb.n
    # start: half the modulus in G_inf, the rest spread evenly, a little viscosity
    x = np.concatenate([np.full(n, 0.5 / n), [1.0 if G_inf is not None else 0.5,
                                              1e-3 if newtonian else 0.0]])
    x, r, J, a, gcv, scale = _choose_alpha(pb, x, alpha, say)
    cov, tr, s2, res, crit = _band(pb, x, r, J, a)
    _, at = pb.evaluate(x)
    k_rows = pb.n_imp_rows
    weights = np.repeat([pb.wK, pb.wt][:k_rows // pb.n_imp], pb.n_imp)
    return PronyFit(
        lam=lam, G=x[:n] * pb.G_ref, G_inf=float(x[n] * pb.G_ref),
        eta=float(x[n + 1] * pb.G_ref * pb.lam_fast), lam_fast=pb.lam_fast, cov=cov,
        alpha=float(a / scale), alphas=ALPHA_GRID.copy(), gcv=gcv, resolution=res,
        window=_window(crit), K_fit=at["K"], t_fit=at["t_i"],
        residuals=r[:k_rows] / weights, sigma=float(np.sqrt(s2)), dof=tr,
        n_jacobians=pb.n_jacobians, seconds=time.perf_counter() - t_start,
        info={"G_ref": pb.G_ref, "rtol": rtol, "alpha_ref": scale, "window_criteria": crit,
              "dma_residuals": r[k_rows:] / pb.wd if dma is not None else None})


def _hertz_duration(M, R, u, nu, G) -> np.ndarray:
    """The durations (s) of the elastic impacts on the shear modulus G (Pa)."""
    return solve_hereditary_fast_batch(Prony(float(G), np.zeros(0), np.zeros(0)), M, R, u, nu,
                                       rtol=1e-8).t_i


def prony_dataset(fit: PronyFit) -> xr.Dataset:
    """The spectrum of a fit as a small Dataset that :func:`read_prony` reads back: the grid
    ``lam`` (s), weights ``G`` (Pa) with their band ``G_sd``, the resolution, and the
    attributes ``G_inf_Pa``, ``eta_Pa_s``, ``lam_fast_s``, ``window_lo_s``, ``window_hi_s``."""
    return xr.Dataset(
        cf_vars({"G": (fit.G, "Prony weight G_k", "Pa"),
                 "G_sd": (fit.G_sd(), "1-sd band of G_k (bootstrap)", "Pa"),
                 "resolution": (fit.resolution, "diagonal of the model-resolution matrix",
                                "1")}, ("lam",)),
        coords={"lam": ("lam", fit.lam, {"long_name": "relaxation time", "units": "s"})},
        attrs={"title": "relaxation spectrum from impacts (Prony inversion through the full "
               "hereditary model)", "G_inf_Pa": fit.G_inf, "eta_Pa_s": fit.eta,
               "lam_fast_s": fit.lam_fast, "window_lo_s": fit.window[0],
               "window_hi_s": fit.window[1], "alpha": fit.alpha,
               "solver": f"invert_prony, solve_hereditary_fast rtol {fit.info['rtol']:g}"})


def impacts_prony_dataset(imp, nu: float, G_inf: float | None = None, name: str = "",
                          log=None) -> xr.Dataset:
    """The Prony inversion of a measurement file (:class:`~viscoimpact.measurements.read.
    Impacts`): :func:`invert_prony` on its rows (ln K and ln t_i when every row has a contact
    time, else K alone with ``G_inf``, Pa), as :func:`prony_dataset` with the data, the model
    at the solution, G_i and eta_i with their bands and the GCV curve."""
    fit = invert_prony(imp.ball_diameter_m, imp.ball_density_kg_m3, imp.speed_m_s, imp.K,
                       imp.contact_time_s if imp.all_times else None, nu=nu, G_inf=G_inf, log=log)
    ds = prony_dataset(fit)
    t = np.geomspace(fit.lam[0], fit.lam[-1], 61)
    mo = fit.moduli(t)
    H, Hs = fit.H()
    imp_d = ("impact",)
    for k, v in cf_vars({
        "K_data": (imp_d, imp.K, "measured K", "1"),
        "K_fit": (imp_d, fit.K_fit, "K of the full model with the spectrum", "1"),
        "t_data": (imp_d, imp.contact_time_s, "measured t_i (NaN: none)", "s"),
        "t_fit": (imp_d, fit.t_fit, "t_i of the full model with the spectrum", "s"),
        "H": (("lam",), H, "H(lambda_k) = G_k / dln lambda", "Pa"),
        "H_sd": (("lam",), Hs, "1-sd band of H", "Pa"),
        "G_i": (("t",), mo["G_i"], "G_i(t_i) = G_inf + sum_{lambda_k >= t_i} G_k", "Pa"),
        "G_i_sd": (("t",), mo["G_i_sd"], "1-sd band of G_i", "Pa"),
        "eta_i": (("t",), mo["eta_i"], "eta_i(t_i) = eta + sum_{lambda_k < t_i} G_k "
                  "lambda_k", "Pa s"),
        "eta_i_sd": (("t",), mo["eta_i_sd"], "1-sd band of eta_i", "Pa s"),
        "gcv": (("alpha",), fit.gcv, "generalised cross-validation V(alpha)", "1"),
    }).items():
        ds[k] = v
    ds = ds.assign_coords(
        impact=("impact", np.arange(imp.n), {"long_name": "impact", "units": "1"}),
        t=("t", t, {"long_name": "impact duration t_i", "units": "s"}),
        alpha=("alpha", fit.alphas, {"long_name": "penalty / alpha_ref", "units": "1"}))
    ds.attrs.update({"inversion": "prony", "name": name, "source": str(imp.path),
                     "poisson_ratio": float(nu),
                     "sigma_ln": fit.sigma, "n_jacobians": fit.n_jacobians,
                     "equations": "Eqs. (1)-(6) with a Prony spectrum"})
    return ds


def read_prony(path) -> Prony:
    """The spectrum written by the Prony inversion (:func:`prony_dataset`, or the
    ``results/models/br_prony.nc`` of the pipeline) as a :class:`viscoimpact.Prony`
    (Pa, s) that :func:`viscoimpact.restitution` accepts; the Newtonian part is its fast
    mode.  Raises ValueError naming the file and what is missing."""
    from ..io import read_netcdf

    ds = read_netcdf(path)
    missing = [k for k in ("G", "lam") if k not in ds.variables] + \
        [k for k in ("G_inf_Pa", "eta_Pa_s", "lam_fast_s") if k not in ds.attrs]
    if missing:
        raise ValueError(f"{path}: not a Prony spectrum of viscoimpact (missing "
                         f"{', '.join(missing)})")
    return to_prony(ds["lam"].values, ds["G"].values, float(ds.attrs["G_inf_Pa"]),
                    float(ds.attrs["eta_Pa_s"]), float(ds.attrs["lam_fast_s"]))
