"""Snakemake adapter for rule models_compute: the paper's model vs Kelvin-Voigt Hertz on the
configured s grid, and where they differ.  The science is in viscoimpact.model_comparison."""

from viscoimpact.io import script_log, write_csv, write_netcdf
from viscoimpact.replication.kv_compare import comparison_dataset, difference_table

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.models)
    log.info("models settings: %s", cfg)
    ds = comparison_dataset(float(cfg["s_min"]), float(cfg["s_max"]), int(cfg["n_s"]),
                            rtol=float(cfg["rtol"]))
    table = difference_table([float(t) for t in cfg["thresholds"]], rtol=float(cfg["rtol"]))
    log.info("where the Kelvin-Voigt K first differs from the paper's:\n%s",
             table.to_string(index=False))
    write_netcdf(ds, smk.output.nc, config={"models": cfg})
    write_csv(table, smk.output.csv)
    log.info("wrote %s and %s", smk.output.nc, smk.output.csv)
