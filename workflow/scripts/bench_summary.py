"""Snakemake adapter for rule bench_summary: the benchmark's numbers as text, the hereditary
solver's lines appended."""

from viscoimpact.bench.hereditary import hereditary_summary
from viscoimpact.bench.summary import summary
from viscoimpact.io import atomic_path, read_netcdf, script_log

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    text = summary(read_netcdf(smk.input.wp), read_netcdf(smk.input.stab),
                   target=float(smk.params.target))
    text = text.rstrip("\n") + "\n\n" + hereditary_summary(read_netcdf(smk.input.her)) + "\n"
    with atomic_path(smk.output[0], suffix=".txt") as tmp:
        tmp.write_text(text, encoding="utf-8")
    log.info("summary:\n%s", text)
