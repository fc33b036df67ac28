"""Snakemake adapter for rule fig3_compute: E_d(U0) of PMMA and PS, Eq. (13), its coefficient
from the solver, the fits, eta_i and the full-solver prediction.  Science: viscoimpact.fig3."""

import numpy as np
import pandas as pd

from viscoimpact.io import script_log, write_csv, write_netcdf
from viscoimpact.materials import load_materials, read_ed_csv
from viscoimpact.replication.fig3 import fig3_dataset

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg, mcfg = dict(smk.params.fig3), dict(smk.params.materials)
    log.info("fig3 settings: %s; materials: %s", cfg, mcfg)
    data = load_materials(smk.input.data)
    table = read_ed_csv(smk.input.table)
    u0 = np.geomspace(float(cfg["u0_min"]), float(cfg["u0_max"]), int(cfg["n_u0"]))
    ds = fig3_dataset(data, table, float(mcfg["poisson_ratio_glassy"]), u0,
                      float(cfg["tolerance"]))
    log.info("c1 = %.12g, Eq. (13) coefficient = %.12g", float(ds["c1"]),
             float(ds["coeff_eq13"]))
    eta = pd.DataFrame({
        "material": ds["sample_material"].values,
        "diameter_mm": ds["sample_diameter"].values,
        "eta_i_Pa_s": ds["eta_i"].values,
        "route": ds["eta_i_route"].values,
        "eta_i_fit_Pa_s": ds["eta_i_fit"].values,
        "eta_i_fit_stderr_Pa_s": ds["eta_i_fit_stderr"].values,
        "eta_i_law_III_Pa_s": ds["eta_i_law_III"].values,
        "eta_i_full_solver_Pa_s": ds["eta_i_full_solver"].values,
        "eta_i_paper_Pa_s": ds["eta_i_reported"].values,
        "poisson_ratio": float(mcfg["poisson_ratio_glassy"]),
    })
    log.info("eta_i:\n%s", eta.to_string(index=False))
    models, counts = np.unique(ds["model_full"].values, return_counts=True)
    log.info("full-solver line served by %s", dict(zip(models.tolist(), counts.tolist(),
                                                       strict=True)))
    write_netcdf(ds, smk.output.nc, config={"fig3": cfg, "materials": mcfg})
    write_csv(eta, smk.output.csv)
    log.info("wrote %s and %s", smk.output.nc, smk.output.csv)
