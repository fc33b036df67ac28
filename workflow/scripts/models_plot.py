"""Snakemake adapter for rule models_plot: draw results/models/kv_vs_paper.nc."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.models import plot_models

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    paths = plot_models(ds, smk.params.stem)
    log.info("wrote %s", ", ".join(map(str, paths)))
