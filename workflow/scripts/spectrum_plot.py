"""Snakemake adapter for rule spectrum_plot: draw results/models/br_spectrum.nc (no re-fit)."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.br_spectrum import plot_br_spectrum

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    paths = plot_br_spectrum(read_netcdf(smk.input.nc), smk.params.stem)
    log.info("wrote %s", ", ".join(map(str, paths)))
