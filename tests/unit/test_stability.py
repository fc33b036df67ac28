"""Failure modes of the naive methods for Eqs. (8)-(9), and their absence from the project's solver.

Why the paper's fixed-step second-order Runge-Kutta loses its order
-------------------------------------------------------------------
Second order needs a right-hand side with two bounded derivatives along the path.  Eq. (8) has
``(3/2) g2 y^{1/2} u`` and ``y(tau) ~ tau`` at the start, so the force grows like
``tau^{1/2}``: its second derivative ~ ``tau^{-3/2}`` is unbounded.  The trapezoid/midpoint
error of a step at ``tau_k = k h`` is ~ ``h^3 tau_k^{-3/2}``; summed over the steps it is
``h^{3/2} sum_k k^{-3/2}`` = O(h^{3/2}), dominated by the first few steps.  With ``g2 = 0``
(Hertz) the first singular term is ``g1 y^{3/2}`` ~ ``tau^{3/2}``, whose sum converges to
O(h^2): the same code is second order there, which the control test checks.  At detachment
``y_e^{3/2}`` ~ ``(tau_i - tau)^{3/2}`` is again not smooth, and the last step overshoots into
``y_e < 0``, where ``y_e^{1/2}`` is NaN unless the code clamps it.  The stops found by linear
interpolation between two steps are second order at best, with an error that depends on where
the stop falls inside the step, so the convergence is also erratic at small s.

The scipy methods take their trial stages at ``y_e < 0`` too (with sqrt(y) every one of them
then fails at detachment); LSODA stalls on the ``y^{1/2}`` start with a tight tolerance; Radau
at a loose tolerance stops stage 1 at a spurious ``u = 0`` of its collocation polynomial.
"""

from __future__ import annotations

import numpy as np
import pytest
from mpmath import mp, mpf

from viscoimpact import solve_impact
from viscoimpact.bench import methods as bench
from viscoimpact.reference import reference_impact

#: step sizes of the order measurement: halving from 0.01
DTS = 0.01 / 2.0 ** np.arange(5)


def _ref(s: float, dps: int = 20) -> dict:
    g1, g2 = bench.paper_coefficients(np.array([s]))
    r = reference_impact(float(g1[0]), float(g2[0]), dps=dps)
    with mp.workdps(dps):
        out = {k: float(r[k]) for k in ("K", "tau_i", "tau_m", "y_m")}
        out["tau_i1"] = float(r["tau_i"] * mpf(float(g1[0])) ** (mpf(2) / 5))
    return {"g1": g1, "g2": g2, **out}


@pytest.fixture(scope="module")
def ref_s1():
    return _ref(1.0)


def _order(dts, errors) -> float:
    """Slope of log(error) against log(dt): the observed order."""
    return float(np.polyfit(np.log(dts), np.log(errors), 1)[0])


def test_rk2_is_second_order_on_hertz_impact():
    """Control: g2 = 0 is smooth enough; tau_i against the closed form (Panovko [1])."""
    exact = float((mpf(4) / 5) ** (mpf(3) / 5) * mp.beta(mpf(2) / 5, mpf(1) / 2))
    err = [abs(float(bench.solve_rk2(1.0, 0.0, dt)["tau_i"][0]) / exact - 1) for dt in DTS]
    assert _order(DTS, err) == pytest.approx(2.0, abs=0.15), err


def test_rk2_order_drops_to_three_halves_with_viscosity(ref_s1):
    """s = 1: the y^{1/2} start makes the paper's RK2 an order-3/2 method in K and tau_i."""
    r = [bench.solve_rk2(ref_s1["g1"], ref_s1["g2"], dt) for dt in DTS]
    err_k = [abs(x["K"][0] / ref_s1["K"] - 1) for x in r]
    err_tau = [abs(x["tau_i"][0] / ref_s1["tau_i"] - 1) for x in r]
    for err in (err_k, err_tau):
        p = _order(DTS, err)
        assert 1.3 < p < 1.7, (p, err)
    # and every run's last step overshot into y_e < 0 (clamped here)
    assert all(x["negative"][0] > 0 for x in r)


def test_rk2_without_clamp_returns_nan(ref_s1):
    r = bench.run_method("rk2_nan", 1e-3, ref_s1["g1"], ref_s1["g2"])
    assert r["negative"][0] > 0 and np.isnan(r["K"][0])
    st = bench.classify(r["raw"], bench.relative_error(r["K"], ref_s1["K"]),
                        bench.relative_error(r["tau_i1"], ref_s1["tau_i1"]), 1.0)
    assert bench.STATUS[st[0]] == "nan"


def test_rk2_does_not_finish_at_large_s():
    """s = 1e8: tau_i ~ 7e4 needs ~7e7 steps of dt = 1e-3; the step bound stops it."""
    g1, g2 = bench.paper_coefficients(np.array([1e8]))
    r = bench.run_method("rk2", 1e-3, g1, g2, max_steps=10**6)
    assert bench.RAW_STATUS[r["raw"][0]] == "dnf"


@pytest.mark.parametrize(("method", "raw"), [("rk45_nan", "failed"), ("dop853_nan", "failed"),
                                             ("radau_nan", "failed"),
                                             ("lsoda_nan", "missed_event")])
def test_scipy_with_plain_sqrt_fails_at_detachment(ref_s1, method, raw):
    """Trial stages at y_e < 0 give NaN; no scipy method then finds the stop y_e = 0."""
    r = bench.run_method(method, 1e-6, ref_s1["g1"], ref_s1["g2"])
    assert r["negative"][0] > 0
    assert bench.RAW_STATUS[r["raw"][0]] == raw
    assert np.isnan(r["K"][0])


@pytest.mark.parametrize("method", ["rk45", "dop853", "radau", "lsoda"])
def test_scipy_clamped_overshoots_but_finishes(ref_s1, method):
    r = bench.run_method(method, 1e-8, ref_s1["g1"], ref_s1["g2"])
    assert r["negative"][0] > 0
    assert bench.RAW_STATUS[r["raw"][0]] == "finished"
    assert abs(r["K"][0] / ref_s1["K"] - 1) < 1e-5


def test_lsoda_stalls_on_the_square_root_start():
    g1, g2 = bench.paper_coefficients(np.array([1e-4]))
    r = bench.run_method("lsoda", 1e-10, g1, g2, max_nfev=20_000)
    assert bench.RAW_STATUS[r["raw"][0]] == "dnf"
    # ... in stage 1: it never reached u = 0
    assert np.isnan(r["tau_m"][0])


def test_radau_stops_at_a_wrong_event_at_loose_tolerance(ref_s1):
    r = bench.run_method("radau", 1e-4, ref_s1["g1"], ref_s1["g2"])
    assert bench.RAW_STATUS[r["raw"][0]] == "finished"
    assert abs(r["y_m"][0] / ref_s1["y_m"] - 1) > 0.5  # stopped far from maximal compression
    st = bench.classify(r["raw"], bench.relative_error(r["K"], ref_s1["K"]),
                        bench.relative_error(r["tau_i1"], ref_s1["tau_i1"]), 1e-2,
                        bench.relative_error(r["y_m"], ref_s1["y_m"]))
    assert bench.STATUS[st[0]] == "wrong_event"


def test_paper_coefficients():
    s = np.logspace(-10, 10, 41)
    g1, g2 = bench.paper_coefficients(s)
    assert np.all((g1 > 0) & (g2 > 0))
    np.testing.assert_allclose(g1 + g2, 1.0, rtol=3e-16)
    np.testing.assert_allclose(g2 / g1**0.6, s, rtol=1e-14)


def test_solver_has_none_of_these_failures_over_s_1e_8_to_1e8():
    """The project's solver from s = 1e-8 to 1e8, in both scalings: always finite, K in
    [0, 1] and decreasing in s, the same K and tau_i(1, s) in both (scaling law after
    Eq. 9)."""
    s = np.logspace(-8, 8, 161)
    g1, g2 = bench.paper_coefficients(s)
    out = []
    for a, b in ((g1, g2), (np.ones_like(s), s)):
        r = solve_impact(a, b)
        assert np.all(np.isfinite(r.K)) and np.all(np.isfinite(r.tau_i)) and np.all(r.tau_i > 0)
        assert np.all((r.K >= 0) & (r.K <= 1))
        assert np.all(np.diff(r.K) < 0)
        out.append((r.K, r.tau_i * a**0.4))
    np.testing.assert_allclose(out[0][0], out[1][0], rtol=1e-12)
    np.testing.assert_allclose(out[0][1], out[1][1], rtol=1e-12)


@pytest.mark.parametrize("s", [1e-8, 1.0, 1e8])
def test_solver_against_reference_at_the_ends(s):
    ref = _ref(s)
    for rtol in (1e-15, 1e-8):
        r = bench.solve_taylor(ref["g1"], ref["g2"], rtol)
        assert bench.RAW_STATUS[r["raw"][0]] == "finished"
        assert r["negative"][0] == 0
        tol = 1e-12 if rtol == 1e-15 else 1e-6
        assert abs(r["K"][0] / ref["K"] - 1) < tol, (rtol, r["K"][0], ref["K"])
        assert abs(r["tau_i1"][0] / ref["tau_i1"] - 1) < tol, (rtol, r["tau_i1"][0])
