"""Snakemake adapter for rules bench_plot_*: the work-precision chart, the stability map or the
hereditary work-precision chart."""

from viscoimpact.io import read_netcdf, script_log
from viscoimpact.plots.bench import (
    plot_hereditary_work_precision,
    plot_stability,
    plot_work_precision,
)

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    plot = {"work_precision": plot_work_precision, "stability": plot_stability,
            "hereditary": plot_hereditary_work_precision}[smk.params.kind]
    paths = plot(read_netcdf(smk.input.nc), smk.params.stem)
    log.info("wrote %s", ", ".join(map(str, paths)))
