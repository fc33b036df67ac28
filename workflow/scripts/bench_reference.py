"""Snakemake adapter for rule bench_reference: the 30-digit reference at every benchmark point
(the work-precision batch and the stability grid).  The science is in viscoimpact.bench."""

import numpy as np

from viscoimpact.bench.points import log_uniform_s
from viscoimpact.bench.reference_set import reference_dataset
from viscoimpact.io import script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.bench)
    wp, st = cfg["work_precision"], cfg["stability"]
    s_sets = {
        "work_precision": log_uniform_s(wp["n_s"], wp["s_min"], wp["s_max"], cfg["seed"]),
        "stability": np.logspace(np.log10(st["s_min"]), np.log10(st["s_max"]), st["n_s"]),
    }
    log.info("reference at %s points", {k: v.size for k, v in s_sets.items()})
    ds = reference_dataset(s_sets, dps=int(cfg["reference_dps"]), log=log)
    log.info("reference cost %.1f s in all, at most %.2f s per point",
             float(ds["seconds"].sum()), float(ds["seconds"].max()))
    write_netcdf(ds, smk.output[0], config={"bench": cfg})
    log.info("wrote %s", smk.output[0])
