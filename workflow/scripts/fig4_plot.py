"""Snakemake adapter for rule fig4_plot: draw Fig. 4 and the BR spectrum figure, and write the
numbers their report caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.fig4 import plot_br_spectrum, plot_fig4
from viscoimpact.replication.captions import fig4_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    impact, spectrum = read_netcdf(smk.input.impact), read_netcdf(smk.input.spectrum)
    paths = plot_fig4(impact, smk.params.fig4_stem)
    paths += plot_br_spectrum(spectrum, smk.params.spectrum_stem)
    paths.append(write_fragment([fig4_numbers(impact, spectrum)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
