"""Snakemake adapter for rule contact_laws_plot: draw results/models/contact_laws.nc and write
the numbers the report caption quotes."""

import pandas as pd

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.contact_laws import plot_contact_laws
from viscoimpact.replication.captions import contact_laws_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    table = pd.read_csv(smk.input.csv)
    paths = plot_contact_laws(ds, smk.params.stem)
    paths.append(write_fragment([contact_laws_numbers(ds, table)], smk.output.numbers))
    log.info("wrote %s", ", ".join(map(str, paths)))
