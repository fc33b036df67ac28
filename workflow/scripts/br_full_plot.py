"""Snakemake adapter for rule br_full_plot: draw results/models/br_full.nc (no re-fit) and
write the numbers the report caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.br_full import plot_br_full
from viscoimpact.replication.captions import br_full_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    paths = plot_br_full(ds, smk.params.stem)
    paths.append(write_fragment([br_full_numbers(ds)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
