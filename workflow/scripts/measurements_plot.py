"""Snakemake adapter for rule measurements_plot: draw results/measurements/{name}/spectrum.*
from spectrum.nc (and bootstrap.nc when the bootstrap is on), and write the numbers the report
caption quotes (viscoimpact.runs.draw)."""

from viscoimpact import runs
from viscoimpact.io import script_log

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    boot = smk.input.boot if "boot" in smk.input.keys() else None
    paths = runs.draw(smk.input.nc, smk.params.stem, smk.output.numbers, boot=boot)
    log.info("wrote %s", ", ".join(map(str, paths)))
