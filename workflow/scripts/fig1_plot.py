"""Snakemake adapter for rule fig1_plot: draw Fig. 1 from results/fig1/contact_radius.nc and
write the numbers its report caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.fig1 import plot_fig1
from viscoimpact.replication.captions import fig1_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    paths = plot_fig1(ds, smk.params.stem)
    paths.append(write_fragment([fig1_numbers(ds)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
