"""Snakemake adapter for rule measurements_restitution_plot: draw restitution_fit.nc and write
the numbers the report caption quotes (viscoimpact.runs.draw)."""

from viscoimpact import runs
from viscoimpact.io import script_log

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    paths = runs.draw(smk.input.nc, smk.params.stem, smk.output.numbers)
    log.info("wrote %s", ", ".join(map(str, paths)))
