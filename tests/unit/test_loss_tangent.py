"""The loss-tangent rung (issue 22): the dynamic moduli against a numerical Fourier transform of
G(t), the rule's Kelvin-Voigt limit against Eqs. (8)-(9), and its bound against the full
hereditary model (solve_hereditary_fast) on scenes of the calibration set."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from viscoimpact.hereditary import Prony
from viscoimpact.hereditary_fast import solve_hereditary_fast
from viscoimpact.ladder import (
    FULL_RTOL,
    RUNGS,
    approx7_bound,
    approx7_indicator,
    approx7_moduli,
    impact_approx7,
    impact_loss_tangent,
    loss_tangent_bound,
    restitution,
    two_peak_prony,
)
from viscoimpact.loss_tangent import C_OMEGA, dynamic_moduli, tan_delta
from viscoimpact.scales import impact, scales

M, R, U0, NU, GINF = 0.0343, 0.0127, 0.3, 0.5, 4.0e5
T0 = float(scales(GINF, R, U0, NU, M=M).t0)


def test_dynamic_moduli_are_the_fourier_transform_of_G():
    p = Prony(1e6, [3e6, 1e6], [1e-3, 0.1])
    for w in (0.3, 10.0, 2e3):
        # G*(omega) = G_inf + i omega int_0^inf (G(t) - G_inf) exp(-i omega t) dt
        def dg(t):
            return float(p.modulus(t)) - p.g_inf

        s = quad(dg, 0, np.inf, weight="sin", wvar=w, limit=400)[0]
        c = quad(dg, 0, np.inf, weight="cos", wvar=w, limit=400)[0]
        gp, gpp = dynamic_moduli(p, w)
        assert gp == pytest.approx(p.g_inf + w * s, rel=1e-8)
        assert gpp == pytest.approx(w * c, rel=1e-8)
        assert tan_delta(p, w) == pytest.approx(w * c / (p.g_inf + w * s), rel=1e-8)


def test_kelvin_voigt_limit_is_eqs_8_9():
    # one mode 1e6 times faster than the impact: G' = G, G'' = eta omega, any C_OMEGA
    G, eta = 1e6, 30.0
    lam = 1e-10
    p = Prony(G, [eta / lam], [lam])
    lt = impact_loss_tangent(p, M, R, U0, NU)
    ref = impact(G, eta, R, U0, NU, M=M)
    assert lt["K"] == pytest.approx(float(ref.K), rel=1e-5)
    assert lt["t_i"] == pytest.approx(float(ref.t_i), rel=1e-5)


@pytest.mark.parametrize("family, mat", [
    ("slow mode", Prony(GINF, [0.1 * GINF], [100 * T0])),
    ("mode at t_i", Prony(GINF, [1.0 * GINF], [1.0 * T0])),
    ("fast mode", Prony(GINF, [3.0 * GINF], [0.01 * T0])),
    ("stiff slow mode", Prony(GINF, [10.0 * GINF], [10 * T0])),
    ("two peaks", two_peak_prony(GINF, 1.0, 3.0, 0.1 * T0, 10 * T0)),
    ("two peaks below", two_peak_prony(GINF, 1.0, 3.0, 1e-3 * T0, 0.1 * T0)),
])
def test_bound_covers_the_full_model(family, mat):
    a7 = impact_approx7(*approx7_moduli(mat), M, R, U0, NU)
    ind = approx7_indicator(mat, a7["t_i"], a7["G_i"])
    lt = impact_loss_tangent(mat, M, R, U0, NU, t_guess=a7["t_i"])
    h = solve_hereditary_fast(mat, M, R, U0, NU, rtol=FULL_RTOL)
    err = max(abs(lt["K"] / h.K - 1), abs(lt["t_i"] / h.t_i - 1))
    err7 = max(abs(a7["K"] / h.K - 1), abs(a7["t_i"] / h.t_i - 1))
    assert err <= loss_tangent_bound(ind) or err > 0.3 and loss_tangent_bound(ind) >= 0.3
    assert err <= 1.05 * err7  # never worse than (7) here (equal in the fast limit)


def test_rung_serves_between_7_and_full():
    # a slow mode: (7)'s bound above 1e-2, the rule's below (calibration scene 10)
    mat = Prony(GINF, [0.1 * GINF], [100 * T0])
    r = restitution(mat, M, R, U0, NU, tol=1e-2)
    assert r.approx7_bound > 1e-2 > r.loss_tangent_bound
    assert r.level.startswith("loss_tangent:")
    h = solve_hereditary_fast(mat, M, R, U0, NU, rtol=FULL_RTOL)
    assert abs(r.K / h.K - 1) <= r.bound and abs(r.t_i / h.t_i - 1) <= r.bound
    assert [n for n, _ in RUNGS] == ["approx7", "loss_tangent", "full"]


def test_willert_small_damping():
    # small beta: K = 1 - c11 beta (Eq. 11) with beta = tan delta(omega_i)/C_OMEGA
    from viscoimpact.energy import eq11_coefficient

    p = Prony(GINF, [0.02 * GINF], [100 * T0])
    lt = impact_loss_tangent(p, M, R, U0, NU)
    td = float(tan_delta(p, C_OMEGA / lt["t_i"]))
    assert lt["beta"] == pytest.approx(td / C_OMEGA, rel=1e-9)
    c11 = float(eq11_coefficient())
    assert 1 - lt["K"] == pytest.approx(c11 * td / C_OMEGA, rel=0.02)
    assert math.isfinite(approx7_bound(0.1))


@pytest.mark.slow
def test_calibration_set_is_bounded_and_c_omega_is_the_minimax():
    """The whole calibration set but the pyvisco material (one-mode solids, BR, two peaks):
    the served bound covers every error against the full model (capped at 0.3), and C_OMEGA
    beats its neighbours on the one-mode solids (the minimax it was chosen as)."""
    from viscoimpact.ladder import loss_tangent_calibration_set

    cal = loss_tangent_calibration_set(families=(0, 2, 4))
    bound = np.array([loss_tangent_bound(i) for i in cal["indicator"]])
    assert np.all(bound >= np.minimum(cal["err_lt"], 0.3))
    one = cal["family"] == 0
    best = cal["err_lt"][one].max()
    for c in (C_OMEGA - 0.05, C_OMEGA + 0.05, math.pi):
        other = loss_tangent_calibration_set(c_omega=c, families=(0,))
        assert other["err_lt"].max() > best
    # the rule beats (7) on every family's median
    for f in (0, 2, 4):
        s = cal["family"] == f
        assert np.median(cal["err_lt"][s]) < np.median(cal["err7"][s])
