"""Snakemake adapter for rule bench_stability_method: one method over the stability grid and
its settings (the *_nan variants share the settings of their base method)."""

from viscoimpact.bench.methods import SETTING_KIND
from viscoimpact.bench.reference_set import reference_subset
from viscoimpact.bench.stability import stability
from viscoimpact.io import read_netcdf, script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.bench)
    method = smk.wildcards.method
    base = method.removesuffix("_nan")
    settings = cfg["stability"]["settings"][base] if SETTING_KIND[method] != "none" else None
    log.info("stability of %s, settings %s", method, settings)
    ref = reference_subset(read_netcdf(smk.input.ref), "stability")
    ds = stability(method, settings, ref, dict(cfg["limits"]),
                   tolerance_factor=cfg["tolerance_factor"], log=log)
    ds.attrs["method"] = method
    write_netcdf(ds, smk.output[0], config={"bench": cfg})
    log.info("wrote %s", smk.output[0])
