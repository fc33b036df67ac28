"""The own-data pipeline: a malformed file stops the run before any job; the outputs, their
reruns and the caption numbers."""


from __future__ import annotations

import hashlib
import re

import numpy as np
import pytest
from conftest import REPO, copy_workflow, run_snakemake, write_config
from measurement_cases import MALFORMED, good_csv

from viscoimpact import measurements as m
from viscoimpact.io import read_netcdf

# a law unlike the paper's BR, and a compressible polymer, so nothing is tuned to BR
TRUE = {"T": 2.3e-3, "q": 0.45, "C": 3.0e5}
NU = 0.4
RHO = 7.8e3
DIAMETERS = np.array([0.005, 0.01, 0.02, 0.04])
SPEEDS = np.array([0.05, 0.3, 1.5])
HEADER = "ball_diameter_m,ball_density_kg_m3,speed_m_s,contact_time_s,K"
GOOD_ROWS = ["0.01,7800,0.3,0.0028,0.016", "0.02,7800,0.3,0.0063,0.032",
             "0.04,7800,0.3,0.0138,0.062", "0.04,7800,1.5,0.0097,0.046"]



# --- the pipeline -------------------------------------------------------------------------------


def _out(proc):
    return f"--- stdout\n{proc.stdout}\n--- stderr\n{proc.stderr}"


def _tree(root):
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.mark.slow
@pytest.mark.parametrize(("kind", "fragment"), [
    ("non-numeric cell", "bad.csv:3: column 'contact_time_s': not a number"),
    ("K above 1", "bad.csv:3: column 'K'"),
])
def test_malformed_file_stops_the_run_before_any_job(tmp_path, kind, fragment):
    # a real run (not -n) with a good and a bad file: not even the good one may run
    work = tmp_path / "work"
    (work / "results").mkdir(parents=True)
    (work / "results" / "keep.txt").write_text("earlier results\n")
    good = good_csv(work, "good.csv")
    (work / "bad.csv").write_text(MALFORMED[kind][0])
    cfg = write_config(tmp_path / "cfg.yaml", {"measurements": [
        {"name": "good", "file": str(good), "poisson_ratio": 0.5},
        {"name": "bad", "file": "bad.csv", "poisson_ratio": 0.5}]})
    before = _tree(work / "results")
    proc = run_snakemake(REPO / "Snakefile", work, "--cores", "1", configfile=cfg)
    assert proc.returncode != 0
    assert "invalid config" in proc.stderr and fragment in proc.stderr, _out(proc)
    assert _tree(work / "results") == before
    assert not (work / "logs").exists()


@pytest.fixture(scope="module")
def pipeline(tmp_path_factory):
    """The workflow copied and run on the shipped example (small bootstrap and grid)."""
    root = tmp_path_factory.mktemp("meas")
    snakefile = copy_workflow(root / "wf")
    cfg = write_config(root / "cfg.yaml", {"measurements": [
        {"name": "br_synthetic", "file": str(m.BR_SYNTHETIC_CSV), "poisson_ratio": 0.5,
         "bootstrap_resamples": 400, "seed": 3, "grid_points": 40}]})
    work = root / "work"
    targets = [f"results/measurements/br_synthetic/{f}" for f in
               ("spectrum.nc", "bootstrap.nc", "spectrum.png", "spectrum.pdf")]
    proc = run_snakemake(snakefile, work, "--cores", "2", *targets, configfile=cfg)
    assert proc.returncode == 0, _out(proc)
    return {"snakefile": snakefile, "config": cfg, "work": work}


@pytest.mark.slow
def test_pipeline_outputs(pipeline):
    d = pipeline["work"] / "results/measurements/br_synthetic"
    ds = read_netcdf(d / "spectrum.nc")
    assert ds.sizes["t_i"] == 40 and ds.sizes["impact"] == 30
    for a in ("T_s", "T_s_stderr", "q", "q_stderr", "C_Pa", "C_Pa_stderr", "paper",
              "equations", "solver", "package_version", "config", "source_sha256"):
        assert a in ds.attrs, a
    assert ds.attrs["synthetic"] == "all"
    assert ds.attrs["source_sha256"] == hashlib.sha256(
        m.BR_SYNTHETIC_CSV.read_bytes()).hexdigest()
    boot = read_netcdf(d / "bootstrap.nc")
    assert boot.sizes["resample"] == 400 and boot.attrs["seed"] == 3
    assert (d / "spectrum.png").read_bytes().startswith(b"\x89PNG")
    assert (d / "spectrum.pdf").read_bytes().startswith(b"%PDF")
    log = (pipeline["work"] / "logs/measurements_bootstrap/br_synthetic.log").read_text()
    assert "400/400 (100 %)" in log and "200/400" in log


@pytest.mark.slow
def test_outputs_are_in_all_and_restyling_does_not_recompute(pipeline):
    proc = run_snakemake(pipeline["snakefile"], pipeline["work"], "-n", "--forcerun",
                         "measurements_plot", configfile=pipeline["config"])
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, _out(proc)
    assert "rule measurements_plot:" in out
    assert "rule measurements_compute:" not in out and "rule measurements_bootstrap:" not in out
    all_inputs = out[out.index("rule all:"):]
    for f in ("spectrum.nc", "bootstrap.nc", "spectrum.png", "spectrum.pdf"):
        assert f"results/measurements/br_synthetic/{f}" in all_inputs, f


@pytest.mark.slow
def test_caption_numbers_come_from_the_results(pipeline, tmp_path):
    """The report's caption of the inverted data: the fit as spectrum.nc and bootstrap.nc
    have it, the paper's BR law as data/materials.yaml prints it (read here with yaml)."""
    import yaml
    from test_report import _after, _text, build_report

    d = "results/measurements/br_synthetic"
    results, _, _ = build_report(pipeline, tmp_path / "report.html",
                                 *(f"{d}/{f}" for f in ("spectrum.png", "spectrum.pdf")))
    text = _text(results[f"{d}/spectrum.png"]["caption"])
    a = read_netcdf(pipeline["work"] / f"{d}/spectrum.nc").attrs
    b = read_netcdf(pipeline["work"] / f"{d}/bootstrap.nc").attrs
    num = r"([0-9]+(?:\.[0-9]+)?(?:e-?[0-9]+)?)"
    fit = re.search(rf"T = {num} \+- {num} ms, q = {num} \+- {num}, C = {num} \+- {num} Pa",
                    text)
    assert fit, text
    np.testing.assert_allclose([float(x) for x in fit.groups()[::2]],
                               [1e3 * a["T_s"], a["q"], a["C_Pa"]], rtol=1e-3)
    np.testing.assert_allclose([float(x) for x in fit.groups()[1::2]],
                               [1e3 * a["T_s_stderr"], a["q_stderr"], a["C_Pa_stderr"]],
                               rtol=6e-2)
    assert f"{a['n_fit']} impacts with K < 1 (of {a['n_impacts']})" in text
    assert f"pairs bootstrap ({b['n_resamples']} resamples)" in text
    boot = re.search(rf"standard errors {num} ms, {num}, {num} Pa", text)
    assert boot, text
    np.testing.assert_allclose([float(x) for x in boot.groups()],
                               [1e3 * b["T_s_boot_stderr"], b["q_boot_stderr"],
                                b["C_Pa_boot_stderr"]], rtol=6e-2)
    br = yaml.safe_load(
        (REPO / "src/viscoimpact/data/materials.yaml").read_text())["materials"]["BR"]
    paper = text[text.index("the paper's BR law"):]
    E, ratio = br["tensile_modulus_minute"]["value"], br["C_over_Ge"]["value"]
    assert _after(paper, "T =") == pytest.approx(1e3 * br["beta_T"]["value"])
    assert _after(paper, "q =") == pytest.approx(br["beta_q"]["value"])
    assert _after(paper, "C =") == pytest.approx(ratio)
    assert _after(paper, "G_e =") == pytest.approx(ratio * E / 3, rel=1e-3)
    assert _after(paper, "E/(2(1+nu)) =") == pytest.approx(E / 3, rel=1e-3)
    assert _after(paper, "with E =") == pytest.approx(E)
