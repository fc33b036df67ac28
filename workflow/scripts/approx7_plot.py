"""Snakemake adapter for rule approx7_plot: draw results/models/approx7_*.nc and write the
numbers the report caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.models import plot_approx7
from viscoimpact.replication.captions import approx7_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    br, one = read_netcdf(smk.input.br), read_netcdf(smk.input.one)
    paths = plot_approx7(br, one, smk.params.stem)
    br_alt = read_netcdf(smk.input.br_alt)
    paths.append(write_fragment([approx7_numbers(br, one, br_alt)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
