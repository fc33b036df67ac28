"""The elastic limit g2 = 0 against Hertz's closed form (paper, text before Eq. 11)."""

import numpy as np
from scipy.special import beta as B

from viscoimpact import solve_impact


def test_hertz_closed_form():
    # energy u^2 + (4/5) g1 y^{5/2} = 1: y_m = (5/(4 g1))^{2/5}; tau_i = 2 tau_m, Panovko [1]
    g1 = np.array([1e-6, 0.3, 1.0, 7.0, 1e6])
    r = solve_impact(g1, 0.0)
    tau_i = (4 / 5) ** 0.6 * B(0.4, 0.5) * g1**-0.4
    np.testing.assert_allclose(r.tau_i, tau_i, rtol=1e-13)
    np.testing.assert_allclose(r.tau_m, tau_i / 2, rtol=1e-13)
    np.testing.assert_allclose(r.y_m, (1.25 / g1) ** 0.4, rtol=1e-13)
    np.testing.assert_allclose(r.K, 1.0, rtol=1e-13)
    assert np.all(r.beta == 0)
