"""Snakemake adapter for rule measurements_restitution_plot: draw restitution_fit.nc and write
the numbers the report caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.restitution_fit import plot_restitution_fit
from viscoimpact.replication.captions import restitution_fit_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    paths = plot_restitution_fit(ds, smk.params.stem)
    paths.append(write_fragment([restitution_fit_numbers(ds)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
