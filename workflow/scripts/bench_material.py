"""Snakemake adapter for rule bench_material: issue 22's speed targets
(viscoimpact.bench.material), written as JSON."""

import json
import os

from viscoimpact.io import script_log, write_text

os.environ["NUMBA_NUM_THREADS"] = "1"  # before numba loads: one thread, as the target says

from viscoimpact.bench.material import run  # noqa: E402

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    res = run(masters=["../shared/data/dma/freq_user_master.csv"])
    log.info("%s", json.dumps(res, indent=2))
    write_text(json.dumps(res, indent=2) + "\n", smk.output[0])
