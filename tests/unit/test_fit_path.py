"""One way to do each thing (issue 21): the fitting path's registries and driver, the one
inverse of the universal curve, the vectorised ladder bound (issue 25), the orchestration of an
inversion, and ``impact --tolerance`` through the CLI.  Each against something computed
another way: a bisection, the per-impact Prony series, the solver's (7), the schema, the
scales.impact solver."""

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

from viscoimpact import scales as sc
from viscoimpact.cli import main
from viscoimpact.ladder import (
    Eq10Law,
    approx7_bound,
    approx7_bounds_of,
    approx7_indicator,
    approx7_indicators,
    impact_approx7,
    prony_of,
)
from viscoimpact.laws import ConstantLaw, Prony
from viscoimpact.measurements import fit as F
from viscoimpact.measurements.read import MeasurementsError

REPO = Path(__file__).resolve().parents[2]
BALL = ["--diameter", "0.01", "--density", "7800", "--modulus", "1e6", "--poisson", "0.5"]
BR = Eq10Law(1.517e-3, 0.362, 0.87 * 1.4e6 / 3)


# --- impact --tolerance (the duplicate _tolerance of cli.py) --------------------------------


@pytest.mark.parametrize("tol", ["1e-6", "1e-9", "0.5"])
def test_impact_takes_any_tolerance_in_0_1(capsys, tol):
    rc = main(["impact", *BALL, "--viscosity", "50", "--speed", "0.01", "1", "--json",
               "--tolerance", tol])
    out, _ = capsys.readouterr()
    assert rc == 0
    ref = sc.impact(1e6, 50.0, 0.005, np.array([0.01, 1.0]), 0.5, rho=7800.0)  # the solver
    for j, rec in enumerate(json.loads(out)["impacts"]):
        assert rec["K_rel_error_bound"] <= float(tol)
        assert abs(rec["K"] / ref.K[j] - 1) <= float(tol)


def test_impact_tolerance_out_of_0_1_and_model_tolerance_keep_their_ranges(capsys):
    assert main(["impact", *BALL, "--viscosity", "50", "--speed", "1", "--tolerance", "1"]) == 2
    assert "relative tolerance must lie in (0, 1)" in capsys.readouterr().err
    assert main(["invert", "x.csv", "--poisson", "0.5", "--out", "o", "--model-tolerance",
                 "1e-6"]) == 2
    assert "model tolerance must lie in [0.0001, 0.3]" in capsys.readouterr().err


# --- the one inverse ---------------------------------------------------------------------


def test_eq10_root_is_the_bisection_root():
    """The self-consistent s of Eq. (14) under Eq. (10) by Newton (monotone_root) against a
    plain bisection of the same equation to full precision (the code it replaced)."""
    from viscoimpact import universal

    q, L, nu = 0.362, math.log(1.517e-3 * 4.06e5**0.4), 0.5
    c = 0.4 * math.log(8.0 / (3.0 * (1.0 - nu)))

    def lnx(ls):
        tau = universal.tau_i_of_s(np.exp(ls))
        lb = ls - np.log(tau)
        return L + c - lb / q - np.log(tau) + 0.4 * (1.0 - q) / q * np.log1p(np.exp(lb))

    lnX = np.linspace(-4.0, 2.0, 25)
    lo, hi = np.full(lnX.shape, math.log(F.S_LO)), np.full(lnX.shape, math.log(F.S_HI))
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        up = lnx(mid) > lnX
        lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
    ref = 0.5 * (lo + hi)
    inside = (ref > math.log(F.S_LO) + 1e-9) & (ref < math.log(F.S_HI) - 1e-9)
    assert inside.sum() > 10
    got = F.eq10_root(lnX, q, L, nu)
    np.testing.assert_allclose(got[inside], ref[inside], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(got[~inside], np.where(ref[~inside] < 0, math.log(F.S_LO),
                                                         math.log(F.S_HI)))


# --- the vectorised ladder bound (issue 25) ----------------------------------------------


@pytest.mark.parametrize("law", [BR, Eq10Law(2e-4, 0.7, 1e6, dashpot=False),
                                 Prony(1e5, [1e5, 3e5], [1e-4, 1e-2])])
def test_bounds_at_once_equal_the_per_impact_prony_series(law):
    """One pass over (impacts x modes) against the Prony series built per impact (quadrature
    of the tails, viscoimpact.laws.prony_from_spectrum): the same numbers, bit for bit."""
    rng = np.random.default_rng(3)
    t = 10 ** rng.uniform(-6, -1, 300)
    G = 10 ** rng.uniform(5, 7, 300)
    one = np.array([approx7_bound(approx7_indicator(prony_of(law, float(a)), float(a),
                                                    float(g))) for a, g in zip(t, G, strict=True)])
    np.testing.assert_array_equal(approx7_bounds_of(approx7_indicators(law, t, G)), one)


# --- the fitting path ----------------------------------------------------------------------


def test_covariance_refuses_a_rank_deficient_jacobian():
    J = np.column_stack([np.arange(5.0), 2 * np.arange(5.0)])  # parallel columns
    with pytest.raises(MeasurementsError, match="not separable"):
        F.covariance(J, np.ones(5), 3, lambda c: f"not separable ({c:.3g})")
    J = np.column_stack([np.ones(5), np.arange(5.0)])  # a straight line: (J'J)^-1 closed form
    cov, s2, cond = F.covariance(J, np.full(5, 0.1), 3, str)
    sxx = np.sum((np.arange(5.0) - 2.0) ** 2)
    assert s2 == pytest.approx(0.05 / 3, rel=1e-15)
    np.testing.assert_allclose(cov[1, 1], s2 / sxx, rtol=1e-14)
    np.testing.assert_allclose(cov[0, 0], s2 * (1 / 5 + 4 / sxx), rtol=1e-14)


def _br_scenes(law, n_speeds=4):
    d, u = np.meshgrid([0.0064, 0.0127, 0.0254, 0.0508], np.geomspace(0.03, 1.7, n_speeds),
                       indexing="ij")
    d, u = d.ravel(), u.ravel()
    M = sc.sphere_mass(d / 2, 7.8e3)
    rows = [impact_approx7(*law.approx7_moduli(), float(m), float(r), float(v), 0.5)
            for m, r, v in zip(M, d / 2, u, strict=True)]
    return F.scenes(d, 7.8e3, u, [r["K"] for r in rows], [r["t_i"] for r in rows])


@pytest.mark.slow
def test_a_registered_parametrisation_plugs_into_the_fit():
    """A parametrisation without a vectorised (7) (served impact by impact by the solver's
    self-consistent t_i, viscoimpact.ladder.impact_approx7) fits data made that way back to
    its law, and agrees with the registry's eq10 (the universal curve) on the same data."""
    par = F.register(F.Parametrisation("test_eq10_per_impact", ("q", "ln_T", "ln_C"),
                                       F.law_of, bounds={"q": F.Q_BOUNDS},
                                       units={"ln_T": " s", "ln_C": " Pa"}))
    try:
        imp = _br_scenes(BR)
        x0 = [0.4, math.log(1.2e-3), math.log(5e5)]
        a = F.fit(imp, 0.5, "approx7", par.name, ("q", "ln_T", "ln_C"), x0,
                  options={"diff_step": 1e-6, "xtol": 1e-10, "ftol": 1e-10, "gtol": 1e-10})
        b = F.fit(imp, 0.5, "approx7", "eq10", ("q", "ln_T", "ln_C"), x0)
    finally:
        del F.PARAMETRISATIONS[par.name]
    assert a.law.T == pytest.approx(BR.T, rel=1e-6)
    assert a.law.q == pytest.approx(BR.q, rel=1e-6)
    assert a.law.C == pytest.approx(BR.C, rel=1e-6)
    for k in ("q", "ln_T", "ln_C"):
        assert b.theta[k] == pytest.approx(a.theta[k], rel=1e-7, abs=1e-7)
    assert a.dof == 2 * imp.n - 3 and a.cov.shape == (3, 3)
    np.testing.assert_allclose(b.K, imp.K, rtol=1e-7)


def test_constant_law_under_the_full_model_is_its_own_exact_7():
    """G_i, eta_i constant: a spring and a dashpot, whose full model is Eqs. (8)-(9)."""
    imp = F.scenes([0.01, 0.02], 7.8e3, [0.3, 1.0], [0.5, 0.5])
    th = {"ln_G": math.log(1e6), "ln_eta": math.log(40.0)}
    par = F.PARAMETRISATIONS["constant"]
    full = F.FORWARD_MODELS["full"].evaluate(par, th, imp, 0.5, t_range=(1e-5, 1e-2))
    ref = sc.impact(1e6, 40.0, imp.ball_radius_m, imp.speed_m_s, 0.5, M=imp.ball_mass_kg)
    np.testing.assert_allclose(full["K"], ref.K, rtol=1e-9)
    np.testing.assert_allclose(full["t_i"], ref.t_i, rtol=1e-9)
    assert isinstance(par.law(th), ConstantLaw)


def test_a_long_fit_says_where_it_is(monkeypatch):
    monkeypatch.setattr(F, "PROGRESS_SECONDS", 0.0)
    imp = _br_scenes(BR, 2)
    lines = []
    with F.reporting(lines.append):
        F.fit(imp, 0.5, "approx7", "eq10", ("q", "ln_T", "ln_C"),
              [0.4, math.log(1.2e-3), math.log(5e5)])
    assert lines and all("evaluations" in ln and "approx7 fit of eq10" in ln for ln in lines)


# --- the orchestration -------------------------------------------------------------------


def test_entry_defaults_are_the_schema_defaults():
    from viscoimpact import runs

    props = yaml.safe_load((REPO / "workflow" / "schemas" / "measurements.schema.yaml")
                           .read_text())["items"]["properties"]
    schema = {k: v["default"] for k, v in props.items() if "default" in v}
    assert runs.DEFAULTS == schema
    assert "modulus_Pa" in props and "default" not in props["modulus_Pa"]
    assert runs.entry("a", "a.csv", 0.5)["law"] == "spectrum"
    assert runs.entry("a", "a.csv", 0.5, modulus_Pa=2e6)["modulus_Pa"] == 2e6


def test_scale_benchmark_file_reads_as_valid_impacts(tmp_path):
    from viscoimpact.bench.invert_scale import impacts_file
    from viscoimpact.measurements.read import read_impacts

    imp = read_impacts(impacts_file(120, tmp_path / "x.csv"))
    assert imp.n == 120 and imp.all_times and np.all(imp.K < 1)


def test_a_file_rewritten_while_read_leaves_no_result(tmp_path):
    """runs.write: the result of a CSV whose bytes changed after parsing is removed."""
    from viscoimpact import runs

    src = REPO / "src" / "viscoimpact" / "data" / "examples" / "br_synthetic.csv"
    csv = tmp_path / "x.csv"
    csv.write_bytes(src.read_bytes())
    e = runs.entry("x", str(csv), 0.5, model="approx7")
    imp = runs.read(csv, e)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (7)'s bound above the tolerance: not the point here
        ds = runs.compute(imp, e)
    csv.write_bytes(src.read_bytes() + b"0.0254,7800,1.7,0.002,0.2,true\n")
    with pytest.raises(RuntimeError, match="changed while it was read"):
        runs.write(ds, tmp_path / "spectrum.nc", e, imp)
    assert not (tmp_path / "spectrum.nc").exists()
