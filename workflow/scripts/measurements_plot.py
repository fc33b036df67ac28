"""Snakemake adapter for rule measurements_plot: draw results/measurements/{name}/spectrum.*
from spectrum.nc (and bootstrap.nc when the bootstrap is on), and write the numbers the report
caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.measurements import plot_measurement
from viscoimpact.replication.captions import measurements_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    boot = read_netcdf(smk.input.boot) if "boot" in smk.input.keys() else None
    paths = plot_measurement(ds, smk.params.stem, boot=boot)
    paths.append(write_fragment([measurements_numbers(ds, boot)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
