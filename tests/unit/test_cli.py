"""The viscoimpact command line: closed forms through the CLI, its output formats, its error
messages, and ``invert`` on the shipped synthetic BR data."""

import csv
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.special import beta as B

import viscoimpact
from viscoimpact import scales as sc
from viscoimpact.cli import build_parser, main

REPO = Path(__file__).resolve().parents[2]
BR_CSV = REPO / "src" / "viscoimpact" / "data" / "examples" / "br_synthetic.csv"
BALL = ["--diameter", "0.01", "--density", "7800", "--modulus", "1e6", "--poisson", "0.5"]


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def _hertz_t_i(G, R, U0, nu, rho):
    """(4/5)^{3/5} B(2/5, 1/2) t0, t0 = omega R/U0 with G0 = G (text before Eq. 11)."""
    omega = (np.pi * (1 - nu) * rho * U0**2 / (2 * G)) ** 0.4
    return (4 / 5) ** 0.6 * B(0.4, 0.5) * omega * R / U0


# --- impact ---------------------------------------------------------------------------------


def test_hertz_case_prints_e_K_one_and_the_closed_form_duration(capsys):
    rc, out, err = run(capsys, "impact", *BALL, "--speed", "1", "0.2", "--viscosity", "0",
                       "--csv")
    assert rc == 0 and err == ""
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [float(r["speed_m_s"]) for r in rows] == [1.0, 0.2]
    for r in rows:
        U0 = float(r["speed_m_s"])
        assert float(r["K"]) == pytest.approx(1.0, rel=1e-12)
        assert float(r["e"]) == pytest.approx(1.0, rel=1e-12)
        # --diameter is the diameter: R = d/2 enters the closed form
        assert float(r["t_i_s"]) == pytest.approx(_hertz_t_i(1e6, 0.005, U0, 0.5, 7800.0),
                                                  rel=1e-12)
        assert float(r["beta"]) == 0.0 and float(r["s"]) == 0.0
        assert r["model"] == "solver" and r["small_strain"] == "true"


def test_default_table_has_units_and_the_values(capsys):
    rc, out, _ = run(capsys, "impact", *BALL, "--speed", "1", "--viscosity", "50")
    assert rc == 0
    header = next(line for line in out.splitlines() if not line.startswith("#"))
    for col in ("U0 [m/s]", "e [-]", "K [-]", "t_i [s]", "beta [-]", "s [-]", "model"):
        assert col in header
    d = sc.impact(1e6, 50.0, 0.005, 1.0, 0.5, rho=7800.0)
    values = out.splitlines()[-1].split()
    assert float(values[1]) == pytest.approx(d.e, rel=1e-5)
    assert float(values[2]) == pytest.approx(d.K, rel=1e-5)
    assert float(values[3]) == pytest.approx(d.t_i, rel=1e-5)
    assert "solver" in values


def test_json_matches_scales_impact(capsys):
    speeds = [0.05, 0.3, 1.7]
    rc, out, _ = run(capsys, "impact", *BALL, "--viscosity", "50", "--json",
                     "--speed", *map(str, speeds))
    assert rc == 0
    doc = json.loads(out)
    assert doc["version"] == viscoimpact.__version__
    assert doc["inputs"]["radius_m"] == 0.005 and doc["inputs"]["density_kg_m3"] == 7800.0
    d = sc.impact(1e6, 50.0, 0.005, np.array(speeds), 0.5, rho=7800.0)
    assert len(doc["impacts"]) == 3
    for j, rec in enumerate(doc["impacts"]):
        assert rec["speed_m_s"] == speeds[j]
        for key, field in (("e", "e"), ("K", "K"), ("t_i_s", "t_i"), ("t_m_s", "t_m"),
                           ("h_m_m", "h_m"), ("beta", "beta"), ("s", "s"),
                           ("dynamic_head", "dynamic_head")):
            assert rec[key] == getattr(d, field)[j], key
        assert rec["model"] == "solver"


def test_mass_instead_of_density_and_speed_range(capsys):
    M = 4 / 3 * np.pi * 0.005**3 * 7800.0
    common = ["impact", "--diameter", "0.01", "--modulus", "1e6", "--poisson", "0.5",
              "--viscosity", "50", "--json"]
    _, out, _ = run(capsys, *common, "--density", "7800", "--speed-range", "0.03", "1.7",
                    "--n", "6")
    by_rho = json.loads(out)["impacts"]
    _, out, _ = run(capsys, *common, "--mass", repr(M), "--speed-range", "0.03", "1.7",
                    "--n", "6")
    by_mass = json.loads(out)["impacts"]
    U = [r["speed_m_s"] for r in by_rho]
    assert len(U) == 6 and U[0] == 0.03 and U[-1] == 1.7
    np.testing.assert_allclose(np.diff(np.log(U)), np.log(1.7 / 0.03) / 5, rtol=1e-12)
    for a, b in zip(by_rho, by_mass, strict=True):
        assert b["t_i_s"] == pytest.approx(a["t_i_s"], rel=1e-12)
        assert b["K"] == pytest.approx(a["K"], rel=1e-12)


def test_tolerance_serves_the_cheapest_adequate_model(capsys):
    from viscoimpact.universal import MODELS

    tol = 1e-3
    _, out, _ = run(capsys, "impact", *BALL, "--viscosity", "50", "--json", "--tolerance",
                    str(tol), "--speed", "0.01", "1")
    d = sc.impact(1e6, 50.0, 0.005, np.array([0.01, 1.0]), 0.5, rho=7800.0)
    for j, rec in enumerate(json.loads(out)["impacts"]):
        assert rec["model"] in MODELS
        assert rec["K_rel_error_bound"] <= tol
        assert abs(rec["K"] / d.K[j] - 1) <= tol
        assert rec["e"] ** 2 == pytest.approx(rec["K"], rel=1e-15)


def test_warning_beyond_the_small_strain_bound(capsys):
    rc, out, err = run(capsys, "impact", *BALL, "--viscosity", "50", "--speed", "1e4",
                       "--json")
    assert rc == 0
    assert "warning: dynamic head" in err and "SMALL_STRAIN_BOUND" in err
    rec = json.loads(out)["impacts"][0]
    assert rec["small_strain"] is False
    assert rec["dynamic_head"] == pytest.approx(7800 * 1e8 / 2e6, rel=1e-15)


@pytest.mark.parametrize("option, args", [
    ("--diameter", ["--diameter", "-1"]),
    ("--diameter", ["--diameter", "abc"]),
    ("--density", ["--density", "0"]),
    ("--modulus", ["--modulus", "nan"]),
    ("--poisson", ["--poisson", "0.7"]),
    ("--viscosity", ["--viscosity", "-1"]),
    ("--viscosity", ["--viscosity", "1e40"]),
    ("--speed", ["--speed", "0"]),
    ("--speed", ["--speed", "inf"]),
    ("--tolerance", ["--tolerance", "2"]),
])
def test_bad_option_values_name_the_option(capsys, option, args):
    argv = {"--diameter": "0.01", "--density": "7800", "--modulus": "1e6", "--poisson": "0.5",
            "--viscosity": "50", "--speed": "1"}
    argv[args[0]] = args[1]
    rc, out, err = run(capsys, "impact", *[x for kv in argv.items() for x in kv],
                       *args[2:])
    assert rc == 2 and out == ""
    assert f"argument {option}:" in err, err
    assert args[1] in err or "too large" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("extra, option", [
    (["--speed", "1", "--n", "3"], "--n"),
    (["--speed-range", "1", "0.1"], "--speed-range"),
    (["--speed-range", "0.1", "1", "--n", "1"], "--n"),
    (["--speed", "1", "--mass", "0.004"], "--mass"),
    (["--speed", "1", "--mass", "-0.004"], "--mass"),
])
def test_bad_option_combinations_name_the_option(capsys, extra, option):
    rc, out, err = run(capsys, "impact", "--diameter", "0.01", "--density", "7800",
                       "--modulus", "1e6", "--poisson", "0.5", "--viscosity", "50", *extra)
    assert rc == 2 and out == ""
    assert f"argument {option}" in err and "Traceback" not in err


def test_missing_option_is_named(capsys):
    rc, _, err = run(capsys, "impact", "--diameter", "0.01", "--density", "7800", "--speed",
                     "1", "--modulus", "1e6", "--viscosity", "50")
    assert rc == 2 and "--poisson" in err


def test_version_and_help(capsys):
    rc, out, _ = run(capsys, "--version")
    assert rc == 0 and out.strip() == f"viscoimpact {viscoimpact.__version__}"
    rc, out, _ = run(capsys, "impact", "--help")
    assert rc == 0 and "--speed-range" in out
    # every quantity option says its unit
    units = {"--diameter": ", m (", "--density": "kg/m^3", "--mass": ", kg", "--speed": "m/s",
             "--speed-range": "m/s", "--modulus": ", Pa", "--viscosity": "Pa s",
             "--poisson": "dimensionless", "--tolerance": "dimensionless",
             "--poisson-invert": "dimensionless", "--grid-points": ", s,"}
    sub = build_parser()._subparsers._group_actions[0].choices
    for name, parser in sub.items():
        for action in parser._actions:
            opt = next((o for o in action.option_strings if o.startswith("--")), None)
            key = "--poisson-invert" if (name, opt) == ("invert", "--poisson") else opt
            if key in units:
                assert f"{units[key]}" in action.help, (name, opt, action.help)


@pytest.mark.slow  # a fresh process: make test, not make test-unit
def test_python_dash_m(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    proc = subprocess.run(
        [sys.executable, "-m", "viscoimpact", "impact", *BALL, "--speed", "1", "--viscosity",
         "0", "--csv"], capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 0, proc.stderr
    row = next(csv.DictReader(io.StringIO(proc.stdout)))
    assert float(row["K"]) == pytest.approx(1.0, rel=1e-12)
    proc = subprocess.run([sys.executable, "-m", "viscoimpact", "impact", *BALL, "--speed",
                           "-1", "--viscosity", "0"], capture_output=True, text=True, env=env,
                          timeout=300)
    assert proc.returncode == 2
    assert "argument --speed" in proc.stderr and "Traceback" not in proc.stderr


# --- invert ---------------------------------------------------------------------------------


@pytest.mark.slow
def test_invert_writes_the_workflows_files(capsys, tmp_path):
    import yaml

    from viscoimpact.io import read_netcdf

    out_dir = tmp_path / "out" / "br"
    rc, out, err = run(capsys, "invert", str(BR_CSV), "--poisson", "0.5", "--out",
                       str(out_dir), "--bootstrap", "200", "--grid-points", "50")
    assert rc == 0, err
    names = ("spectrum.nc", "bootstrap.nc", "spectrum.png", "spectrum.pdf",
             "spectrum_numbers.rst")
    assert sorted(p.name for p in out_dir.iterdir()) == sorted(names)
    assert (out_dir / "spectrum.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out_dir / "spectrum.pdf").read_bytes()[:5] == b"%PDF-"
    ds = read_netcdf(out_dir / "spectrum.nc")
    a = ds.attrs
    # the synthetic data come from the paper's BR law through the full hereditary model (the
    # file's header says so): the default model (auto) serves the full model there, and the fit
    # recovers T = 1.517e-3 s, q = 0.362, C = 0.87 G_e, G_e = 1.4e6/3 Pa, within 3 std errors
    header = "".join(line for line in BR_CSV.read_text().splitlines(True)
                     if line.startswith("#"))
    assert "T = 1.517e-3 s, q = 0.362" in header and "full hereditary model" in header
    assert a["model"] == "auto" and a["model_served"] == "full"
    assert abs(a["T_s"] - 1.517e-3) < 3 * a["T_s_stderr"]
    assert abs(a["q"] - 0.362) < 3 * a["q_stderr"]
    assert abs(a["C_Pa"] - 0.87 * 1.4e6 / 3) < 3 * a["C_Pa_stderr"]
    assert ds.sizes["impact"] == 30 and ds.sizes["t_i"] == 50
    # the config entry of the workflow's rule, with the options' values
    entry = json.loads(a["config"])["measurement"]
    assert entry == {"name": "br_synthetic", "file": str(BR_CSV), "poisson_ratio": 0.5,
                     "bootstrap_resamples": 200, "seed": 1, "grid_points": 50,
                     "gravity_m_s2": 9.80665, "model": "auto", "model_tolerance": 0.01,
                     "law": "spectrum", "modulus_kind": "shear"}
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "measurements.schema.yaml")
                            .read_text())["items"]["properties"]
    # the workflow's entry: every key with a schema default, modulus_Pa only when given
    assert set(entry) == set(schema) - {"modulus_Pa"}
    boot = read_netcdf(out_dir / "bootstrap.nc")
    assert boot.attrs["n_resamples"] == 200 and boot.sizes["resample"] == 200
    rst = (out_dir / "spectrum_numbers.rst").read_text()
    assert "|fit_q|" in rst and "200 resamples" in rst
    assert "T = " in out and "wrote" in out


@pytest.mark.slow  # a full inversion, ~9 s: make test, not make test-unit
def test_invert_without_bootstrap(capsys, tmp_path):
    # --model approx7 (no solver call): this file is the full model's, so (7) is flagged
    rc, _, err = run(capsys, "invert", str(BR_CSV), "--poisson", "0.5", "--out",
                     str(tmp_path), "--bootstrap", "0", "--name", "mine", "--model", "approx7")
    assert rc == 0, err
    assert not (tmp_path / "bootstrap.nc").exists()
    assert "no bootstrap" in (tmp_path / "spectrum_numbers.rst").read_text()
    from viscoimpact.io import read_netcdf

    a = read_netcdf(tmp_path / "spectrum.nc").attrs
    assert a["measurement"] == "mine" and a["model_served"] == "approx7"
    assert "may be biased" in a["approx7_warning"]


def test_invert_bad_input_names_the_option_or_file(capsys, tmp_path):
    rc, _, err = run(capsys, "invert", str(tmp_path / "none.csv"), "--poisson", "0.5",
                     "--out", str(tmp_path / "o"))
    assert rc == 2 and "argument CSV" in err and "none.csv" in err
    bad = tmp_path / "bad.csv"
    bad.write_text(BR_CSV.read_text().replace("0.0064,7800,0.03,", "0.0064,7800,fast,", 1))
    rc, _, err = run(capsys, "invert", str(bad), "--poisson", "0.5", "--out", str(tmp_path))
    assert rc == 2 and "bad.csv:" in err and "speed_m_s" in err
    afile = tmp_path / "afile"
    afile.write_text("")
    rc, _, err = run(capsys, "invert", str(BR_CSV), "--poisson", "0.5", "--out", str(afile))
    assert rc == 2 and "argument --out" in err
    rc, _, err = run(capsys, "invert", str(BR_CSV), "--poisson", "-0.1", "--out", str(tmp_path))
    assert rc == 2 and "argument --poisson" in err
    rc, _, err = run(capsys, "invert", str(BR_CSV), "--poisson", "0.5", "--out", str(tmp_path),
                     "--grid-points", "5")
    assert rc == 2 and "argument --grid-points" in err
    assert "Traceback" not in err
    assert not (tmp_path / "o").exists()
