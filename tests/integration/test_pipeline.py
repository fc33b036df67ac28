"""End-to-end: the Snakemake pipeline on small grids, in a temporary directory (Figs. 1-4 and
the replication table)."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import SMALL, proc_output, run_snakemake

from viscoimpact import __version__
from viscoimpact.io import read_netcdf

pytestmark = pytest.mark.slow

# the run itself is the session fixture `pipeline` of conftest.py, shared with
# test_reproducibility.py, test_interrupt.py and test_config.py
OUTPUTS = ["results/fig2/k_beta.nc", "results/fig2/asymptote_validity.csv",
           "results/fig2/fig2_k_beta.png", "results/fig2/fig2_k_beta.pdf",
           "results/fig3/fig3_energy.nc", "results/fig3/eta_i.csv",
           "results/fig3/fig3_energy.png", "results/fig3/fig3_energy.pdf",
           "results/fig4/br_spectrum.nc", "results/fig4/fig4_impact.nc",
           "results/fig4/fig4_impact.png", "results/fig4/fig4_impact.pdf",
           "results/fig4/br_spectrum.png", "results/fig4/br_spectrum.pdf",
           "results/replication.csv", "results/replication.md",
           "results/models/kv_vs_paper.nc", "results/models/kv_vs_paper_differences.csv",
           "results/models/kv_vs_paper.png", "results/models/approx7_br.nc",
           "results/models/approx7_one_mode.nc", "results/models/approx7_rows.csv",
           "results/models/approx7.png", "results/models/approx7_adequacy.nc",
           "results/models/approx7_adequacy.png", "results/models/br_full.nc",
           "results/models/br_full_params.csv", "results/models/br_full.png",
           "results/models/br_full.pdf", "results/models/br_full_numbers.rst",
           "results/models/br_prony.nc", "results/models/br_prony_rows.csv",
           "results/models/br_prony.png", "results/models/br_prony.pdf",
           "results/models/material.nc", "results/models/material.png",
           "results/models/material.pdf", "results/models/material_numbers.rst"]
VARIABLES = ["K", "s", "tau_i", "tau_m", "y_m", "K_small_beta", "K_large_beta"]
CSV_COLUMNS = ["asymptote", "beta_min", "beta_max", "K_min", "K_max", "tolerance",
               "paper_claim", "rel_err_at_paper_bound", "rule", "verdict"]


def _dry_run(pipeline, *args):
    proc = run_snakemake(pipeline["snakefile"], pipeline["work"], "-n", *args,
                         configfile=pipeline["config"])
    assert proc.returncode == 0, proc_output(proc)
    return proc.stdout + proc.stderr


def test_netcdf(pipeline):
    ds = read_netcdf(pipeline["work"] / "results/fig2/k_beta.nc")
    beta = ds["beta"].values
    assert beta.size == 9 and np.all(np.diff(beta) > 0)
    np.testing.assert_allclose(beta[[0, -1]], [1e-3, 1e2], rtol=1e-12)
    for name in VARIABLES:
        assert name in ds.data_vars, name
        assert ds[name].dims == ("beta",)
        for attr in ("long_name", "units"):
            assert isinstance(ds[name].attrs.get(attr), str), (name, attr)
    for attr in ("paper", "equations", "solver", "tolerance", "package_version", "config"):
        assert attr in ds.attrs, attr
    assert ds.attrs["package_version"] == __version__
    assert json.loads(ds.attrs["config"]) == {"fig2": SMALL["fig2"]}
    k = ds["K"].values
    assert np.all(np.isfinite(k)) and np.all((k >= 0) & (k <= 1))
    assert np.all(np.diff(k) < 0), "K must decrease with beta"


def test_csv(pipeline):
    df = pd.read_csv(pipeline["work"] / "results/fig2/asymptote_validity.csv")
    assert list(df.columns) == CSV_COLUMNS
    assert len(df) >= 1
    assert np.all(df["tolerance"] == SMALL["fig2"]["validity_tolerance"])
    assert set(df["verdict"]) <= {"agrees", "differs"}


def test_figures_and_logs(pipeline):
    work = pipeline["work"]
    assert (work / "results/fig2/fig2_k_beta.png").read_bytes().startswith(b"\x89PNG")
    assert (work / "results/fig2/fig2_k_beta.pdf").read_bytes().startswith(b"%PDF")
    for rule in ("fig2_compute", "fig2_plot", "fig3_compute", "fig3_plot", "fig4_compute",
                 "fig4_plot", "replication"):
        assert (work / "logs" / f"{rule}.log").stat().st_size > 0, rule
    for stem in ("fig3/fig3_energy", "fig4/fig4_impact", "fig4/br_spectrum"):
        assert (work / f"results/{stem}.png").read_bytes().startswith(b"\x89PNG")
        assert (work / f"results/{stem}.pdf").read_bytes().startswith(b"%PDF")


def _nc_checked(path, dims_of):
    ds = read_netcdf(path)
    for name, v in ds.variables.items():
        # text (a label, a route) is not a quantity: no units (viscoimpact.cf, CF-1.x)
        for attr in ("long_name", "units") if v.dtype.kind not in "OSU" else ("long_name",):
            assert isinstance(v.attrs.get(attr), str), (path.name, name, attr)
    for attr in ("paper", "equations", "solver", "tolerance", "package_version", "config"):
        assert attr in ds.attrs, (path.name, attr)
    for name, dims in dims_of.items():
        assert ds[name].dims == dims, (path.name, name)
    return ds


def test_fig3_netcdf(pipeline):
    ds = _nc_checked(pipeline["work"] / "results/fig3/fig3_energy.nc", {
        "Ed_full": ("sample", "U0"), "model_full": ("sample", "U0"),
        "bound_Ed_full": ("sample", "U0"), "Ed_eq13": ("sample", "U0"),
        "Ed_published": ("material", "U0"), "Ed_law_III": ("U0",), "eta_i": ("sample",),
        "fit_fixed_c_stderr": ("material",), "point_Ed": ("point",)})
    cfg = json.loads(ds.attrs["config"])
    assert cfg["fig3"] == SMALL["fig3"] and "poisson_ratio_glassy" in cfg["materials"]
    assert ds.sizes["U0"] == 13 and ds.sizes["sample"] == 3 and ds.sizes["point"] == 24
    assert round(float(ds["coeff_eq13"]), 3) == 1.444  # Eq. (13), from the solver
    assert np.all(ds["bound_Ed_full"].values <= SMALL["fig3"]["tolerance"])
    codes = set(np.unique(ds["model_full"].values))
    assert codes <= set(range(4)) and ds["model_full"].attrs["flag_meanings"]
    # Eq. (13) overestimates the loss everywhere the solver serves the full curve
    assert np.all(ds["Ed_eq13"].values[:, -1] > ds["Ed_full"].values[:, -1])


def test_fig4_netcdf(pipeline):
    br = _nc_checked(pipeline["work"] / "results/fig4/br_spectrum.nc", {
        "G_closed": ("t",), "G_numeric": ("t",), "eta_numeric": ("t",), "H_numeric": ("t",),
        "G_ratio_at": ("t_check",)})
    np.testing.assert_allclose(br["G_numeric"], br["G_closed"], rtol=1e-9)
    np.testing.assert_allclose(br["H_numeric"], br["H_closed"], rtol=1e-9)
    f4 = _nc_checked(pipeline["work"] / "results/fig4/fig4_impact.nc", {
        "X_viscoelastic": ("t",), "t_hertz": ("X",), "K_BR": ("t",), "model_BR": ("t",),
        "bound_BR": ("t",), "K_NR": ("nr_case", "t"), "X_min": ("ball",)})
    assert np.all(f4["bound_BR"].values <= SMALL["fig4"]["tolerance"])
    assert np.all(np.diff(f4["K_BR"].values) > 0)  # longer impacts, smaller beta, larger K


def test_every_listed_output_exists(pipeline):
    for rel in OUTPUTS:
        path = pipeline["work"] / rel
        assert path.is_file() and path.stat().st_size > 0, rel


def test_br_full_outputs(pipeline):
    """The BR spectrum through the full model: every variable labelled, the stand-in data said
    so, the small config's grid, the fit no worse than the paper's values under the same
    model, and its rows in the replication table with the stand-in note."""
    work = pipeline["work"]
    ds = _nc_checked(work / "results/models/br_full.nc", {
        "K_data": ("impact",), "K_fit": ("reading", "impact"), "params": ("model", "param"),
        "cov": ("reading", "param", "param2"), "G_ratio": ("model", "t"), "H": ("model", "t")})
    cfg = json.loads(ds.attrs["config"])
    assert cfg["br_full"]["n_speeds"] == SMALL["br_full"]["n_speeds"]
    assert ds.sizes["impact"] == 6 * SMALL["br_full"]["n_speeds"]
    assert ds.sizes["t"] == SMALL["br_full"]["n_t"] and "STAND-IN" in ds.attrs["data_note"]
    assert np.all(ds["rms_residual"].values < ds["rms_residual_paper"].values)
    params = pd.read_csv(work / "results/models/br_full_params.csv")
    assert list(params["model"]) == ["paper", "kept", "dropped"]
    np.testing.assert_allclose(params["q"], ds["params"].sel(param="q").values, rtol=1e-12)
    for ext, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF")):
        assert (work / f"results/models/br_full.{ext}").read_bytes().startswith(magic)
    df = pd.read_csv(work / "results/replication.csv").set_index("id")
    ids = [i for i in df.index if i.startswith("br_full.")]
    assert len(ids) == 6 and df.loc[ids, "note"].str.contains("STAND-IN DATA").all()


def test_replication_table(pipeline):
    from viscoimpact.replication.table import COLUMNS, REQUIRED_IDS, VERDICTS

    work = pipeline["work"]
    df = pd.read_csv(work / "results/replication.csv")
    assert list(df.columns) == list(COLUMNS)
    assert set(REQUIRED_IDS) <= set(df["id"]) and df["id"].is_unique
    assert set(df["verdict"]) <= set(VERDICTS)
    v = df.set_index("id")["verdict"]
    # numbers that do not depend on the small grids: against the paper's printed values
    for nid in ("coeff_3460", "slope_11136", "coeff_1444", "tau_i_elastic", "eta_PMMA",
                "BR_G_ratio_2ms", "BR_G_ratio_20ms", "BR_eta_2ms", "BR_eta_20ms",
                "BR_H_slope", "NR_eta"):
        assert v[nid] == "agrees", nid
    assert v["eq10_exponent"] == "corrected" and v["t_i_U0_exponent"] == "corrected"
    assert v["large_beta_validity_K"] == "differs"
    assert np.all(np.isfinite(df["reproduced_value"]))
    md = (work / "results/replication.md").read_text(encoding="utf-8")
    assert all(f"| {nid} |" in md for nid in df["id"])


def test_restyling_does_not_resolve(pipeline):
    out = _dry_run(pipeline, "--forcerun", "fig2_plot", "fig3_plot", "fig4_plot")
    for rule in ("fig2_plot", "fig3_plot", "fig4_plot"):
        assert f"rule {rule}:" in out, rule
    for rule in ("fig2_compute", "fig3_compute", "fig4_compute", "replication"):
        assert f"rule {rule}:" not in out, rule


def _dry_run_with_edit(pipeline, path: Path, comment: str) -> str:
    """The dry run of the shared run with ``comment`` appended to the workflow copy's
    ``path``, made newer than the outputs (an hour from now: the checkout itself may be older);
    the file, content and time stamps, is restored afterwards.  Snakemake reruns on a newer
    input only if its content changed (it keeps checksums), hence the edit."""
    text, st = path.read_text(), path.stat()
    path.write_text(text + comment)
    later = time.time() + 3600
    os.utime(path, (later, later))
    try:
        return _dry_run(pipeline)
    finally:
        path.write_text(text)
        os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))


def test_data_file_change_reruns(pipeline):
    path = pipeline["snakefile"].parent / "src" / "viscoimpact" / "data" / "okuda_choi_1979_Ed.csv"
    out = _dry_run_with_edit(pipeline, path, "# edited\n")
    assert "rule fig3_compute:" in out and "rule replication:" in out
    assert "rule fig4_compute:" not in out


@pytest.mark.parametrize(
    ("module", "expected", "not_expected"),
    [("plots/common", ["fig2_plot", "fig3_plot", "fig4_plot"], ["fig2_compute", "fig3_compute"]),
     ("plots/fig2", ["fig2_plot"], ["fig2_compute", "fig3_plot", "fig4_plot"]),
     ("replication/table", ["replication"], ["fig3_compute", "fig4_compute", "fig3_plot"]),
     ("replication/captions", ["fig1_plot", "fig2_plot", "fig3_plot", "fig4_plot", "approx7_plot"],
      ["fig1_compute", "fig2_compute", "fig3_compute", "fig4_compute", "approx7_compute"]),
     ("model/kernels", ["fig2_compute", "fig2_plot"], []),
     ("model/native", ["fig2_compute", "fig1_compute"], []),
     ("universal", ["fig2_compute", "fig3_compute", "fig4_compute"], ["fig1_compute", "fig1_plot"]),
     ("replication/fig2", ["fig2_compute", "fig2_plot"], ["fig3_compute", "fig1_compute"])],
)
def test_source_change_reruns(pipeline, module, expected, not_expected):
    path = pipeline["snakefile"].parent / "src" / "viscoimpact" / f"{module}.py"
    out = _dry_run_with_edit(pipeline, path, "\n# edited\n")
    for rule in expected:
        assert f"rule {rule}:" in out, (module, rule)
    for rule in not_expected:
        assert f"rule {rule}:" not in out, (module, rule)


def test_material_outputs(pipeline):
    """The material stage on the shipped synthetic master curve: its fit reproduces the curve
    (7-digit rounding), the full model at every ball and speed, the rung served."""
    ds = read_netcdf(pipeline["work"] / "results/models/material.nc")
    assert ds.sizes["speed"] == SMALL["material"]["n_speeds"] and ds.sizes["diameter"] == 3
    assert ds.attrs["fit_residual"] < 1e-6 and "cal_err_lt" not in ds
    assert np.all((ds["K_full"] > 0) & (ds["K_full"] < 1))
    assert set(np.unique(ds["level"].values.astype(str))) <= {"full"} | {
        f"{r}:{m}" for r in ("approx7", "loss_tangent")
        for m in ("eq11", "eq12", "interpolant", "solver")}
