"""The exports run in the codes they are for (issue 24 item 5): for each exported law, one
sphere, no gravity, onto a rigid wall at the reference speed and at the two ends of the
experiments' range, in LAMMPS (PyPI 22 Jul 2025 and Debian 29 Sep 2021), Yade (Debian
2023.02a), Drake (PyPI 1.51.1) and Simbody (Debian 3.7); the measured e and contact time
against those the project predicts for that law with the exported inputs (the variant's
force_law integrated by viscoimpact's DOP853 integrator), and at U_ref against the paper's
model.  An engine that is not installed (``make engines``) is skipped with the reason.

The table of the runs (docs/contact-laws.md) is written to <pytest basetemp>/engines.md.
"""

from __future__ import annotations

import functools

import pytest
from engine_scenes import (
    EngineMissing,
    drake_version,
    lammps_executables,
    lammps_version,
    run_drake,
    run_lammps,
    run_simbody,
    run_yade,
    simbody_version,
    yade_executable,
)

from viscoimpact.replication import contact_laws as cl
from viscoimpact.replication.contact_laws.target import force_law_from_json

pytestmark = [pytest.mark.release, pytest.mark.slow]

MATERIALS = ("NR", "PMMA", "BR")
WHERE = ("U_min", "U_ref", "U_max")
ROWS: list[dict] = []

LAMMPS_VARIANTS = {
    "hertz/material + coeff_restitution (fix wall/gran granular)": True,
    "hertz + coeff_restitution (pressure-unit k_n)": True,
    "gran/hertz/history (Kelvin-Voigt / Brilliantov)": False,
    "hooke + coeff_restitution (linear, constant e)": True,
    "hertz + tsuji (pair/fix granular, any version)": False,
    "hertz + viscoelastic (pair/fix granular, Kelvin-Voigt)": False,
    "hooke + mass_velocity (linear, constant e, any version)": False,
}  # name -> needs damping coeff_restitution


@functools.cache
def case(material: str) -> dict:
    c = cl.paper_case(material)
    lo, hi = float(c["speeds"][0]), float(c["speeds"][-1])
    return {**c, "at": {"U_min": lo, "U_ref": c["U_ref"], "U_max": hi}}


@functools.cache
def export(material: str, code: str) -> dict:
    c = case(material)
    return cl.export_parameters(c["material"], c["M"], c["R"], c["U_ref"], code, nu=c["nu"],
                                speeds=c["speeds"])


def variant(material: str, code: str, name: str) -> dict:
    return next(v for v in export(material, code)["variants"] if v["name"] == name)


def predicted(v: dict, U: float) -> tuple[float, float]:
    law, no_tension = force_law_from_json(v["force_law"])
    return cl.integrate_law(law, U, no_tension)


def check(code: str, version: str, material: str, v: dict, where: str, measure,
          tol_e: float, tol_t: float) -> None:
    c = case(material)
    U = c["at"][where]
    e_p, t_p = predicted(v, U)
    e_m, t_m = measure(v["input"], c["M"], c["R"], U, t_p)
    ROWS.append({"code": code, "version": version, "material": material, "law": v["name"],
                 "U": U, "e_pred": e_p, "e_meas": e_m, "t_pred": t_p, "t_meas": t_m})
    assert e_m == pytest.approx(e_p, rel=tol_e, abs=1e-7), (code, v["name"], material, U)
    assert t_m == pytest.approx(t_p, rel=tol_t), (code, v["name"], material, U)
    if where == "U_ref" and v["law"] not in ("kelvin_voigt", "least_squares"):  # fitted
        assert e_p == pytest.approx(export(material, code.lower())["target"]["e"], rel=1e-7)


@pytest.fixture(scope="module", autouse=True)
def table(tmp_path_factory):
    yield
    if not ROWS:
        return
    path = tmp_path_factory.getbasetemp() / "engines.md"
    lines = ["| code | version | material | law | U0 (m/s) | predicted e | measured e | rel. "
             "error | predicted t_c (ms) | measured t_c (ms) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in ROWS:
        lines.append(f"| {r['code']} | {r['version']} | {r['material']} | {r['law']} | "
                     f"{r['U']:.4g} | {r['e_pred']:.6f} | {r['e_meas']:.6f} | "
                     f"{r['e_meas'] / r['e_pred'] - 1:+.1e} | {1e3 * r['t_pred']:.5g} | "
                     f"{1e3 * r['t_meas']:.5g} |")
    path.write_text("\n".join(lines) + "\n")
    print(f"\nengines' table: {path}")


@pytest.mark.parametrize("where", WHERE)
@pytest.mark.parametrize("material", MATERIALS)
@pytest.mark.parametrize("name", list(LAMMPS_VARIANTS))
@pytest.mark.parametrize("build", ["pypi", "debian"])
def test_lammps(build, name, material, where):
    exe = lammps_executables().get(build)
    if exe is None:
        pytest.skip(f"LAMMPS ({build}) is not installed: make engines (PyPI "
                    "lammps==2025.7.22.0.0, Debian lammps)")
    version = lammps_version(exe)
    v = variant(material, "lammps", name)
    if LAMMPS_VARIANTS[name] and version.endswith("2021"):
        # the stated minimum version: 2021 refuses damping coeff_restitution
        c = case(material)
        with pytest.raises(RuntimeError, match="unrecognized damping model"):
            run_lammps(exe, v["input"], c["M"], c["R"], c["U_ref"], predicted(v, c["U_ref"])[1])
        return
    # velocity Verlet with the damping switched on mid-step at impact: first order in dt
    # (20000 steps a contact): up to 2e-4 in e for BR's strong damping, < 1e-6 for NR
    check("LAMMPS", version, material, v, where,
          lambda s, M, R, U, t: run_lammps(exe, s, M, R, U, t), 5e-4, 2e-3)


@pytest.mark.parametrize("where", WHERE)
@pytest.mark.parametrize("material", MATERIALS)
@pytest.mark.parametrize("index", [0, 1])
def test_yade(index, material, where):
    try:
        _, version = yade_executable()
    except EngineMissing as err:
        pytest.skip(str(err))
    v = export(material, "yade")["variants"][index]
    check("Yade", version, material, v, where, run_yade, 3e-4, 2e-3)


MULTIBODY = {"drake": ("Drake", drake_version, run_drake),
             "simbody": ("Simbody", simbody_version, run_simbody)}


@pytest.mark.parametrize("where", WHERE)
@pytest.mark.parametrize("material", MATERIALS)
@pytest.mark.parametrize("match", ["U_ref", "least_squares"])
@pytest.mark.parametrize("code", list(MULTIBODY))
def test_multibody(code, match, material, where):
    """Drake's point contact and Simbody's Hunt-Crossley force, matched at U_ref and by least
    squares over the range (the speed_range snippet): adaptive integrators at 1e-10, so e to
    1e-6 and t_c to the sampling (3 t_c / 20000-30000)."""
    label, version_of, run = MULTIBODY[code]
    try:
        version = version_of()
    except EngineMissing as err:
        pytest.skip(str(err))
    v = export(material, code)["variants"][0]
    if match == "least_squares":
        ls = v["speed_range"]["least_squares"]
        v = {"name": f"{v['name']}, least squares over the range", "law": match,
             "input": ls["input"], "force_law": ls["force_law"]}
    check(label, version, material, v, where, run, 1e-6, 2e-4)


@pytest.mark.parametrize("code", ["liggghts", "mercurydpm", "chrono", "musen"])
def test_codes_not_run_here_say_why(code):
    """The codes with no PyPI or Debian package: not run; each export says so."""
    for v in export("NR", code)["variants"]:
        if v["name"] != "LinearViscoelasticNormalSpecies":
            assert any("not run here" in n for n in v["notes"]), (code, v["name"])
    pytest.skip(f"{code}: neither on PyPI nor in Debian; its export's formulas are checked in "
                "tests/unit/test_contact_laws.py")
