"""Snakemake adapter for rule measurements_compute: invert one user's impact CSV into
results/measurements/{name}/spectrum.nc.  The science is in viscoimpact.measurements."""

import hashlib
from pathlib import Path

from viscoimpact.io import script_log, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.measurements.dataset import spectrum_dataset
from viscoimpact.measurements.invert import paper_br_law
from viscoimpact.measurements.read import read_impacts

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    entry = dict(smk.params.entry)
    log.info("measurement %s: %s", entry["name"], entry)
    imp = read_impacts(smk.input.csv, float(entry["gravity_m_s2"]))
    log.info("read %d impacts from %s (restitution from column %s)", imp.n, imp.path,
             imp.restitution_source)
    ds = spectrum_dataset(imp, nu=float(entry["poisson_ratio"]),
                          n_grid=int(entry["grid_points"]),
                          paper=paper_br_law(load_materials(smk.input.materials),
                                             nu=float(smk.params.nu_rubber)),
                          name=entry["name"], model=entry["model"],
                          tolerance=float(entry["model_tolerance"]))
    # the hash of the bytes that were parsed, not of the file as it is now
    ds.attrs["source_sha256"] = imp.sha256
    a = ds.attrs
    log.info("T = %.6g +- %.2g s, q = %.6g +- %.2g, C = %.6g +- %.2g Pa (%d impacts, "
             "residual sd of ln beta %.3g)", a["T_s"], a["T_s_stderr"], a["q"], a["q_stderr"],
             a["C_Pa"], a["C_Pa_stderr"], a["n_impacts"], a["residual_sd_ln_beta"])
    log.info("model %s (tolerance %g): served by %s; the ladder bounds the error of (7) at "
             "these impacts by %.3g", a["model"], a["model_tolerance"], a["model_served"],
             a["approx7_error_bound"])
    if a["model_served"] == "full":
        log.info("full model: %d evaluations, %.3g s; the (7) fit: T = %.6g s, q = %.6g, "
                 "C = %.6g Pa", a["full_nfev"], a["full_seconds"], a["approx7_T_s"],
                 a["approx7_q"], a["approx7_C_Pa"])
    # an approx7_warning reaches the log as the library's MeasurementsWarning (script_log)
    log.info("paper's BR: T = %.6g s, q = %.6g, C = %.6g Pa", a["paper_T_s"], a["paper_q"],
             a["paper_C_Pa"])
    write_netcdf(ds, smk.output.nc, config={"measurement": entry})
    # a file rewritten while it was read: fail (Snakemake then removes the output), since the
    # result would count as up to date (it is newer than the rewritten file)
    now = hashlib.sha256(Path(smk.input.csv).read_bytes()).hexdigest()
    if now != imp.sha256:
        raise RuntimeError(f"{smk.input.csv} changed while this job read it (SHA-256 "
                           f"{imp.sha256[:12]}... parsed, {now[:12]}... now): rerun")
    log.info("wrote %s", smk.output.nc)
