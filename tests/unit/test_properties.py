"""Property-based tests of the solver, Eqs. (8)-(9), over g1, g2 log-uniform in [1e-8, 1e8].

Each property is a consequence of the equations that the solver does not use: bounds, order,
the scaling invariance of Eqs. (8)-(9), and the energy balance along the computed path (the
dissipated work is integrated here from `trajectory` samples, independently of K = u_e^2).
On CI (CI=true) hypothesis runs derandomized (profile "ci" in conftest.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.special import beta as B

from viscoimpact.model import S_MAX, solve_impact, trajectory

#: steps per impact stay far below this anywhere in the range (measured <= 173 for s up to
#: 6e12; the solver's own hard stop is MAX_STEPS per stage)
STEP_BOUND = 1000
#: K = u_e^2 can exceed 1 by rounding alone near the elastic limit (measured up to 1.8e-15,
#: e.g. solve_impact(1e-3, 0.0).K = 1 + 4.4e-16); energy gained beyond this is a bug
K_ROUNDING = 1e-14


def log_uniform(lo: float, hi: float):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)


G = log_uniform(1e-8, 1e8)
PARAMS = settings(max_examples=150, deadline=None)


def _finite(r) -> None:
    for name in ("tau_m", "y_m", "tau_i", "u_e", "K", "beta", "s"):
        v = np.asarray(getattr(r, name))
        assert np.all(np.isfinite(v)), (name, v, float(r.g1), float(r.g2))


@PARAMS
@given(g1=G, g2=G)
def test_bounds_and_order(g1, g2):
    r = solve_impact(g1, g2)
    _finite(r)
    assert 0.0 <= r.K <= 1.0 + K_ROUNDING
    assert 0.0 < r.tau_m < r.tau_i
    assert r.y_m > 0.0
    assert 0 < r.steps < STEP_BOUND


@PARAMS
@given(a=st.tuples(G, G), b=st.tuples(G, G))
def test_k_decreases_with_beta(a, b):
    # two independent draws: K depends on s only and beta(s) increases with s, so ordering
    # the draws by beta orders their K the other way
    ra, rb = solve_impact(*a), solve_impact(*b)
    if ra.beta > rb.beta:
        ra, rb = rb, ra
    assert ra.s <= rb.s or math.isclose(ra.s, rb.s, rel_tol=1e-12)
    assert ra.K >= rb.K or math.isclose(ra.K, rb.K, rel_tol=1e-12)


@PARAMS
@given(g1=G, g2=G, lam=log_uniform(1e-6, 1e6))
def test_scaling_invariance(g1, g2, lam):
    # tau -> g1^{-2/5} tau, y -> g1^{-2/5} y maps Eqs. (8)-(9) onto g1 = 1, g2 = s: K and
    # tau_i g1^{2/5} depend on s = g2/g1^{3/5} only.  The solver integrates the unscaled system.
    r = solve_impact(g1, g2)
    q = solve_impact(lam * g1, lam**0.6 * g2)
    assert q.K == pytest.approx(float(r.K), rel=1e-11, abs=1e-300)
    assert q.tau_i * (lam * g1) ** 0.4 == pytest.approx(float(r.tau_i * g1**0.4), rel=1e-11)
    assert q.tau_m * (lam * g1) ** 0.4 == pytest.approx(float(r.tau_m * g1**0.4), rel=1e-11)


def dissipated_work(g1: float, g2: float) -> tuple[float, float, float]:
    """(W1, W2, K): the work of the viscous force in each stage, integrated in sigma from the
    trajectory's Gauss samples, and K.

    Stage 1, Eq. (8): d/dtau[u^2/2 + (2/5) g1 y^{5/2}] = -(3/2) g2 y^{1/2} u^2, and with
    p = sqrt(y), dtau = 2 p dsigma the power is 3 g2 p^2 u^2 per unit sigma.
    Stage 2, Eq. (9): d/dtau[u^2/2 + (2/5) g1 y_e^{5/2}] = g1 y_e^{3/2} u
    + g1 y_e^{3/2} (-u - g2 y_e^{3/2}) = -g1 g2 y_e^3, i.e. 2 g1 g2 p^7 per unit sigma.
    The energy is 1/2 at impact and K/2 at detachment, so 1 - K = 2 (W1 + W2).
    """
    tr = trajectory(g1, g2)
    w, p, u, stage = tr["weight"], tr["x"], tr["u"], tr["stage"]
    one = stage == 1
    w1 = math.fsum(w[one] * 3.0 * g2 * p[one] ** 2 * u[one] ** 2)
    w2 = math.fsum(w[~one] * 2.0 * g1 * g2 * p[~one] ** 7)
    return w1, w2, tr["K"]


@settings(max_examples=100, deadline=None)
@given(g1=G, g2=G)
def test_energy_balance(g1, g2):
    w1, w2, k = dissipated_work(g1, g2)
    assert w1 >= 0.0 and w2 >= 0.0
    assert 1.0 - k == pytest.approx(2.0 * (w1 + w2), abs=1e-12)
    assert k == pytest.approx(float(solve_impact(g1, g2).K), abs=1e-15)


@settings(max_examples=100, deadline=None)
@given(log_s=st.one_of(st.floats(-40.0, -12.0), st.floats(12.0, 40.0)),
       g1=log_uniform(1e-8, 1e8))
def test_extreme_s_works_or_raises_clearly(log_s, g1):
    g2 = 10.0**log_s * g1**0.6
    assume(g2 > 0.0 and math.isfinite(g2))
    try:
        r = solve_impact(g1, g2)
    except ValueError as err:
        assert "s = g2/g1^(3/5) must not exceed" in str(err)
        assert g2 / g1**0.6 > S_MAX * (1 - 1e-12)
        return
    _finite(r)
    assert 0.0 <= r.K <= 1.0 + K_ROUNDING
    assert 0.0 < r.tau_m < r.tau_i
    assert 0 < r.steps < STEP_BOUND


@pytest.mark.parametrize("g1", [1e-300, 1e-200, 1e-100, 1e-8, 1.0, 1e8, 1e100, 1e200, 1e300])
def test_extreme_g1_elastic_is_hertz(g1):
    # g2 = 0: u^2 + (4/5) g1 y^{5/2} = 1, so y_m = (5/(4 g1))^{2/5} and
    # tau_i = 2 tau_m = (4/5) y_m B(2/5, 1/2) (integral of dy/u, x = (y/y_m)^{5/2})
    y_m = (1.25 / g1) ** 0.4
    tau_i = 0.8 * y_m * B(0.4, 0.5)
    r = solve_impact(g1, 0.0)
    assert r.K == pytest.approx(1.0, rel=1e-13)
    assert r.y_m == pytest.approx(y_m, rel=1e-13)
    assert r.tau_i == pytest.approx(tau_i, rel=1e-13)
    assert r.tau_m == pytest.approx(tau_i / 2, rel=1e-13)
    assert 0 < r.steps < STEP_BOUND
