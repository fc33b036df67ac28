"""Snakemake adapter for rule bench_invert_scale: viscoimpact invert of 1e3, 1e4, 1e5 impacts
through (7), wall time and peak memory (viscoimpact.bench.invert_scale)."""

from pathlib import Path

from viscoimpact.bench.invert_scale import scale_dataset, scale_text
from viscoimpact.io import atomic_path, script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    ds = scale_dataset(smk.params.sizes, smk.params.model, log=log)
    write_netcdf(ds, smk.output.nc)
    with atomic_path(Path(smk.output.txt), suffix=".txt") as tmp:
        Path(tmp).write_text(scale_text(ds), encoding="utf-8")
    log.info("wrote %s, %s", smk.output.nc, smk.output.txt)
