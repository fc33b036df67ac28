"""trajectory() samples the steps of the lane kernel (issue 21: one Taylor kernel): its samples
against an independent integration of the same equations by scipy's DOP853, and its ends
against solve_impact's own results."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from viscoimpact.model import solve_impact, trajectory


def _dop853(rhs, z0, s_end, at):
    sol = solve_ivp(rhs, (0.0, s_end), z0, method="DOP853", rtol=1e-13, atol=1e-15,
                    dense_output=True)
    return sol.sol(at)


@pytest.mark.parametrize("g1, g2", [(1.0, 0.3), (2.0, 1e-3), (0.5, 10.0)])
def test_samples_lie_on_an_independent_solution(g1, g2):
    tr = trajectory(g1, g2)
    r = solve_impact(g1, g2)
    one = tr["stage"] == 1
    sigma, p, u, tau = tr["sigma"], tr["x"], tr["u"], tr["tau"]
    # stage 1, Eq. (8) in p = sqrt(y), dtau = 2 p dsigma, from p = 0, u = 1
    z = _dop853(lambda _s, z: [z[1], -2 * g1 * z[0] ** 4 - 3 * g2 * z[0] ** 2 * z[1],
                               2 * z[0]], [0.0, 1.0, 0.0], sigma[one][-1], sigma[one])
    for got, want in ((p[one], z[0]), (u[one], z[1]), (tau[one], z[2])):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-10)
    # stage 2, Eq. (9) in p = sqrt(y_e), from p_m = sqrt(y_m), u = 0, tau = tau_m; trajectory
    # continues sigma from the end of stage 1
    start = sigma[one][-1] + 0.5 * tr["weight"][one][-1]
    s2 = sigma[~one] - start
    z = _dop853(lambda _s, z: [-z[1] - g2 * z[0] ** 3, 2 * g1 * z[0] ** 4, 2 * z[0]],
                [np.sqrt(float(r.y_m)), 0.0, float(r.tau_m)], s2[-1], s2)
    for got, want in ((p[~one], z[0]), (u[~one], z[1]), (tau[~one], z[2])):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-10)
    # the samples are Gauss nodes inside solve_impact's steps: they end before its events
    assert tau[one][-1] < float(r.tau_m) < tau[~one][0] and tau[-1] < float(r.tau_i)
    assert tr["K"] == float(r.K) and tr["tau_i"] == float(r.tau_i)
