"""Snakemake adapter for rule measurements_compute: invert one user's impact CSV into
results/measurements/{name}/spectrum.nc.  The steps are viscoimpact.runs (read, check, fit,
write), as ``viscoimpact invert`` runs them."""

from viscoimpact import runs
from viscoimpact.io import script_log
from viscoimpact.materials import load_materials
from viscoimpact.measurements.invert import paper_br_law

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    entry = dict(smk.params.entry)
    log.info("measurement %s: %s", entry["name"], entry)
    imp = runs.read(smk.input.csv, entry, log.info)
    paper = paper_br_law(load_materials(smk.input.materials), nu=float(smk.params.nu_rubber))
    # an approx7_warning reaches the log as the library's MeasurementsWarning (script_log)
    ds = runs.compute(imp, entry, paper, log.info)
    log.info("paper's BR: T = %.6g s, q = %.6g, C = %.6g Pa", paper["T"], paper["q"],
             paper["C"])
    # a file rewritten while it was read: the output is removed and the job fails
    runs.write(ds, smk.output.nc, entry, imp)
    log.info("wrote %s", smk.output.nc)
