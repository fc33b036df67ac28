"""Snakemake adapter for rule fig3_plot: draw Fig. 3 from results/fig3/fig3_energy.nc and write
the numbers its report caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.fig3 import plot_fig3
from viscoimpact.replication.captions import fig3_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    tol = float(smk.params.validity_tolerance)
    paths = plot_fig3(ds, smk.params.stem, validity_tolerance=tol)
    paths.append(write_fragment([fig3_numbers(ds, tol)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
