"""Snakemake adapter for rule measurements_prony_plot: draw spectrum_prony.nc
(viscoimpact.runs.draw; no caption numbers)."""

from viscoimpact import runs
from viscoimpact.io import script_log

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    paths = runs.draw(smk.input.nc, smk.params.stem, "")
    log.info("wrote %s", ", ".join(map(str, paths)))
