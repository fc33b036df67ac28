"""The shooting driver of the numbalsoda peers (viscoimpact.bench.peers._shooting_driver) with a
stand-in integrator, so that it is tested where numbalsoda (it needs gfortran) is missing: the
stage ends found by marching and regula falsi on classical RK4 legs give K and tau_i of the
project's Taylor solver (an independent method) to the accuracy of the legs."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from viscoimpact.bench.peers import _shooting_driver
from viscoimpact.model import solve_impact

pytestmark = pytest.mark.slow  # ~10 s of numba compilation

STAGE1, STAGE2 = 1, 2  # stand-ins for the cfunc addresses of the two right-hand sides


@njit
def _rhs(f, y, d):
    """The peers' stage systems in sigma (module docstring of viscoimpact.bench.peers)."""
    p = y[0]
    p2 = p * p
    dy = np.empty(3)
    if f == STAGE1:
        dy[0] = y[1]
        dy[1] = -2.0 * d[0] * p2 * p2 - 3.0 * d[1] * p2 * y[1]
    else:
        dy[0] = -y[1] - d[1] * p2 * p
        dy[1] = 2.0 * d[0] * p2 * p2
    dy[2] = 2.0 * p
    return dy


@njit
def _rk4(f, y0, t, d, rtol, atol):
    """numbalsoda's call (solution at the times t, success) by 2000 classical RK4 steps."""
    h = (t[1] - t[0]) / 2000
    y = y0.copy()
    for _ in range(2000):
        k1 = _rhs(f, y, d)
        k2 = _rhs(f, y + 0.5 * h * k1, d)
        k3 = _rhs(f, y + 0.5 * h * k2, d)
        k4 = _rhs(f, y + h * k3, d)
        y = y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    sol = np.empty((2, 3))
    sol[0] = y0
    sol[1] = y
    return sol, True


def test_shooting_ends_the_stages_where_the_solver_does():
    run = _shooting_driver(_rk4, STAGE1, STAGE2)
    g1 = np.array([1.0, 0.5, 2.0, 1.0])
    g2 = np.array([0.0, 0.1, 1.0, 3.0])
    K, tau_i = np.empty(4), np.empty(4)
    status = np.ones(4, dtype=np.int64)
    run(g1, g2, 1e-10, 1e-22, K, tau_i, status)
    ref = solve_impact(g1, g2)
    assert np.all(status == 0)
    np.testing.assert_allclose(K, ref.K, rtol=1e-11)
    np.testing.assert_allclose(tau_i, ref.tau_i, rtol=1e-11)
