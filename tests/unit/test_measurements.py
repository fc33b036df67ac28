"""Bring your own impact data: reader, inversion, round trip through the forward model, and the
pipeline stopping on malformed files before any job."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import REPO
from measurement_cases import BODY, GOOD_ROWS, HEADER, MALFORMED, good_csv
from scipy.stats import t as student_t
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from viscoimpact import measurements as m
from viscoimpact import scales as sc
from viscoimpact import solve_impact, universal
from viscoimpact import spectrum as sp
from viscoimpact.measurements.read import MeasurementsWarning

# a law unlike the paper's BR, and a compressible polymer, so nothing is tuned to BR
TRUE = {"T": 2.3e-3, "q": 0.45, "C": 3.0e5}
NU = 0.4
RHO = 7.8e3
DIAMETERS = np.array([0.005, 0.01, 0.02, 0.04])
SPEEDS = np.array([0.05, 0.3, 1.5])


@pytest.fixture(scope="module")
def truth():
    """Impacts of the forward model (solver, self-consistent Eq. 14) for TRUE, no noise."""
    D, U = (a.ravel() for a in np.meshgrid(DIAMETERS, SPEEDS, indexing="ij"))
    t, K = m.forward_impacts(TRUE["T"], TRUE["q"], TRUE["C"], D, RHO, U, NU)
    return {"D": D, "U": U, "t": t, "K": K}


def _rows(tr, t=None, K=None):
    t = tr["t"] if t is None else t
    K = tr["K"] if K is None else K
    return [{"ball_diameter_m": d, "ball_density_kg_m3": RHO, "speed_m_s": u,
             "contact_time_s": ti, "K": k} for d, u, ti, k in zip(tr["D"], tr["U"], t, K,
                                                                    strict=True)]


def _impacts(tr, t, K):
    n = t.size
    return m.Impacts(path="<memory>", line=np.arange(n), ball_diameter_m=tr["D"],
                     ball_density_kg_m3=np.full(n, RHO), speed_m_s=tr["U"], contact_time_s=t,
                     K=K, restitution_source="K", synthetic=np.zeros(n, bool))


def _noisy(tr, rng, t_rel=0.02, K_rel=0.03):
    return (tr["t"] * np.exp(t_rel * rng.standard_normal(tr["t"].size)),
            tr["K"] * np.exp(K_rel * rng.standard_normal(tr["K"].size)))


# --- the pieces --------------------------------------------------------------------------------


@pytest.mark.parametrize("s", [1e-9, 1e-6, 1e-3, 0.3, 3.0, 1e3, 1e6, 1e8])
def test_s_of_k_inverts_the_solver(s):
    K = float(solve_impact(1.0, s).K)
    # ds/s = (dK/K) / |d ln K/d ln s|, and |d ln K/d ln s| ~ 3.46 s for small s
    rtol = 1e-9 + 1e-15 / min(3.46 * s, 1.0)
    np.testing.assert_allclose(universal.s_of_k(K), s, rtol=rtol)


def test_s_of_k_edges():
    assert universal.s_of_k(1.0) == 0.0
    for bad in (0.0, -0.1, 1.1, np.nan):
        with pytest.raises(ValueError):
            universal.s_of_k(bad)


def test_inversion_of_one_dimensional_impact():
    # scales.impact solves Eqs. (8)-(9) in physical units with the paper's G0 = G_i + eta_i/t0;
    # reading its (t_i, K) back through K(beta) and Eq. (14) must give G_i and eta_i again
    G_i, eta_i, R, U0 = 6.0e5, 2.5e3, 0.0127, 0.4
    M = float(sc.sphere_mass(R, RHO))
    r = sc.impact(G_i, eta_i, R, U0, NU, M=M)
    s = universal.s_of_k(r.K)
    tau = universal.tau_i_of_s(s)
    X = sc.mass_speed_variable(M, R, U0)
    G = m.modulus_from_duration(tau, r.t_i, X, NU)
    np.testing.assert_allclose(G, G_i, rtol=1e-9)
    np.testing.assert_allclose(s / tau * G * r.t_i, eta_i, rtol=1e-9)


def test_modulus_from_duration_inverts_eq14():
    tau, G, X = np.array([3.2, 4.0]), np.array([2e5, 7e6]), np.array([0.3, 2.0])
    t = sc.eq14_duration(tau, G, X, NU)
    np.testing.assert_allclose(m.modulus_from_duration(tau, t, X, NU), G, rtol=1e-13)


def test_fit_matches_numpy_polyfit():
    rng = np.random.default_rng(3)
    t = np.geomspace(1e-3, 2e-2, 9)
    beta = (1.5e-3 / t) ** 0.36 * np.exp(0.05 * rng.standard_normal(t.size))
    fit = m.fit_beta_law(t, beta)
    (b, a), cov = np.polyfit(np.log(t), np.log(beta), 1, cov=True)
    assert math.isclose(fit.q, -b, rel_tol=1e-12)
    assert math.isclose(fit.T, math.exp(-a / b), rel_tol=1e-12)
    np.testing.assert_allclose(fit.cov_ab, cov[::-1, ::-1], rtol=1e-10)
    assert math.isclose(fit.q_stderr, math.sqrt(cov[0, 0]), rel_tol=1e-10)


# --- round trip ---------------------------------------------------------------------------------


def test_round_trip_without_noise(truth, tmp_path):
    path = m.write_impacts_csv(_rows(truth), tmp_path / "exact.csv")  # 17 digits
    imp = m.read_impacts(path)
    inv = m.invert_impacts(imp, NU)
    for got, want in ((inv.fit.T, TRUE["T"]), (inv.fit.q, TRUE["q"]), (inv.C, TRUE["C"])):
        assert abs(got / want - 1) < 1e-6, (got, want)
    np.testing.assert_allclose(inv.beta, (TRUE["T"] / truth["t"]) ** TRUE["q"], rtol=1e-8)
    np.testing.assert_allclose(
        inv.G_i, sp.relaxation_modulus(truth["t"], TRUE["T"], TRUE["q"], TRUE["C"]), rtol=1e-8)


def test_round_trip_with_noise_within_three_standard_errors(truth, tmp_path):
    t, K = _noisy(truth, np.random.default_rng(2024))
    imp = m.read_impacts(m.write_impacts_csv(_rows(truth, t, K), tmp_path / "noisy.csv",
                                             digits=6))
    inv = m.invert_impacts(imp, NU)
    f = inv.fit
    assert f.T_stderr > 0 and f.q_stderr > 0 and inv.C_stderr > 0
    assert abs(f.T - TRUE["T"]) < 3 * f.T_stderr
    assert abs(f.q - TRUE["q"]) < 3 * f.q_stderr
    assert abs(inv.C - TRUE["C"]) < 3 * inv.C_stderr


@pytest.mark.slow  # many synthetic fits, ~4 s: make test, not make test-unit
def test_standard_errors_cover_the_truth(truth):
    # 300 noise realisations: the 95 % interval (Student t, n - 2 dof) must hold the true value
    # about 95 % of the time; too small errors would give far fewer
    rng = np.random.default_rng(11)
    k = float(student_t.ppf(0.975, truth["t"].size - 2))
    hits = np.zeros(3)
    n = 300
    for _ in range(n):
        inv = m.invert_impacts(_impacts(truth, *_noisy(truth, rng)), NU)
        f = inv.fit
        hits += [abs(f.T - TRUE["T"]) < k * f.T_stderr, abs(f.q - TRUE["q"]) < k * f.q_stderr,
                 abs(inv.C - TRUE["C"]) < k * inv.C_stderr]
    cover = hits / n
    assert np.all((cover > 0.90) & (cover < 0.99)), cover


def test_bootstrap_agrees_with_covariance_and_is_reproducible(truth):
    t, K = _noisy(truth, np.random.default_rng(7))
    ds = m.spectrum_dataset(_impacts(truth, t, K), NU, n_grid=20, model="approx7")
    calls = []
    b1 = m.bootstrap_dataset(ds, 3000, seed=5, chunk=500, progress=lambda d, n: calls.append(d))
    b2 = m.bootstrap_dataset(ds, 3000, seed=5)
    np.testing.assert_array_equal(b1["q"].values, b2["q"].values)
    assert calls == [500, 1000, 1500, 2000, 2500, 3000]
    for key in ("T_s", "q", "C_Pa"):
        ratio = b1.attrs[f"{key}_boot_stderr"] / ds.attrs[f"{key}_stderr"]
        assert 0.6 < ratio < 1.5, (key, ratio)
    lo, hi = b1.attrs["q_boot_ci95"]
    assert lo < ds.attrs["q"] < hi


def test_elastic_impact_is_kept_out_of_the_fits(truth):
    t, K = truth["t"].copy(), truth["K"].copy()
    K[0] = 1.0
    inv = m.invert_impacts(_impacts(truth, t, K), NU)
    assert not inv.in_fit[0] and inv.beta[0] == 0.0
    X = sc.mass_speed_variable(sc.sphere_mass(truth["D"][0] / 2, RHO), truth["D"][0] / 2,
                               truth["U"][0])
    # K = 1 is Hertz: G_i from the elastic duration
    np.testing.assert_allclose(sc.hertz_duration(inv.G_i[0], X, NU), t[0], rtol=1e-12)
    assert abs(inv.fit.q / TRUE["q"] - 1) < 1e-6


def test_velocity_ratio_column_is_squared(truth, tmp_path):
    rows = _rows(truth)
    for r in rows:
        r["e"] = math.sqrt(r.pop("K"))
    imp = m.read_impacts(m.write_impacts_csv(rows, tmp_path / "e.csv"))
    assert imp.restitution_source == "e"
    np.testing.assert_allclose(imp.K, truth["K"], rtol=1e-15)


def test_consistent_k_and_e_within_printed_digits(tmp_path):
    # e = 0.812 and K = 0.659 agree to their printed digits (e^2 = 0.659344)
    p = tmp_path / "ke.csv"
    p.write_text(HEADER + ",e\n0.01,7800,0.3,0.0028,0.016,0.1265\n0.02,7800,0.3,0.0063,0.032,\n"
                 "0.04,7800,0.3,0.0138,0.659,0.812\n0.04,7800,1.5,0.0097,,0.2\n")
    imp = m.read_impacts(p)
    assert imp.restitution_source == "K,e"
    np.testing.assert_allclose(imp.K, [0.016, 0.032, 0.659, 0.04])


def test_shipped_example_regenerates(tmp_path):
    fresh = m.regenerate_br_synthetic_csv(tmp_path / "br.csv")
    assert fresh.read_bytes() == m.BR_SYNTHETIC_CSV.read_bytes()
    imp = m.read_impacts(m.BR_SYNTHETIC_CSV)
    text = m.BR_SYNTHETIC_CSV.read_text()
    assert imp.synthetic.all() and "SYNTHETIC" in text and "full hereditary model" in text


def test_forward_models_differ_as_the_ladder_says():
    """The full forward model against (7) at the same impacts (the BR law at the Southern-Thomas
    balls): (7) misses K by a factor 2.6-3.2 there (issue 12, the approx7 replication rows)."""
    br = m.paper_br_law()
    D, U = np.array([0.0064, 0.0508]), np.array([0.03, 1.7])
    args = (br["T"], br["q"], br["C"], D, RHO, U, br["nu"])
    t7, K7 = m.forward_impacts(*args)
    tf, Kf = m.forward_impacts(*args, model="full")
    assert np.all((Kf / K7 > 2.4) & (Kf / K7 < 3.4)) and np.all(tf < t7)
    with pytest.raises(ValueError, match="model must be one of approx7, full"):
        m.forward_impacts(*args, model="exact")


@pytest.mark.slow
def test_shipped_example_recovers_the_paper_by_default_and_approx7_is_biased():
    """br_synthetic.csv is generated by the full model: the default inversion (auto) serves the
    full model and recovers the paper's law within 3 standard errors; the (7) inversion of the
    same file misses it by many standard errors and carries the ladder's warning."""
    imp = m.read_impacts(m.BR_SYNTHETIC_CSV)
    br = m.paper_br_law()
    a = m.spectrum_dataset(imp, 0.5, n_grid=10).attrs
    assert a["model"] == "auto" and a["model_served"] == "full" and a["approx7_warning"] == "none"
    truth = {"T_s": br["T"], "q": br["q"], "C_Pa": br["C"]}
    for key, want in truth.items():
        assert abs(a[key] - want) < 3 * a[f"{key}_stderr"], (key, a[key], want)
    with pytest.warns(MeasurementsWarning, match="approximation \\(7\\) may be off"):
        b = m.spectrum_dataset(imp, 0.5, n_grid=10, model="approx7").attrs
    assert b["model_served"] == "approx7" and "may be biased" in b["approx7_warning"]
    assert b["approx7_error_bound"] > 1.0  # the ladder: (7) off by more than 100 % here
    # measured: T 6x low (z ~ 200), q 0.379 (z ~ 5), C 2.9x high (z ~ 15)
    z = [abs(b[key] - want) / b[f"{key}_stderr"] for key, want in truth.items()]
    assert min(z) > 4 and b["T_s"] < br["T"] / 3 and b["C_Pa"] > 2 * br["C"], z


def test_dataset_variables_and_attributes(truth):
    ds = m.spectrum_dataset(_impacts(truth, truth["t"], truth["K"]), NU, n_grid=15, name="x",
                            model="approx7")
    assert ds.sizes == {"impact": truth["t"].size, "t_i": 15}
    for v in ds.variables.values():
        assert isinstance(v.attrs.get("long_name"), str) and isinstance(v.attrs.get("units"), str)
    for a in ("T_s", "T_s_stderr", "q", "q_stderr", "C_Pa", "C_Pa_stderr", "paper", "equations",
              "solver", "package_version"):
        assert a in ds.attrs, a
    # eta_i = beta G_i t_i per impact, and the paper's BR curves are the printed law
    np.testing.assert_allclose(ds["eta_i"], ds["beta"] * ds["G_i"] * ds["contact_time"])
    np.testing.assert_allclose(ds["beta_paper"], (1.517e-3 / ds["t_i"]) ** 0.362)


def test_fit_outside_the_law_is_refused(truth):
    # beta growing with t_i (q < 0) has no spectrum in Eq. (10)
    with pytest.raises(m.MeasurementsError, match="0 < q < 1") as err:
        m.invert_impacts(_impacts(truth, truth["t"][::-1].copy(), truth["K"]), NU)
    assert "percentages are one cause" in str(err.value)
    assert "--law prony" in str(err.value)  # the law, not the data, is the likely cause


# --- malformed files ----------------------------------------------------------------------------

@pytest.mark.parametrize(("text", "line", "column", "fragment"), list(MALFORMED.values()),
                         ids=list(MALFORMED))
def test_malformed_file_names_file_line_and_column(tmp_path, text, line, column, fragment):
    p = tmp_path / "impacts.csv"
    p.write_text(text)
    with pytest.raises(m.MeasurementsError) as err:
        m.read_impacts(p)
    msg = str(err.value)
    assert msg.startswith(str(p)), msg
    if line is not None:
        assert msg.startswith(f"{p}:{line}:") or msg.startswith(f"{p}:{line}-"), msg
    if column is not None:
        assert f"'{column}'" in msg, msg
    assert fragment in msg, msg


def test_non_utf8_file(tmp_path):
    p = tmp_path / "latin1.csv"
    p.write_bytes((HEADER + "\n" + BODY + "\n# \xb5s\n").encode("latin-1"))
    with pytest.raises(m.MeasurementsError, match="not UTF-8"):
        m.read_impacts(p)


def test_comments_blank_lines_and_column_order(tmp_path):
    p = tmp_path / "ok.csv"
    cols = HEADER.split(",")
    rows = [r.split(",") for r in GOOD_ROWS]
    order = [4, 3, 2, 1, 0]
    p.write_text("# my rubber\n\n" + ",".join(cols[j] for j in order) + "\n" + "\n".join(
        ",".join(r[j] for j in order) for r in rows) + "\n\n")
    imp = m.read_impacts(p)
    np.testing.assert_array_equal(imp.line, [4, 5, 6, 7])
    np.testing.assert_allclose(imp.contact_time_s, [0.0028, 0.0063, 0.0138, 0.0097])


# --- config entries -----------------------------------------------------------------------------


def test_check_entries(tmp_path):
    good = str(good_csv(tmp_path))
    e = {"name": "a", "file": good, "poisson_ratio": 0.5}
    assert [x["name"] for x in m.check_entries([e, {**e, "name": "b"}])] == ["a", "b"]
    cases = [
        ([e, e], "measurements[1].name: 'a' is already"),
        ([{**e, "name": "my rubber"}], "measurements[0].name"),
        ([{**e, "file": str(tmp_path / "nope.csv")}], "measurements[0].file: no such file"),
        ([e, {**e, "name": "b", "file": str(tmp_path / "bad.csv")}], "measurements[1] (b): "),
    ]
    (tmp_path / "bad.csv").write_text(HEADER + "\n" + BODY.replace("0.016", "x"))
    for entries, expected in cases:
        with pytest.raises(m.MeasurementsError) as err:
            m.check_entries(entries)
        assert expected in str(err.value), str(err.value)


@pytest.mark.parametrize(("entry", "named"), [
    ({"poisson_ratio": 0.6}, "poisson_ratio"),
    ({"name": "../up"}, "name"),
    ({"bootstrap_resamples": -1}, "bootstrap_resamples"),
    ({"colour": "red"}, "colour"),
])
def test_schema_rejects_bad_entries(tmp_path, entry, named):
    cfg = {"fig2": {"beta_min": 1.0e-4, "beta_max": 1.0e3, "n_beta": 9, "rtol": 1.0e-15,
                    "validity_tolerance": 0.1},
           "measurements": [{"name": "a", "file": "a.csv", "poisson_ratio": 0.5, **entry}]}
    with pytest.raises(WorkflowError) as err:
        validate(cfg, str(REPO / "workflow" / "schemas" / "config.schema.yaml"))
    assert named in str(err.value.__context__), err.value.__context__
