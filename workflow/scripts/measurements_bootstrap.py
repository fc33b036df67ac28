"""Snakemake adapter for rule measurements_bootstrap: pairs bootstrap of T, q, C, with
progress lines in the log (viscoimpact.runs.bootstrap)."""

from viscoimpact import runs
from viscoimpact.io import script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    entry = dict(smk.params.entry)
    boot = runs.bootstrap(smk.input.nc, entry, log.info)
    write_netcdf(boot, smk.output.nc, config={"measurement": entry})
    log.info("wrote %s", smk.output.nc)
