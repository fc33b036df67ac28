"""Snakemake adapter for rule fig1_compute (science in viscoimpact.contact)."""

from viscoimpact.io import script_log, write_netcdf
from viscoimpact.replication.fig1 import contact_radius_dataset

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.fig1)
    log.info("fig1 settings: %s", cfg)
    ds = contact_radius_dataset(cfg["s_values"], n_t=int(cfg["n_t"]), rtol=float(cfg["rtol"]))
    write_netcdf(ds, smk.output.nc, config={"fig1": cfg})
    log.info("wrote %s", smk.output.nc)
