"""The fast hereditary solver (viscoimpact.hereditary_fast) against independent references:
the scipy Radau solver of the same problem at tight tolerance (a different formulation and
method: memory ODEs, Eq. (5) differentiated, splines of the loading history), the brute-force
solution of Eqs. (1)-(6) as printed (tests/reference_hereditary.py), Hertz's closed form,
Eqs. (8)-(9) for one fast mode and Hertz with G_inf + G_1 for one slow mode."""

from __future__ import annotations

import numpy as np
import pytest
from reference_hereditary import richardson

from viscoimpact import solve_impact
from viscoimpact.hereditary import Prony, solve_hereditary_reference
from viscoimpact.hereditary_fast import solve_hereditary_fast, solve_hereditary_fast_batch
from viscoimpact.replication.approx7 import br_material, br_prony
from viscoimpact.scales import HERTZ_TAU_I, scales, sphere_mass

M, R, U0, NU, GINF = 0.0343, 0.0127, 0.3, 0.5, 4.0e5  # a 2.54 cm steel ball on rubber
T0 = float(scales(GINF, R, U0, NU, M=M).t0)
#: BR scenes (ball diameter m, speed m/s): the extremes of the Fig. 4b balls and speeds
BR_SCENES = [(0.0064, 1.7), (0.0508, 0.03), (0.0254, 0.3)]


def rel(a, b):
    return abs(a / b - 1)


@pytest.fixture(scope="module")
def br():
    mat = br_material()
    return mat, br_prony(mat["C"], mat["T"], mat["q"], 1e-9, 1e3, 3, dashpot=True)


def ball(mat, d):
    return float(sphere_mass(d / 2, mat["rho_steel"])), d / 2


@pytest.fixture(scope="module")
def br_reference(br):
    """The Radau solver at rtol 1e-10 on the BR scenes (~20 s each): computed once."""
    mat, prony = br
    out = {}
    for d, v in BR_SCENES:
        Mb, Rb = ball(mat, d)
        out[d, v] = solve_hereditary_reference(prony, Mb, Rb, v, mat["nu"], rtol=1e-10,
                                               n_steps=400)
    return out


@pytest.mark.slow
def test_br_against_radau(br, br_reference):
    """37-mode BR series with its Newtonian mode (lambda = 1e-10 s): within 1e-6 at rtol 1e-6
    (measured <= 3e-8) and 1e-8 at the default 1e-8 (measured <= 3e-10) in K and t_i."""
    mat, prony = br
    for (d, v), ref in br_reference.items():
        Mb, Rb = ball(mat, d)
        for rtol, tol in ((1e-6, 1e-6), (1e-8, 1e-8)):
            r = solve_hereditary_fast(prony, Mb, Rb, v, mat["nu"], rtol=rtol)
            assert rel(r.K, ref.K) < tol, (d, v, rtol, r.K, ref.K)
            assert rel(r.t_i, ref.t_i) < tol, (d, v, rtol, r.t_i, ref.t_i)
            assert rel(r.t_m, ref.t_m) < tol and rel(r.h_m, ref.h_m) < tol
            assert abs(r.h_end / ref.h_end - 1) < 100 * tol  # small difference of large terms


def test_elastic_spectrum_is_hertz():
    """No modes: Hertz, K = 1 and tau_i = (4/5)^(3/5) B(2/5, 1/2) (text before Eq. 11)."""
    r = solve_hereditary_fast(Prony(GINF, [], []), M, R, U0, NU, rtol=1e-10)
    assert abs(r.K - 1) < 1e-10
    assert abs(r.tau_i / HERTZ_TAU_I - 1) < 1e-12
    assert abs(r.t_m / r.t_i - 0.5) < 1e-12  # symmetric in time
    assert abs(r.h_end) < 1e-12 * r.h_m


def test_fast_mode_is_eqs_8_9():
    """One fast mode of fixed viscosity eta = G_1 lambda: Eqs. (8)-(9) with g1 = 1,
    g2 = eta/(G_inf t0) (viscoimpact.solve_impact), with an error linear in lambda/t0."""
    eta = 0.3 * GINF * T0
    ref = solve_impact(1.0, eta / (GINF * T0))
    errs = []
    for lam in (1e-4, 1e-5):
        r = solve_hereditary_fast(Prony(GINF, [eta / (lam * T0)], [lam * T0]), M, R, U0, NU,
                                  rtol=1e-10)
        errs.append((r.K / float(ref.K) - 1, r.tau_i / float(ref.tau_i) - 1))
    assert abs(errs[1][0]) < 1e-5 and abs(errs[1][1]) < 1e-5
    assert 9 < errs[0][0] / errs[1][0] < 11 and 9 < errs[0][1] / errs[1][1] < 11


def test_very_fast_mode_is_eqs_8_9():
    """lambda/t0 = 1e-9 (stiffer than the BR Newtonian mode): no step restriction, Eqs. (8)-(9)
    to ~1e-9."""
    eta = 1.0 * GINF * T0
    ref = solve_impact(1.0, 1.0)
    lam = 1e-9 * T0
    r = solve_hereditary_fast(Prony(GINF, [eta / lam], [lam]), M, R, U0, NU, rtol=1e-10)
    assert rel(r.K, float(ref.K)) < 1e-8 and rel(r.tau_i, float(ref.tau_i)) < 1e-8
    assert r.steps < 200


def test_slow_mode_is_elastic():
    """lambda >> t_i: the mode is a spring, Hertz with G_inf + G_1, K = 1 - O(t_i/lambda)."""
    g1 = 2.0
    errs = []
    for lam in (1e3, 1e4):
        r = solve_hereditary_fast(Prony(GINF, [g1 * GINF], [lam * T0]), M, R, U0, NU)
        errs.append((1 - r.K, r.tau_i * (1 + g1) ** 0.4 / HERTZ_TAU_I - 1))
    assert 0 < errs[1][0] < 2e-3 and abs(errs[1][1]) < 2e-3
    assert 9 < errs[0][0] / errs[1][0] < 11  # first order in t_i/lambda
    assert 9 < errs[0][1] / errs[1][1] < 11


@pytest.mark.slow  # Radau references: make test, not make test-unit
def test_one_mode_against_radau_and_brute_force():
    """Intermediate lambda ~ t_i/5 (approximation (7) poor): the Radau solver at rtol 1e-10
    (measured 3e-11) and the brute-force solution of Eqs. (1)-(6) as printed (creep function,
    Stieltjes sums, Richardson-extrapolated; its own error ~1e-5 in K)."""
    g1, lam = 2.0, 0.5
    p = Prony(GINF, [g1 * GINF], [lam * T0])
    r = solve_hereditary_fast(p, M, R, U0, NU, rtol=1e-10)
    radau = solve_hereditary_reference(p, M, R, U0, NU, rtol=1e-10)
    assert rel(r.K, radau.K) < 1e-9 and rel(r.tau_i, radau.tau_i) < 1e-9
    brute = richardson(g1, lam, n=1500)
    assert rel(r.K, brute["K"]) < 1e-4 and rel(r.tau_i, brute["tau_i"]) < 1e-5
    assert r.constraint < 1e-10


def test_convergence_in_rtol(br):
    """BR series: the error against a run at rtol 1e-11 falls with rtol and stays below it."""
    mat, prony = br
    Mb, Rb = ball(mat, 0.0127)
    fine = solve_hereditary_fast(prony, Mb, Rb, 0.3, mat["nu"], rtol=1e-11)
    errs = []
    for rtol in (1e-4, 1e-6, 1e-8):
        r = solve_hereditary_fast(prony, Mb, Rb, 0.3, mat["nu"], rtol=rtol)
        errs.append(max(rel(r.K, fine.K), rel(r.t_i, fine.t_i)))
        assert errs[-1] < rtol
    assert errs[0] > errs[1] > errs[2]
    assert 0 < fine.K < 1 and fine.h_end > 0  # the surface has not recovered at detachment


def test_batch_is_the_single_solver(br):
    """The batch entry over broadcast (M, R, U0) gives what one call per impact gives."""
    mat, prony = br
    d = np.array([0.0064, 0.0254, 0.0508])
    Mb, Rb = sphere_mass(d / 2, mat["rho_steel"]), d / 2
    v = np.array([[0.03], [1.7]])
    b = solve_hereditary_fast_batch(prony, Mb, Rb, v, mat["nu"], rtol=1e-7)
    assert b.K.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            r = solve_hereditary_fast(prony, float(Mb[j]), float(Rb[j]), float(v[i, 0]),
                                      mat["nu"], rtol=1e-7)
            assert b.K[i, j] == r.K and b.t_i[i, j] == r.t_i and b.h_end[i, j] == r.h_end


OK = Prony(GINF, [GINF], [T0])


@pytest.mark.parametrize("kw, name", [
    ({"M": -1.0}, "M"), ({"M": float("nan")}, "M"), ({"R": 0.0}, "R"),
    ({"R": float("inf")}, "R"), ({"U0": -0.3}, "U0"), ({"U0": float("nan")}, "U0"),
    ({"nu": 1.0}, "nu"), ({"nu": -0.1}, "nu"), ({"nu": float("nan")}, "nu"),
    ({"rtol": 0.5}, "rtol"), ({"rtol": 0.0}, "rtol"), ({"rtol": float("nan")}, "rtol"),
    ({"prony": None}, "prony"), ({"prony": {"g_inf": GINF}}, "prony"),
])
def test_bad_input(kw, name):
    args = {"prony": OK, "M": M, "R": R, "U0": U0, "nu": NU} | kw
    with pytest.raises(ValueError, match=name):
        solve_hereditary_fast(**args)
    with pytest.raises(ValueError, match=name):
        solve_hereditary_fast_batch(**args)


def test_bad_prony():
    """An invalid series is refused (by Prony itself, or here if its fields were altered)."""
    with pytest.raises(ValueError, match="lam"):
        Prony(GINF, [1.0], [-1.0])
    bad = Prony(GINF, [1.0], [1.0])
    object.__setattr__(bad, "lam", np.array([np.nan]))
    with pytest.raises(ValueError, match="prony"):
        solve_hereditary_fast(bad, M, R, U0, NU)
    bad = Prony(GINF, [1.0], [1.0])
    object.__setattr__(bad, "G", np.array([1.0, 2.0]))
    with pytest.raises(ValueError, match="prony"):
        solve_hereditary_fast(bad, M, R, U0, NU)
    with pytest.raises(ValueError, match="M"):
        solve_hereditary_fast_batch(OK, [], R, U0, NU)


@pytest.mark.slow
def test_work_precision_dataset():
    """The benchmark on one series, tolerance and scene (~15 s: a Radau reference): every
    variable has long_name and units, the fast solver is accurate and faster than Radau."""
    from viscoimpact.bench.hereditary import hereditary_work_precision

    ds = hereditary_work_precision(per_decade=(1,), rtols=(1e-6,), scenes=((0.0254, 0.3),),
                                   repeats=2)
    for name in list(ds.data_vars) + list(ds.coords):
        assert {"long_name", "units"} <= set(ds[name].attrs), name
    assert float(ds.fast_err_K.max()) < 1e-6 and float(ds.fast_err_t_i.max()) < 1e-6
    assert float(ds.radau_err_K.max()) < 1e-6
    assert 0 < float(ds.time_ratio.max()) < 1
    with pytest.raises(ValueError, match="rtols"):
        hereditary_work_precision(rtols=(1.0,))
