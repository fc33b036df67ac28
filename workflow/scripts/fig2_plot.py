"""Snakemake adapter for rule fig2_plot: draw Fig. 2 from results/fig2/k_beta.nc and write the
numbers its report caption quotes (with results/fig2/asymptote_validity.csv)."""

import pandas as pd

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.fig2 import plot_fig2
from viscoimpact.replication.captions import data_table, fig2_numbers, write_fragment

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = read_netcdf(smk.input.nc)
    paths = plot_fig2(ds, smk.params.stem)
    validity = pd.read_csv(smk.input.csv)
    paths.append(write_fragment([fig2_numbers(ds, validity)], smk.output.numbers))
    # the validity table as the report shows it, 4 significant digits (the CSV has them all)
    paths.append(write_fragment([data_table(validity)], smk.output.table))
    log.info("wrote %s", ", ".join(map(str, paths)))
