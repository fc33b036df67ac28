"""Snakemake adapter for rule spectrum_plot: draw results/models/br_prony.nc (no re-fit)."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.br_prony import plot_br_prony

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    paths = plot_br_prony(read_netcdf(smk.input.nc), smk.params.stem)
    log.info("wrote %s", ", ".join(map(str, paths)))
