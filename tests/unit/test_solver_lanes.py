"""solve_impact's SIMD-lane kernel: batch independence, the ends of the floating-point range
(against the exact scaling law of Eqs. 8-9 and the 30-digit reference) and bounded loops."""

from __future__ import annotations

import time

import numpy as np
import pytest
from mpmath import mp, mpf

from viscoimpact import model
from viscoimpact.model import NL, NL_SMALL, solve_impact
from viscoimpact.reference import reference_impact


def test_result_does_not_depend_on_the_batch():
    # every lane does the same floating-point operations: a point's result is bitwise the
    # same alone, in a small batch (NL_SMALL lanes) or a large one (NL lanes), in any order
    rng = np.random.default_rng(5)
    m = 3 * NL + 5
    g1 = 10 ** rng.uniform(-3, 3, m)
    g2 = 10 ** rng.uniform(-6, 6, m) * g1**0.6
    full = solve_impact(g1, g2)
    perm = rng.permutation(m)
    shuffled = solve_impact(g1[perm], g2[perm])
    few = solve_impact(g1[:NL_SMALL + 1], g2[:NL_SMALL + 1])
    for q in ("K", "tau_i", "tau_m", "y_m", "steps"):
        a = getattr(full, q)
        np.testing.assert_array_equal(getattr(shuffled, q), a[perm])
        np.testing.assert_array_equal(getattr(few, q), a[:NL_SMALL + 1])
        for i in (0, m // 2, m - 1):
            assert getattr(solve_impact(g1[i], g2[i]), q) == a[i]


@pytest.mark.parametrize("g1", [1e300, 1e-300])
def test_extreme_g1_obeys_the_scaling_law(g1):
    # K(s) and tau_i g1^{2/5} at s = 0.3 for g1 at the ends of the double range, against the
    # reference at g1 = 1 (the unscaled system is integrated: p ~ g1^{-1/5}, H ~ g1^{-1/5})
    s = 0.3
    ref = reference_impact(1.0, s)
    r = solve_impact(g1, s * g1**0.6)
    with mp.workdps(30):
        assert abs(mpf(float(r.K)) / ref["K"] - 1) < 1e-13
        assert abs(mpf(float(r.tau_i)) * mpf(g1) ** 0.4 / ref["tau_i"] - 1) < 1e-13


def test_largest_doubles_finish():
    # used to loop forever (2 g1 overflowed, then a NaN step was halved without end)
    solve_impact(1.0, 1.0)  # compiled
    t0 = time.perf_counter()
    r = solve_impact([1e308, 1.7e308, 5e-324], [1.0, 1e180, 0.0])
    assert time.perf_counter() - t0 < 1.0
    assert np.all(np.isfinite(r.K)) and np.all(np.isfinite(r.tau_i))
    assert r.K[0] == pytest.approx(1.0, abs=1e-14)  # s = 1.6e-185: elastic
    traj = model.trajectory(1e308, 1.0)
    assert traj["K"] == pytest.approx(1.0, abs=1e-14)


def test_step_limit_raises(monkeypatch):
    monkeypatch.setattr(model, "MAX_STEPS", 3)
    with pytest.raises(RuntimeError, match="did not converge.*MAX_STEPS"):
        solve_impact(1.0, [0.3, 1e4])
