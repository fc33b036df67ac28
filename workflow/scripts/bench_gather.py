"""Snakemake adapter for rule bench_stability: gather the per-method stability sweeps."""

from viscoimpact.bench.stability import gather_stability
from viscoimpact.io import read_netcdf, script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    parts = {m: read_netcdf(p) for m, p in zip(smk.params.methods, smk.input.parts, strict=True)}
    ds = gather_stability(parts)
    ds.attrs.pop("method", None)
    write_netcdf(ds, smk.output[0], config={"bench": dict(smk.params.bench)})
    log.info("gathered %d methods into %s", len(parts), smk.output[0])
