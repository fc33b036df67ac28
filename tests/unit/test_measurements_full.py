"""Users' impacts through the full hereditary model (issue 12 part 4): the ``model`` choice.

Synthetic impacts come from the full model itself (viscoimpact.fit_full.eq10_full_model at
rtol 1e-8 on a Prony series spanning other times than the fit's), so the full inversion must
recover the law within its errors, while the (7) inversion is biased; the ladder's choice is
checked against the solver-based (7) of viscoimpact.ladder.impact_approx7.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from viscoimpact.fit_full import eq10_full_model
from viscoimpact.io import read_netcdf, write_netcdf
from viscoimpact.ladder import (
    TOL_RANGE,
    Eq10Law,
    approx7_bound,
    approx7_indicator,
    impact_approx7,
    prony_of,
)
from viscoimpact.measurements import full
from viscoimpact.measurements.bootstrap import bootstrap_dataset
from viscoimpact.measurements.dataset import spectrum_dataset
from viscoimpact.measurements.entries import check_entries
from viscoimpact.measurements.identify import approx7_scenes, restitution_dataset
from viscoimpact.measurements.read import Impacts, MeasurementsError, MeasurementsWarning
from viscoimpact.plots.measurements import plot_measurement
from viscoimpact.replication.captions import measurements_numbers, restitution_fit_numbers

REPO = Path(__file__).resolve().parents[2]
NU = 0.5
#: a broad spectrum (q = 0.3) where (7) is far off at the Southern-Thomas balls and speeds
BROAD = Eq10Law(1.5e-3, 0.3, 4.0e5)
#: a narrow, fast one (q = 0.8, T << t_i) where (7) is adequate at 1 %
NARROW = Eq10Law(1.0e-7, 0.8, 4.0e5)


def _scene(law, diameters, speeds, noise=0.0, seed=4, times=True):
    d = np.repeat(np.asarray(diameters, float), len(speeds))
    u = np.tile(np.asarray(speeds, float), len(diameters))
    K, t = eq10_full_model(law, d, 7800.0, u, NU, (1e-6, 1.0), rtol=1e-8)
    rng = np.random.default_rng(seed)
    K = K * np.exp(noise * rng.standard_normal(K.size))
    t = t * np.exp(noise * rng.standard_normal(K.size))
    n = d.size
    return Impacts("<synthetic>", np.arange(n) + 2, d, np.full(n, 7800.0), u,
                   t if times else np.full(n, np.nan), K, "K", np.ones(n, bool))


@pytest.mark.slow
def test_full_inversion_recovers_the_law_and_approx7_is_biased(tmp_path):
    """36 impacts, 4 balls x 9 speeds, 1 % noise: auto serves the full model, which recovers
    T, q, C within 3 standard errors; the (7) inversion of the same impacts misses them by
    far more (bias measured), and says so in a warning."""
    imp = _scene(BROAD, [0.0064, 0.0127, 0.0254, 0.0508], np.geomspace(0.03, 1.7, 9), 0.01)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        a7 = spectrum_dataset(imp, NU, n_grid=12, model="approx7").attrs
    assert a7["model_served"] == "approx7" and a7["approx7_error_bound"] > 0.5
    assert "model: full" in a7["approx7_warning"]
    assert any(w.category is MeasurementsWarning and "(7) may be off" in str(w.message)
               for w in caught)
    ds = spectrum_dataset(imp, NU, n_grid=12, model="auto")
    a = ds.attrs
    assert a["model_served"] == "full" and a["approx7_warning"] == "none"
    truth = {"T_s": BROAD.T, "q": BROAD.q, "C_Pa": BROAD.C}
    for k, v in truth.items():
        z_full = abs(a[k] - v) / a[f"{k}_stderr"]
        z_7 = abs(a7[k] - v) / a7[f"{k}_stderr"]
        bias_full = abs(a[k] / v - 1)
        bias_7 = abs(a7[k] / v - 1)
        print(f"{k}: full {a[k]:.5g} +- {a[f'{k}_stderr']:.2g} (z {z_full:.2f}), "
              f"(7) {a7[k]:.5g} (bias {bias_7:.3g}, z {z_7:.3g})")
        assert z_full < 3.0
        assert bias_7 > 10 * bias_full and z_7 > 10
    # the (7) fit is recorded beside the full one
    assert a["approx7_T_s"] == pytest.approx(a7["T_s"], rel=1e-12)
    assert np.allclose(ds["K_fit"], ds["K_full"]) and a["full_seconds"] < 60
    # the full model at the fit reproduces the impacts to the noise (1 %)
    assert float(np.std(np.log(ds["K_full"] / ds["K"]))) < 0.02
    # the linearised bootstrap agrees with the covariance (both first order)
    boot = bootstrap_dataset(ds, 400, 1).attrs
    assert boot["model_served"] == "full" and boot["n_degenerate"] == 0
    for k in truth:
        assert boot[f"{k}_boot_stderr"] == pytest.approx(a[f"{k}_stderr"], rel=0.3)
    # written by the project's helper, drawn and captioned as served by the full model
    nc = write_netcdf(ds, tmp_path / "spectrum.nc")
    back = read_netcdf(nc)
    assert back.attrs["model_served"] == "full" and back["jac_lnK"].dims == ("impact",
                                                                              "parameter")
    assert [p.suffix for p in plot_measurement(back, tmp_path / "spectrum")] == [".png", ".pdf"]
    assert "full hereditary model" in measurements_numbers(back)


def test_restitution_only_fit_through_the_full_model():
    """No contact times, the relaxed modulus given (parameters q, ln T): noise-free impacts of
    the full model are recovered to the Prony discretisation, and (7) is far off; without the
    modulus, q and T C^(2/5)."""
    imp = _scene(BROAD, [0.0064, 0.0254], np.geomspace(0.03, 1.7, 4), times=False)
    entry = {"poisson_ratio": NU, "modulus_Pa": BROAD.C}
    a7 = restitution_dataset(imp, {**entry, "model": "approx7"}).attrs
    a = restitution_dataset(imp, {**entry, "model": "full"}).attrs
    assert a["parameters"] == "q, ln_T" and a["model_served"] == "full"
    assert a["q"] == pytest.approx(BROAD.q, rel=1e-4)
    assert a["T_s"] == pytest.approx(BROAD.T, rel=1e-4)
    assert abs(a7["T_s"] / BROAD.T - 1) > 0.3 and "full model" in a["notes"]
    # nothing separates T and C: the same plan (q and T C^(2/5)) through the full model
    b = restitution_dataset(imp, {"poisson_ratio": NU, "model": "auto"}).attrs
    assert b["parameters"] == "q, ln_TC25" and b["model_served"] == "full"
    assert b["q"] == pytest.approx(BROAD.q, rel=1e-4)
    assert b["T_C25"] == pytest.approx(BROAD.T * BROAD.C**0.4, rel=1e-4)
    assert "full hereditary model" in restitution_fit_numbers(xr.Dataset(attrs=b))


def test_auto_keeps_approx7_where_it_is_adequate():
    """A narrow, fast spectrum: the ladder bounds the error of (7) below 1 % and auto serves
    (7) (no full fit, no warning); the bounds equal those of the ladder's own (7) impact,
    found with the solver instead of the universal curve."""
    imp = _scene(NARROW, [0.0064, 0.0254], [0.03, 0.3, 1.7])
    bounds = approx7_scenes(NARROW, imp, NU)
    ref = []
    for k in range(imp.n):
        r = impact_approx7(NARROW.G_i, NARROW.eta_i, float(imp.ball_mass_kg[k]),
                           float(imp.ball_radius_m[k]), float(imp.speed_m_s[k]), NU)
        ref.append(approx7_bound(approx7_indicator(prony_of(NARROW, r["t_i"]), r["t_i"],
                                                   r["G_i"])))
    np.testing.assert_allclose(bounds, ref, rtol=1e-6)
    assert bounds.max() < 0.01
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeasurementsWarning)
        a = spectrum_dataset(imp, NU, n_grid=10, model="auto").attrs
    assert a["model_served"] == "approx7" and a["approx7_warning"] == "none"
    # recorded: the bound at the (7)-fitted law (near the true one: the data are noise-free)
    fitted = Eq10Law(a["T_s"], a["q"], a["C_Pa"])
    assert a["approx7_error_bound"] == pytest.approx(approx7_scenes(fitted, imp, NU).max(),
                                                     rel=1e-12)
    assert a["approx7_error_bound"] < 0.01
    # the broad spectrum at the same impacts: (7) is off by more than the tolerance
    assert approx7_scenes(BROAD, imp, NU).min() > 0.1
    # the decision itself
    assert full.served_model("auto", 0.02, 0.01) == "full"
    assert full.served_model("auto", 0.005, 0.01) == "approx7"
    assert full.served_model("approx7", 5.0, 0.01) == "approx7"


def test_constant_law_is_exact_under_approx7():
    imp = _scene(NARROW, [0.0064, 0.0254], [0.03, 0.3, 1.7], times=False)
    a = restitution_dataset(imp, {"poisson_ratio": NU, "law": "constant",
                                  "model": "full"}).attrs
    assert a["model_served"] == "approx7" and a["approx7_error_bound"] == 0.0
    assert "exact" in a["model_note"]


def test_bad_model_keys_are_named_before_any_file_is_read(tmp_path):
    missing = str(tmp_path / "nope.csv")  # never read: the key fails first
    base = {"name": "mine", "file": missing, "poisson_ratio": 0.5}
    with pytest.raises(MeasurementsError, match=r"measurements\[0\] \(mine\): model: must be "
                                                r"one of approx7, full, auto; got 'fulll'"):
        check_entries([{**base, "model": "fulll"}])
    for bad in (0.5, 0.0, -1.0, float("nan"), "0.01", True):
        with pytest.raises(MeasurementsError, match=r"\(mine\): model_tolerance: must be a "
                                                    r"number in \[0\.0001, 0\.3\]"):
            check_entries([{**base, "model": "auto", "model_tolerance": bad}])
    with pytest.raises(MeasurementsError, match="no such file"):
        check_entries([{**base, "model": "auto", "model_tolerance": 0.05}])
    imp = _scene(NARROW, [0.0064], [0.03, 0.3, 1.7])
    with pytest.raises(MeasurementsError, match="model: must be one of"):
        spectrum_dataset(imp, NU, model="Full")


def test_schema_matches_the_library():
    props = yaml.safe_load((REPO / "workflow" / "schemas" / "measurements.schema.yaml")
                           .read_text())["items"]["properties"]
    assert tuple(props["model"]["enum"]) == full.MODELS
    assert props["model"]["default"] == full.DEFAULT_MODEL
    tol = props["model_tolerance"]
    assert (tol["minimum"], tol["maximum"]) == TOL_RANGE
    assert tol["default"] == full.DEFAULT_TOLERANCE


def test_non_convergence_names_the_last_iterate():
    imp = _scene(BROAD, [0.0064, 0.0254], [0.03, 0.3, 1.7])
    x0 = [0.5, math.log(1e-4), math.log(2e6)]
    with pytest.raises(MeasurementsError, match=r"did not converge in 1 evaluations.*last "
                       r"iterate q = .*, T = .* s, C = .* Pa; no result written"):
        full.fit_full(imp, NU, ("q", "ln_T", "ln_C"), x0, max_nfev=1)


def test_linearised_bootstrap_is_the_least_squares_refit_of_a_linear_model():
    """For a linear model the one Gauss-Newton step is the exact refit: compare with lstsq on
    the resampled rows (same draws)."""
    rng = np.random.default_rng(0)
    n, p = 12, 3
    jK, jt = rng.standard_normal((n, p)), rng.standard_normal((n, p))
    x = np.array([0.3, -6.0, 13.0])
    rK, rt = rng.standard_normal(n) * 0.01, rng.standard_normal(n) * 0.01
    out = full.bootstrap_full(jK, jt, rK, rt, x, 5, seed=7, chunk=2)
    draws = np.random.default_rng(7)
    for chunk in (2, 2, 1):
        for idx in draws.integers(0, n, size=(chunk, n)):
            J = np.vstack([jK[idx], jt[idx]])
            r = np.concatenate([rK[idx], rt[idx]])
            ref = x - np.linalg.lstsq(J, r, rcond=None)[0]
            np.testing.assert_allclose(out[0], ref, rtol=1e-10)
            out = out[1:]
