"""materials.density_steel reaches the contact-law comparison (issue 24 item 3): a changed
steel density reruns rule contact_laws_compute ("Params have changed") and changes its result
as the ball mass M = (4/3) pi rho R^3 says (the NR ball of 2.54 cm; checked against the closed
form, not against the code)."""

import math

import pytest
import yaml
from conftest import REPO, copy_workflow, proc_output, run_snakemake, write_config

from viscoimpact.io import read_netcdf

pytestmark = pytest.mark.slow

TARGET = "results/models/contact_laws.nc"


def _config(rho: float) -> dict:
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["models"].update(laws_materials=["NR"], laws_n_speeds=3)
    cfg["materials"]["density_steel"] = rho
    return cfg


def test_density_steel_reruns_contact_laws_and_changes_the_ball(tmp_path):
    snakefile = copy_workflow(tmp_path / "wf")
    work = tmp_path / "work"
    first = write_config(tmp_path / "a.yaml", _config(7.8e3))
    proc = run_snakemake(snakefile, work, "--cores", "1", TARGET, configfile=first)
    assert proc.returncode == 0, proc_output(proc)
    before = read_netcdf(work / TARGET)
    second = write_config(tmp_path / "b.yaml", _config(8.0e3))
    dry = run_snakemake(snakefile, work, "-n", "--cores", "1", TARGET, configfile=second)
    out = dry.stdout + dry.stderr
    assert dry.returncode == 0, proc_output(dry)
    assert "rule contact_laws_compute:" in out and "Params have changed" in out, out
    proc = run_snakemake(snakefile, work, "--cores", "1", TARGET, configfile=second)
    assert proc.returncode == 0, proc_output(proc)
    after = read_netcdf(work / TARGET)
    R = 0.0254 / 2
    for ds, rho in ((before, 7.8e3), (after, 8.0e3)):
        M = float(ds["ball_mass"].sel(material="NR"))
        assert M == pytest.approx(4 / 3 * math.pi * rho * R**3, rel=1e-12)
    # a heavier ball, a longer impact (t_i ~ M^(2/5) at fixed speed for NR's constant moduli)
    t0 = float(before["t_ref"].sel(material="NR"))
    t1 = float(after["t_ref"].sel(material="NR"))
    assert t1 / t0 == pytest.approx((8.0 / 7.8) ** 0.4, rel=1e-3)
