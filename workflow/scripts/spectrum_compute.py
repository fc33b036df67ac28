"""Snakemake adapter for rule spectrum_compute: the BR spectrum from the stand-in impacts by
the Prony inversion through the full model.  Science: viscoimpact.replication.br_prony,
viscoimpact.measurements.prony_fit.  A failed inversion raises before anything is written."""

from viscoimpact.io import read_netcdf, script_log, write_csv, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.replication.br_prony import br_prony_dataset, br_prony_rows

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg, mcfg = dict(smk.params.br_full), dict(smk.params.materials)
    ds = br_prony_dataset(read_netcdf(smk.input.br_full), n_speeds=int(cfg["n_speeds"]),
                             materials=load_materials(smk.input.materials),
                             nu=float(mcfg["poisson_ratio_rubber"]),
                             rho_steel=float(mcfg["density_steel"]), log=log)
    rows = br_prony_rows(ds, tol=float(cfg["tolerance"]))
    log.info("rows:\n%s", rows.to_string())
    write_netcdf(ds, smk.output.nc, config={"br_full": cfg, "materials": mcfg})
    write_csv(rows, smk.output.csv)
    log.info("wrote %s, %s", smk.output.nc, smk.output.csv)
