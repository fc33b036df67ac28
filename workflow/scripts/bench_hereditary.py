"""Snakemake adapter for rule bench_hereditary: work-precision of the fast hereditary solver on
the BR Prony series, Radau at rtol 1e-8 timed in the same process."""

from viscoimpact.bench.hereditary import (
    hereditary_summary,
    hereditary_work_precision,
    prony_inversion_bench,
)
from viscoimpact.io import read_netcdf, script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.bench)
    h = cfg["hereditary"]
    ds = hereditary_work_precision(
        per_decade=h["per_decade"], rtols=h["rtols"], repeats=h["repeats"],
        radau_repeats=h["radau_repeats"], log=log.info,
    )
    # issue 23's targets beside (one solve, batch, sensitivities, the Prony inversion)
    ds.attrs.update({f"prony_{k}": v for k, v in prony_inversion_bench(log=log.info).items()})
    write_netcdf(ds, smk.output[0], config={"bench": cfg})
    log.info("%s", hereditary_summary(read_netcdf(smk.output[0])))
    log.info("wrote %s", smk.output[0])
