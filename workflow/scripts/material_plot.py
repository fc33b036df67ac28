"""Snakemake adapter for rule material_plot: draw results/models/material.nc (no solve) and
write the numbers the report caption quotes."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.material import plot_material
from viscoimpact.replication.captions import write_fragment
from viscoimpact.replication.material import material_numbers

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    paths = plot_material(ds, smk.params.stem)
    paths.append(write_fragment([material_numbers(ds)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
