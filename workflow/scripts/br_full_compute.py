"""Snakemake adapter for rule br_full_compute: the BR (T, q, C) of Eq. (10) fitted through the
full hereditary model to the paper's curves (stand-in data), both readings of C T.  Science:
viscoimpact.replication.br_full, viscoimpact.fit_full.  A fit that does not converge raises
(with its last iterate) before anything is written."""

import time

import pandas as pd

from viscoimpact.io import script_log, write_csv, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.replication.br_full import br_full_dataset

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg, mcfg = dict(smk.params.br_full), dict(smk.params.materials)
    t0 = time.perf_counter()
    ds = br_full_dataset(n_speeds=int(cfg["n_speeds"]), n_t=int(cfg["n_t"]),
                         t_min=float(cfg["t_min"]), t_max=float(cfg["t_max"]),
                         rtol=float(cfg["rtol"]), nu=float(mcfg["poisson_ratio_rubber"]),
                         rho_steel=float(mcfg["density_steel"]),
                         materials=load_materials(smk.input.materials), log=log)
    log.info("fits done in %.1f s (%d impacts)", time.perf_counter() - t0, ds.sizes["impact"])
    Ge = float(ds.attrs["G_e"])
    p, se = ds["params"], ds["params_se"]
    table = pd.DataFrame({
        "model": [str(m) for m in ds["model"].values],
        "T_s": p.sel(param="T").values, "T_s_stderr": se.sel(param="T").values,
        "q": p.sel(param="q").values, "q_stderr": se.sel(param="q").values,
        "C_Pa": p.sel(param="C").values, "C_Pa_stderr": se.sel(param="C").values,
        "C_over_G_e": p.sel(param="C").values / Ge,
        "C_over_G_e_stderr": se.sel(param="C").values / Ge,
        "rms_ln_residual": [float("nan"), *ds["rms_residual"].values],
        "rms_ln_residual_paper_params": [float("nan"), *ds["rms_residual_paper"].values],
    })
    log.info("parameters:\n%s", table.to_string())
    write_netcdf(ds, smk.output.nc, config={"br_full": cfg, "materials": mcfg})
    write_csv(table, smk.output.csv)
    log.info("wrote %s, %s", smk.output.nc, smk.output.csv)
