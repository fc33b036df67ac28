"""``viscoimpact export``: contact parameters of DEM and multibody codes from the command line.

Checked against: the paper's Eq. (11) and Hertz's contact time (text before Eq. 11) for a
weakly viscous user material; the codes' formulas (LAMMPS fix wall/gran E_eff = E/(2(1-nu^2)),
Tsuji's damping giving back e); the API's write_exports (the CLI writes the same bytes); error
messages naming the option, nothing written.
"""

import json
import math

import numpy as np
import pandas as pd
import pytest
from scipy.special import beta as B

from viscoimpact.cli import main
from viscoimpact.replication import contact_laws as cl

G, ETA, NU, D, RHO, U = 1.0e6, 0.5, 0.5, 0.01, 7800.0, 0.5
USER = ["--modulus", str(G), "--viscosity", str(ETA), "--poisson", str(NU), "--diameter",
        str(D), "--density", str(RHO), "--speed-ref", str(U)]


def run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_user_material_against_eq11_and_hertz(capsys, tmp_path):
    rc, out, err = run(capsys, "export", *USER, "--code", "lammps", "--out", tmp_path)
    assert rc == 0, err
    d = json.loads((tmp_path / "lammps.json").read_text())
    R = D / 2
    M = 4 / 3 * math.pi * RHO * R**3
    # Hertz time (4/5)^{3/5} B(2/5, 1/2) omega R/U0 and K = 1 - 11.136 beta (Eq. 11), beta small
    t_h = (4 / 5) ** 0.6 * B(0.4, 0.5) * (math.pi * (1 - NU) * RHO * U**2 / (2 * G)) ** 0.4 \
        * R / U
    beta = ETA / (G * t_h)
    assert beta < 1e-3
    assert d["target"]["t_i_s"] == pytest.approx(t_h, rel=20 * beta)
    # the loss 1 - K against Eq. (11)'s 11.136 beta: within 1 % this close to beta = 0
    assert 1 - d["target"]["e"] ** 2 == pytest.approx(11.136 * beta, rel=0.01)
    assert d["M_kg"] == pytest.approx(M, rel=1e-14)
    assert d["matched_at_speed"]["value"] == U
    # fix wall/gran: E_eff = E/(2(1-nu^2)) must be the model's E* = 2G/(1-nu)
    v = d["variants"][0]
    E = v["parameters"]["E"]["value"]
    assert E / (2 * (1 - NU**2)) == pytest.approx(2 * G / (1 - NU), rel=1e-12)
    assert v["parameters"]["e"]["value"] == pytest.approx(d["target"]["e"], rel=1e-12)
    # the Tsuji-damped Hertz law with these inputs gives e back (integrated independently)
    k = 4 / 3 * (2 * G / (1 - NU)) * math.sqrt(R)
    e_int = cl.integrate_law(cl.hertz_tsuji_law(M, k, v["parameters"]["e"]["value"]), U)[0]
    assert e_int == pytest.approx(d["target"]["e"], rel=1e-8)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lammps.json",
                                                           "restitution_table.csv"]
    assert "e = " in out and "wrote" in out


def test_all_codes_paper_material_same_bytes_as_the_api(capsys, tmp_path):
    rc, _, err = run(capsys, "export", "--material", "PMMA", "--diameter", 0.0098, "--density",
                     1190, "--speed-ref", 80, "--speed-range", 35, 200, "--code", "all",
                     "--out", tmp_path / "cli")
    assert rc == 0, err
    R = 0.0049
    M = 4 / 3 * math.pi * 1190 * R**3
    speeds = np.union1d(np.geomspace(35, 200, 15), [80.0])
    api = cl.write_exports(tmp_path / "api", "PMMA", M, R, 80.0, speeds=speeds)
    for name, p in api.items():
        assert (tmp_path / "cli" / p.name).read_bytes() == p.read_bytes(), name
    tab = pd.read_csv(tmp_path / "cli" / "restitution_table.csv")
    assert tab["U0_m_s"].iloc[0] == 35 and tab["U0_m_s"].iloc[-1] == 200
    np.testing.assert_allclose(tab["e"] ** 2, tab["K"], rtol=1e-9)
    assert {p.name for p in (tmp_path / "cli").iterdir()} == {
        *(f"{c}.json" for c in cl.CODES), "restitution_table.csv"}


def test_fitted_material_from_a_spectrum(capsys, tmp_path):
    # a spectrum.nc carrying the paper's BR law exports as the paper's BR
    import xarray as xr

    from viscoimpact.measurements.invert import paper_br_law

    br = paper_br_law()
    nc = tmp_path / "spectrum.nc"
    xr.Dataset(attrs={"T_s": br["T"], "q": br["q"], "C_Pa": br["C"],
                      "measurement": "mine"}).to_netcdf(nc, engine="netcdf4")
    args = ["--diameter", 0.0254, "--density", 7800, "--speed-ref", 0.2, "--code", "drake"]
    assert run(capsys, "export", "--fitted", nc, "--poisson", 0.5, *args,
               "--out", tmp_path / "f")[0] == 0
    assert run(capsys, "export", "--material", "BR", *args, "--out", tmp_path / "p")[0] == 0
    f = json.loads((tmp_path / "f" / "drake.json").read_text())
    p = json.loads((tmp_path / "p" / "drake.json").read_text())
    assert f["material"] == "mine"
    assert f["target"]["e"] == pytest.approx(p["target"]["e"], rel=1e-12)
    assert f["variants"][0]["parameters"] == p["variants"][0]["parameters"]


@pytest.mark.parametrize(("args", "named"), [
    (["--modulus", "1e6", "--poisson", "0.5"], "--viscosity: required with --modulus"),
    (["--modulus", "1e6", "--viscosity", "1"], "--poisson: required"),
    (["--material", "NR", "--viscosity", "1"], "--viscosity: only with --modulus"),
    (["--material", "PVC"], "--material: invalid choice"),
    (["--material", "NR", "--modulus", "1e6"], "not allowed with argument"),
    (["--material", "NR", "--speed-range", "1", "2"], "--speed-ref: 0.5 m/s lies outside"),
    (["--material", "NR", "--speed-range", "2", "1"], "--speed-range: UMIN must be < UMAX"),
    (["--material", "NR", "--poisson", "0.7"], "--poisson"),
    (["--fitted", "nope.nc", "--poisson", "0.5"], "--fitted: no such file"),
])
def test_bad_options_name_the_option_nothing_written(capsys, tmp_path, args, named):
    out = tmp_path / "out"
    rc, _, err = run(capsys, "export", *args, "--diameter", D, "--density", RHO,
                     "--speed-ref", U, "--code", "yade", "--out", out)
    assert rc == 2 and named in err
    assert not out.exists()


def test_bad_code_and_out_is_a_file(capsys, tmp_path):
    base = ["export", "--material", "NR", "--diameter", D, "--density", RHO, "--speed-ref", U]
    rc, _, err = run(capsys, *base, "--code", "pfc", "--out", tmp_path / "o")
    assert rc == 2 and "--code: invalid choice: 'pfc'" in err
    f = tmp_path / "file"
    f.write_text("x")
    rc, _, err = run(capsys, *base, "--code", "yade", "--out", f)
    assert rc == 2 and "--out: not a directory" in err


def test_speed_range_least_squares_is_the_least_squares(capsys, tmp_path):
    # --speed-range: Simbody's Hunt-Crossley dissipation fitted over the range must minimise
    # the squared e error against the model's e of restitution_table.csv, the law integrated
    # independently (DOP853) at each speed; and the largest errors printed are those of the
    # law as matched at U_ref and as fitted
    rc, out, err = run(capsys, "export", "--material", "NR", "--diameter", 0.0254,
                       "--density", 7800, "--speed-ref", 0.2, "--speed-range", 0.05, 1.7,
                       "--code", "simbody", "--out", tmp_path)
    assert rc == 0, err
    d = json.loads((tmp_path / "simbody.json").read_text())
    tab = pd.read_csv(tmp_path / "restitution_table.csv")
    v = d["variants"][0]
    ls = v["speed_range"]["least_squares"]
    R, M = d["R_m"], d["M_kg"]
    k = 4 / 3 * ls["parameters"]["stiffness"]["value"] * math.sqrt(R)

    def e_of(c):
        return np.array([cl.integrate_law(cl.hertz_hc_law(M, k, 1.5 * c * k), u)[0]
                         for u in tab["U0_m_s"]])

    c = ls["parameters"]["dissipation"]["value"]
    sse = {f: float(np.sum((e_of(c * f) - tab["e"]) ** 2)) for f in (0.99, 1.0, 1.01)}
    assert sse[1.0] < sse[0.99] and sse[1.0] < sse[1.01]
    worst = np.max(np.abs(e_of(c) / tab["e"] - 1))
    assert ls["max_abs_rel_err_e"] == pytest.approx(worst, rel=1e-6)
    one = v["speed_range"]["match_at_U_ref"]["max_abs_rel_err_e"]
    e_one = e_of(v["parameters"]["dissipation"]["value"])
    assert one == pytest.approx(np.max(np.abs(e_one / tab["e"] - 1)), rel=1e-6)
    assert ls["max_abs_rel_err_e"] < one  # the range fit spreads the error
    assert f"{100 * one:.3g} % (matched at --speed-ref)" in out
