"""Snakemake adapter for rule measurements_restitution: fit what one user's impact CSV
identifies without (all) contact times into results/measurements/{name}/restitution_fit.nc.
The steps are viscoimpact.runs (read, check, fit, write), as ``viscoimpact invert`` runs them."""

from viscoimpact import runs
from viscoimpact.io import script_log

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    entry = dict(smk.params.entry)
    log.info("measurement %s: %s", entry["name"], entry)
    imp = runs.read(smk.input.csv, entry, log.info)
    # an approx7_warning reaches the log as the library's MeasurementsWarning (script_log)
    ds = runs.compute(imp, entry, say=log.info)
    # a file rewritten while it was read: the output is removed and the job fails
    runs.write(ds, smk.output.nc, entry, imp)
    log.info("wrote %s", smk.output.nc)
