"""Input checks and limits of solve_impact (issue: NaN, negative or infinite inputs)."""

import numpy as np
import pytest

from viscoimpact import solve_impact
from viscoimpact.model import S_MAX, trajectory


@pytest.mark.parametrize("bad", [np.nan, -1.0, np.inf, -np.inf, "x", [1.0, np.nan]])
@pytest.mark.parametrize("arg", ["g1", "g2"])
def test_bad_values_raise_naming_the_argument(arg, bad):
    kwargs = {"g1": 1.0, "g2": 0.5, arg: bad}
    with pytest.raises(ValueError, match=rf"^{arg} must"):
        solve_impact(**kwargs)


def test_other_bad_input():
    with pytest.raises(ValueError, match="both zero"):
        solve_impact([1.0, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="must not exceed"):
        solve_impact(1.0, 10 * S_MAX)
    with pytest.raises(ValueError, match="rtol"):
        solve_impact(1.0, 1.0, rtol=0.0)
    with pytest.raises(ValueError, match="g1 = 0"):
        trajectory(0.0, 1.0)


def test_purely_viscous_limit():
    # g1 = 0: u = 1 - g2 y^{3/2} (first integral of Eq. 8), the sphere creeps to y = g2^{-2/3}
    r = solve_impact(0.0, [0.5, 2.0, 8.0])
    np.testing.assert_array_equal(r.K, 0.0)
    assert np.all(np.isinf(r.tau_i)) and np.all(np.isinf(r.tau_m)) and np.all(np.isinf(r.beta))
    np.testing.assert_allclose(r.y_m, np.array([0.5, 2.0, 8.0]) ** (-2 / 3), rtol=1e-15)
    # and the solver approaches it continuously as g1 -> 0 at fixed g2
    near = solve_impact(1e-12, 2.0)
    assert near.K < 1e-15 and near.y_m == pytest.approx(2.0 ** (-2 / 3), rel=1e-6)


def test_broadcasting_and_shapes():
    r = solve_impact(np.array([[1.0], [2.0]]), np.array([0.0, 0.1, 1.0]))
    assert r.K.shape == (2, 3)
    assert solve_impact(1.0, 0.3).K.shape == ()
