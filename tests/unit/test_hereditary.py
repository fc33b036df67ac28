"""The full hereditary impact (viscoimpact.hereditary) against what it must reproduce: Hertz for
an elastic spectrum, Eqs. (8)-(9) for one fast mode (approximation (7) exact in that limit), the
elastic limit of a slow mode, an independent brute-force solution of Eqs. (1)-(6) as printed
(tests/reference_hereditary.py), and its own convergence in step and tolerance."""

from __future__ import annotations

from functools import partial

import numpy as np
import pytest
import xarray as xr
from reference_hereditary import richardson
from scipy.integrate import quad

from viscoimpact import solve_impact
from viscoimpact.hereditary import Prony, solve_hereditary_reference
from viscoimpact.replication.approx7 import br_material, br_prony, impact_approx7
from viscoimpact.scales import HERTZ_TAU_I, impact, scales, sphere_mass
from viscoimpact.spectrum import effective_viscosity, relaxation_modulus, spectrum

# Radau solves of 37-mode series, seconds each: make test, not make test-unit
pytestmark = pytest.mark.slow

M, R, U0, NU, GINF = 0.0343, 0.0127, 0.3, 0.5, 4.0e5  # a 2.54 cm steel ball on rubber
T0 = float(scales(GINF, R, U0, NU, M=M).t0)


def test_elastic_spectrum_is_hertz():
    r = solve_hereditary_reference(Prony(GINF, [], []), M, R, U0, NU)
    assert abs(r.K - 1) < 1e-11
    assert abs(r.tau_i / HERTZ_TAU_I - 1) < 1e-11
    assert abs(r.h_end) < 1e-12 * r.h_m


def test_slow_mode_is_elastic():
    """lambda >> t_i: the mode is a spring, Hertz with G_inf + G_1, K = 1 - O(t_i/lambda)."""
    g1 = 2.0
    errs = []
    for lam in (1e3, 1e4):
        r = solve_hereditary_reference(Prony(GINF, [g1 * GINF], [lam * T0]), M, R, U0, NU)
        errs.append((1 - r.K, r.tau_i * (1 + g1) ** 0.4 / HERTZ_TAU_I - 1))
    assert 0 < errs[1][0] < 2e-3 and abs(errs[1][1]) < 2e-3
    assert 8 < errs[0][0] / errs[1][0] < 12  # first order in t_i/lambda


def test_fast_mode_is_eqs_8_9():
    """One fast mode of fixed viscosity eta = G_1 lambda: Eqs. (8)-(9) with g1 = 1,
    g2 = eta/(G_inf t0), with an error linear in lambda."""
    eta = 0.3 * GINF * T0
    ref = solve_impact(1.0, eta / (GINF * T0))
    errs = []
    for lam in (1e-4, 1e-5):
        r = solve_hereditary_reference(Prony(GINF, [eta / (lam * T0)], [lam * T0]), M, R, U0,
                                       NU)
        errs.append((r.K / float(ref.K) - 1, r.tau_i / float(ref.tau_i) - 1))
    assert abs(errs[1][0]) < 1e-5 and abs(errs[1][1]) < 1e-5
    assert 9 < errs[0][0] / errs[1][0] < 11 and 9 < errs[0][1] / errs[1][1] < 11


@pytest.mark.parametrize("g1, lam", [(2.0, 0.5), (5.0, 0.3)])
def test_against_brute_force(g1, lam):
    """Intermediate lambda ~ t_i/5, where (7) is poor: the independent brute-force solution of
    Eqs. (1)-(6) as printed (creep function, Stieltjes sums; Richardson-extrapolated)."""
    ref = richardson(g1, lam, n=1500)
    r = solve_hereditary_reference(Prony(GINF, [g1 * GINF], [lam * T0]), M, R, U0, NU)
    assert abs(r.K / ref["K"] - 1) < 1e-4, (r.K, ref)
    assert abs(r.tau_i / ref["tau_i"] - 1) < 1e-5, (r.tau_i, ref)
    assert r.constraint < 1e-10  # Eq. (5) holds along stage 2


@pytest.fixture(scope="module")
def br():
    mat = br_material()
    prony = br_prony(mat["C"], mat["T"], mat["q"], 1e-9, 1e3, 3, dashpot=True)
    return mat, prony


def test_convergence_in_step_and_tolerance(br):
    """BR spectrum (37 modes): a coarse run (rtol 1e-6, loading steps <= 1/50) and the default
    (1e-8, 1/100) against a fine one (1e-9, 1/200): measured 3e-10 and 6e-12 (against 1e-11)."""
    mat, prony = br
    Rb = 0.0127
    Mb = float(sphere_mass(Rb, mat["rho_steel"]))
    fine = solve_hereditary_reference(prony, Mb, Rb, 0.3, mat["nu"], rtol=1e-9, n_steps=200)
    coarse = solve_hereditary_reference(prony, Mb, Rb, 0.3, mat["nu"], rtol=1e-6, n_steps=50)
    default = solve_hereditary_reference(prony, Mb, Rb, 0.3, mat["nu"])
    assert abs(coarse.K / fine.K - 1) < 1e-7 and abs(coarse.t_i / fine.t_i - 1) < 1e-7
    assert abs(default.K / fine.K - 1) < 1e-8 and abs(default.t_i / fine.t_i - 1) < 1e-8
    assert 0 < fine.K < 1 and fine.h_end > 0  # the surface has not recovered at detachment


def test_prony_series_of_the_br_spectrum(br):
    """G(t) of the Prony series against C + int H e^{-t/lambda} dln lambda (quadrature) over the
    impact times, and the fast-mode viscosity against C T + int_0^t H dlambda."""
    mat, prony = br
    H = partial(spectrum, T=mat["T"], q=mat["q"], C=mat["C"])
    for t in (1e-4, 1e-3, 1e-2, 1e-1):
        exact = mat["C"] + quad(lambda x, t=t: H(np.exp(x)) * np.exp(-t / np.exp(x)),
                                np.log(t) - 40, np.log(t) + 60, limit=400, epsrel=1e-12)[0]
        assert abs(float(prony.modulus(t)) / exact - 1) < 1e-4, t  # measured <= 3.4e-5
    t = 2e-3
    g_i, eta_i = prony.approx7(t)
    eta_exact = float(effective_viscosity(t, mat["T"], mat["q"], mat["C"]))
    assert abs(eta_i / eta_exact - 1) < 0.05  # discrete split at t vs the continuous one


def test_approx7_is_the_papers_eq_10(br):
    """Approximation (7) with Eq. (10): self-consistent t_i gives beta = (T/t_i)^q exactly and
    the duration of Eqs. (8)-(9) at G_i(t_i), eta_i(t_i)."""
    mat, _ = br
    Gi = partial(relaxation_modulus, T=mat["T"], q=mat["q"], C=mat["C"])
    ei = partial(effective_viscosity, T=mat["T"], q=mat["q"], C=mat["C"])
    Rb = 0.0254
    Mb = float(sphere_mass(Rb, mat["rho_steel"]))
    a = impact_approx7(Gi, ei, Mb, Rb, 0.1, mat["nu"])
    assert abs(a["beta"] / (mat["T"] / a["t_i"]) ** mat["q"] - 1) < 1e-10
    direct = impact(Gi(a["t_i"]), ei(a["t_i"]), Rb, 0.1, mat["nu"], M=Mb)
    assert abs(float(direct.t_i) / a["t_i"] - 1) < 1e-12


def test_bad_input():
    with pytest.raises(ValueError, match="U0"):
        solve_hereditary_reference(Prony(GINF, [], []), M, R, -1.0, NU)
    with pytest.raises(ValueError, match="rtol"):
        solve_hereditary_reference(Prony(GINF, [], []), M, R, U0, NU, rtol=0.1)
    with pytest.raises(ValueError, match="g_inf"):
        Prony(0.0, [], [])
    with pytest.raises(ValueError, match="lam"):
        Prony(GINF, [1.0], [-1.0])


def test_replication_rows():
    """The rows handed to the replication table: columns, ids, values consistent with the
    datasets, verdicts following the tolerance; and the BR finding itself (full K above (7))."""
    from viscoimpact.replication.approx7 import approx7_rows, br_dataset, one_mode_dataset

    br = br_dataset([0.0254], [0.03, 1.7], rtol=1e-7)
    alt = br_dataset([0.0254], [0.03, 1.7], rtol=1e-7, dashpot=False)
    one = one_mode_dataset([1e-2, 1.0], [1.0], rtol=1e-7)
    # the datasets' full model (the fast solver) against Radau, the independent reference
    mat = br_material()
    prony = br_prony(mat["C"], mat["T"], mat["q"], 1e-9, 1e3, 3, dashpot=True)
    Mb, Rb = float(sphere_mass(0.0127, mat["rho_steel"])), 0.0127
    for j, v in enumerate((0.03, 1.7)):
        ref = solve_hereditary_reference(prony, Mb, Rb, v, mat["nu"], rtol=1e-10, n_steps=200)
        assert abs(float(br["K_full"][0, j]) / ref.K - 1) < 1e-7
        assert abs(float(br["t_full"][0, j]) / ref.t_i - 1) < 1e-7
    assert "solve_hereditary_fast" in br.attrs["solver"]
    rows = approx7_rows(br, one, tol=0.1, br_alt=alt)
    assert list(rows.columns) == ["id", "quantity", "paper_value", "reproduced_value", "unit",
                                  "rel_diff", "verdict", "note"]
    assert rows["id"].is_unique
    k = rows[rows["id"] == "approx7.K.d2.54cm_U0.03"].iloc[0]
    assert k["paper_value"] == pytest.approx(float(br["K_7"][0, 0]), rel=1e-15)
    assert k["reproduced_value"] == pytest.approx(float(br["K_full"][0, 0]), rel=1e-15)
    finite = rows["paper_value"].notna()
    np.testing.assert_allclose(rows.loc[finite, "rel_diff"],
                               rows.loc[finite, "reproduced_value"]
                               / rows.loc[finite, "paper_value"] - 1, rtol=1e-12)
    assert set(rows["verdict"]) <= {"agrees", "differs", "range"}
    # the finding holds with either reading of the Newtonian part C T, and the row says so
    for ds in (br, alt):
        assert np.all(ds["K_full"].values > 2 * ds["K_7"].values)
        assert np.all(ds["t_full"].values < ds["t_7"].values)
    assert (br.attrs["newtonian_part"], alt.attrs["newtonian_part"]) == ("kept", "dropped")
    other = rows[rows["id"] == "approx7.K.max_over_range.other_dashpot"].iloc[0]
    assert other["reproduced_value"] == pytest.approx(float(np.abs(alt["dK"]).max()), rel=1e-15)
    assert other["verdict"] == "differs" and "does not depend" in other["note"]
    assert "C T dropped" in other["note"]


def test_scattered_grid_gathers_to_the_whole():
    """Split invariance of the scattered approx7 jobs: the BR grid solved one ball at a time
    and the one-mode grid one G_1 at a time, gathered, are identical (values, coordinates,
    attributes) to one call over the whole grid; parts that disagree are refused."""
    from viscoimpact.replication.approx7 import br_dataset, gather, one_mode_dataset

    kw = {"rtol": 1e-6}
    whole = br_dataset([0.0064, 0.0254], [0.3], per_decade=1, **kw)
    parts = [br_dataset([d], [0.3], per_decade=1, **kw) for d in (0.0064, 0.0254)]
    xr.testing.assert_identical(gather(parts, "diameter"), whole)
    whole = one_mode_dataset([1e-2, 1.0], [0.3, 3.0], **kw)
    parts = [one_mode_dataset([1e-2, 1.0], [g], **kw) for g in (0.3, 3.0)]
    xr.testing.assert_identical(gather(parts, "g1"), whole)
    with pytest.raises(ValueError, match="part 1 differs from part 0 in attributes"):
        gather([parts[0], parts[1].assign_attrs(solver_rtol=1e-9)], "g1")
    with pytest.raises(ValueError):  # a different lambda grid is not the same sweep
        gather([parts[0], one_mode_dataset([1e-2, 2.0], [3.0], **kw)], "g1")
    with pytest.raises(ValueError, match="no datasets"):
        gather([], "g1")
