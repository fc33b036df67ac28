"""Sensitivities of the full hereditary model to every Prony weight (issue 23 item 2), the exact
tangent (``method="tangent"``) against independent references: central differences of the fast
solver at a tight tolerance, central differences of the Radau reference, and two closed forms
(an all-elastic series is Hertz's impact, t_i proportional to G^{-2/5}; a mode much slower than
the impact is elastic too; the first-order perturbation of Hertz's impact by one weak mode, by
quadrature on Hertz's path), for a one-mode, a two-peak and the 37-mode BR series, impacts from
fast (l/t small) to slow."""

from __future__ import annotations

import functools
import inspect
import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from viscoimpact.hereditary import Prony, solve_hereditary_reference
from viscoimpact.hereditary_fast import (
    hereditary_sensitivities,
    solve_hereditary_fast,
    solve_hereditary_fast_batch,
)
from viscoimpact.replication.approx7 import br_material, br_prony
from viscoimpact.scales import HERTZ_TAU_I, scales, sphere_mass

RHO = 7.8e3
NU = 0.5
ONE = Prony(1e6, np.array([3e6]), np.array([1e-4]))
# two peaks, one faster and one slower than the impacts, and a weight of zero
TWO = Prony(1e6, np.array([4e6, 2e6, 0.0, 3e6, 1e6]), np.array([1e-6, 3e-6, 1e-4, 3e-3, 1e-2]))


def _full(solve):
    """The solver on every mode of the series (the tangent's model): without the reduction
    of the series where the solver offers one."""
    if "reduce" in inspect.signature(solve).parameters:
        return functools.partial(solve, reduce=False)
    return solve


def _impacts(d, u):
    d = np.asarray(d, dtype=float)
    return sphere_mass(d / 2, RHO), d / 2, np.asarray(u, dtype=float)


# small ball fast (t_i ~ 20 us), middle, large ball slow (t_i ~ 0.5 ms)
IMPACTS = _impacts([0.0064, 0.0254, 0.0508], [1.7, 0.3, 0.03])


def _perturbed(prony, k, h):
    """prony with G_k (k >= 0) or g_inf (k = -1) raised by h (Pa)."""
    if k < 0:
        return Prony(prony.g_inf + h, prony.G, prony.lam)
    G = prony.G.copy()
    G[k] += h
    return Prony(prony.g_inf, G, prony.lam)


def _central(solve, prony, k, rel):
    """Second-order differences of (K, t_i) in G_k (k = -1: g_inf), step rel * g_inf:
    central, or one-sided (-3 f(0) + 4 f(h) - f(2 h)) / 2h at a weight of zero."""
    h = rel * prony.g_inf
    if k >= 0 and prony.G[k] < h:
        r = [solve(_perturbed(prony, k, m * h)) for m in (0, 1, 2)]
        return tuple((-3 * np.asarray(getattr(r[0], f)) + 4 * np.asarray(getattr(r[1], f))
                      - np.asarray(getattr(r[2], f))) / (2 * h) for f in ("K", "t_i"))
    a, b = solve(_perturbed(prony, k, h)), solve(_perturbed(prony, k, -h))
    return (np.asarray(a.K) - np.asarray(b.K)) / (2 * h), \
        (np.asarray(a.t_i) - np.asarray(b.t_i)) / (2 * h)


def _columns(s, ks):
    """(dK, dt) of the sensitivity s at the weights ks (-1: g_inf), shape (impacts, len(ks))."""
    dK = np.stack([s.dK_dG[:, k] if k >= 0 else s.dK_dginf for k in ks], axis=1)
    dt = np.stack([s.dt_dG[:, k] if k >= 0 else s.dt_dginf for k in ks], axis=1)
    return dK, dt


def _fd_columns(prony, ks, impacts, rtol=1e-11, rel=1e-4):
    def solve(p):
        return _full(solve_hereditary_fast_batch)(p, *impacts, NU, rtol=rtol)

    cols = [_central(solve, prony, k, rel) for k in ks]
    return np.stack([c[0] for c in cols], axis=1), np.stack([c[1] for c in cols], axis=1)


def _rel_err(got, ref):
    """Largest error of each impact's row relative to the row's largest derivative."""
    return np.max(np.abs(got - ref), axis=1) / np.max(np.abs(ref), axis=1)


@pytest.fixture(scope="module")
def br():
    mat = br_material()
    return br_prony(mat["C"], mat["T"], mat["q"], 1e-9, 1e3, 3, dashpot=True)


@pytest.mark.parametrize("name", ["one", "two", "br"])
def test_tangent_is_the_derivative_of_the_solver(name, br):
    """At a tight tolerance the tangent is the derivative of the model: central differences
    of the solver at rtol 1e-11 (step 1e-4 g_inf: truncation ~1e-8, noise ~1e-7)."""
    prony = {"one": ONE, "two": TWO, "br": br}[name]
    n = prony.G.size
    ks = list(range(n)) if n < 8 else [0, 1, 5, 12, 20, 27, 33, n - 1]
    ks.append(-1)
    s = hereditary_sensitivities(prony, *IMPACTS, NU, rtol=1e-10)
    assert s.method == "tangent"
    dK, dt = _columns(s, ks)
    fK, ft = _fd_columns(prony, ks, IMPACTS)
    assert np.all(_rel_err(dK, fK) < 2e-6)
    assert np.all(_rel_err(dt, ft) < 2e-6)


def test_tangent_at_the_working_tolerance(br):
    """At rtol 1e-6 (the inversion's) the tangent, the derivative of the discrete solution with
    its steps frozen, is the model's to the solver's error: ~1e-5 (up to 5e-5) for the
    weights; d/dg_inf, a sum of terms that nearly cancel for a fast impact (which sees the
    glassy modulus), to ~2-5e-4 of the row's largest derivative, as forward differences of
    the solver; at rtol 1e-8, ~1e-6 and ~1e-5-1e-4."""
    ks = [0, 3, 9, 15, 21, 27, 36, -1]
    fK, ft = _fd_columns(br, ks, IMPACTS)
    for rtol, tol, tol_w in ((1e-6, 1e-3, 1e-4), (1e-8, 2e-4, 2e-5)):
        s = hereditary_sensitivities(br, *IMPACTS, NU, rtol=rtol)
        dK, dt = _columns(s, ks)
        assert np.all(_rel_err(dK, fK) < tol)
        assert np.all(_rel_err(dt, ft) < tol)
        assert np.all(_rel_err(dK[:, :-1], fK[:, :-1]) < tol_w)
        assert np.all(_rel_err(dt[:, :-1], ft[:, :-1]) < tol_w)
    old = hereditary_sensitivities(br, *IMPACTS, NU, rtol=1e-6, method="difference")
    oK, ot = _columns(old, ks)
    assert old.method == "difference"
    assert np.all(_rel_err(oK, fK) < 1e-2) and np.all(_rel_err(ot, ft) < 1e-2)
    # the same K and t_i, bit for bit, as the plain solve: recording changes nothing
    b = _full(solve_hereditary_fast_batch)(br, *IMPACTS, NU, rtol=1e-6)
    s = hereditary_sensitivities(br, *IMPACTS, NU, rtol=1e-6)
    assert np.array_equal(s.K, b.K) and np.array_equal(s.t_i, b.t_i)


@pytest.mark.slow
def test_tangent_against_radau_reference():
    """Central differences of the Radau reference (an independent solver: the memories as
    ODEs, the unloading through the inverse operator) for the one-mode series, one impact."""
    M, R, U0 = (float(v[1]) for v in IMPACTS)
    s = hereditary_sensitivities(ONE, M, R, U0, NU, rtol=1e-10)
    for k in (0, -1):
        fK, ft = _central(lambda p: solve_hereditary_reference(p, M, R, U0, NU, rtol=1e-11),
                          ONE, k, 1e-3)
        dK, dt = (s.dK_dG[0, k], s.dt_dG[0, k]) if k >= 0 else (s.dK_dginf[0], s.dt_dginf[0])
        assert abs(dK / fK - 1) < 1e-4
        assert abs(dt / ft - 1) < 1e-4


def test_elastic_series_is_hertz():
    """Weights all zero: Hertz's impact whatever the relaxation times, K = 1 and
    t_i = HERTZ_TAU_I t0 with t0 proportional to G_inf^{-2/5} (Eqs. 8-9 scales): dK/dG_inf = 0
    and dt_i/dG_inf = -(2/5) t_i / G_inf exactly."""
    p = Prony(2e6, np.zeros(3), np.array([1e-6, 1e-4, 1e-2]))
    M, R, U0 = IMPACTS
    s = hereditary_sensitivities(p, M, R, U0, NU, rtol=1e-8)
    t0 = scales(p.g_inf, R, U0, NU, M=M).t0
    assert np.allclose(s.t_i, HERTZ_TAU_I * t0, rtol=1e-7)
    assert np.allclose(s.K, 1.0, atol=1e-8)
    assert np.all(np.abs(s.dK_dginf) * p.g_inf < 1e-7)
    assert np.allclose(s.dt_dginf, -0.4 * s.t_i / p.g_inf, rtol=1e-6)
    # a weight switched on lowers K at first order, more for a mode near the impact's time
    assert np.all(s.dK_dG < 0)


def test_slow_mode_is_elastic():
    """A mode 1e8 times slower than the impact stays at its instantaneous value: the impact is
    Hertz's with G_inf + G_1, so dt_i/dG_1 = dt_i/dG_inf = -(2/5) t_i/(G_inf + G_1) and K = 1
    with dK/dG_1 = 0, up to O(t_i/lam) = 1e-8 (dK/dg_inf to the solver's error, ~1e-6)."""
    M, R, U0 = (float(v[1]) for v in IMPACTS)
    t_i = _full(solve_hereditary_fast)(Prony(3e6, np.zeros(0), np.zeros(0)), M, R, U0, NU).t_i
    p = Prony(1e6, np.array([2e6]), np.array([1e8 * t_i]))
    s = hereditary_sensitivities(p, M, R, U0, NU, rtol=1e-9)
    assert abs(s.t_i[0] / t_i - 1) < 1e-7
    for d in (s.dt_dG[0, 0], s.dt_dginf[0]):
        assert abs(d / (-0.4 * t_i / 3e6) - 1) < 1e-5
    assert abs(s.dK_dG[0, 0]) * 3e6 < 1e-5 and abs(s.dK_dginf[0]) * 3e6 < 1e-5


def _weak_mode_dK(lk):
    """dK/dg at g = 0 for one mode of relaxation time lk (units of t0): the first-order
    perturbation of Hertz's impact (u' = -y^{3/2}, y' = u, contact time 2 tau_m, symmetric).
    K = 1 - 2 int f dy; along Hertz's path the loading adds the memory R = int_0^tau
    exp(-(tau - t)/lk) phi dt (phi = 1.5 sqrt(y) u), and the unloading at tau = 2 tau_m - s (s =
    tau_1, the mirror time) adds 1.5 sqrt(y) (Lambda + A) (Ting's x^2 = y + Lambda + A) and the
    memory exp(-2 (tau_m - s)/lk) R(s), with Lambda + A = F2 - F1 on the loading
    branch: F1(s) = int_s^tau_m exp(-(t - s)/lk) u dt, F2(s) = int_s^tau_m exp(-(2 tau_m - s -
    t)/lk) u dt.  DOP853 and adaptive quadrature at 1e-12."""
    def load_rhs(_t, z):
        sy = math.sqrt(max(z[0], 0.0))
        return [z[1], -sy**3, -z[2] / lk + 1.5 * sy * z[1]]

    def stop(_t, z):
        return z[1]

    stop.terminal = True
    a = solve_ivp(load_rhs, (0.0, 10.0), [0.0, 1.0, 0.0], method="DOP853", rtol=1e-13,
                  atol=1e-14, events=stop, dense_output=True)
    tm = float(a.t_events[0][0])

    def back_rhs(s, F):
        u = a.sol(s)[1]
        return [-u + F[0] / lk, -math.exp(-2.0 * (tm - s) / lk) * u + F[1] / lk]

    b = solve_ivp(back_rhs, (tm, 0.0), [0.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-15,
                  dense_output=True)

    def load(s):
        _y, u, R = a.sol(s)
        return R * u

    def unload(s):
        y, u, R = a.sol(s)
        F1, F2 = b.sol(s)
        return (1.5 * math.sqrt(max(y, 0.0)) * (F2 - F1) + math.exp(-2.0 * (tm - s) / lk) * R) * u

    kw = {"epsabs": 1e-14, "epsrel": 1e-12, "limit": 200}
    return -2.0 * (quad(load, 0.0, tm, **kw)[0] - quad(unload, 0.0, tm, **kw)[0])


@pytest.mark.parametrize("lk", [0.03, 0.3, 3.0, 30.0])
def test_weak_mode_is_the_first_order_perturbation_of_hertz(lk):
    M, R, U0 = (float(v[1]) for v in IMPACTS)
    t0 = float(scales(1e6, R, U0, NU, M=M).t0)
    s = hereditary_sensitivities(Prony(1e6, np.zeros(1), np.array([lk * t0])), M, R, U0, NU,
                                 rtol=1e-11)
    assert abs(s.dK_dG[0, 0] * 1e6 / _weak_mode_dK(lk) - 1) < 1e-5


def test_relaxation_times():
    """``times=True``: the derivatives in every lam_k against central differences of the solver
    (step 1e-4 lam_k, rtol 1e-11), the two-peak series; the other fields as without it."""
    s = hereditary_sensitivities(TWO, *IMPACTS, NU, rtol=1e-10, times=True)
    base = hereditary_sensitivities(TWO, *IMPACTS, NU, rtol=1e-10)
    assert base.dK_dlam is None
    assert np.allclose(s.dK_dG, base.dK_dG, rtol=1e-12, atol=0)
    assert np.allclose(s.dt_dginf, base.dt_dginf, rtol=1e-10, atol=0)
    solve = _full(solve_hereditary_fast_batch)
    fK = np.zeros_like(s.dK_dlam)
    ft = np.zeros_like(s.dt_dlam)
    for k in range(TWO.lam.size):
        h = 1e-4 * TWO.lam[k]
        r = []
        for sgn in (1, -1):
            lam = TWO.lam.copy()
            lam[k] += sgn * h
            r.append(solve(Prony(TWO.g_inf, TWO.G, lam), *IMPACTS, NU, rtol=1e-11))
        fK[:, k] = (r[0].K - r[1].K) / (2 * h)
        ft[:, k] = (r[0].t_i - r[1].t_i) / (2 * h)
    # derivatives in lam_k scaled by lam_k (the weight-0 mode has none)
    lam = TWO.lam[None, :]
    assert np.all(_rel_err(s.dK_dlam * lam, fK * lam) < 2e-6)
    assert np.all(_rel_err(s.dt_dlam * lam, ft * lam) < 2e-6)
    assert np.all(s.dK_dlam[:, 2] == 0.0)


def test_bad_method():
    with pytest.raises(ValueError, match=r"method must be one of \['difference', 'tangent'\]; "
                       r"got 'adjoint'"):
        hereditary_sensitivities(ONE, *IMPACTS, NU, method="adjoint")
    with pytest.raises(ValueError, match=r"step must lie in \[1e-8, 0\.1\]; got 0\.5"):
        hereditary_sensitivities(ONE, *IMPACTS, NU, step=0.5)
    with pytest.raises(ValueError, match=r"times=True needs method='tangent'"):
        hereditary_sensitivities(ONE, *IMPACTS, NU, method="difference", times=True)
