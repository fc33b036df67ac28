"""Snakemake adapter for rule adequacy7_plot: draw results/models/approx7_adequacy.nc."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.models import plot_adequacy

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    paths = plot_adequacy(read_netcdf(smk.input.nc), smk.params.stem)
    log.info("wrote %s", ", ".join(map(str, paths)))
