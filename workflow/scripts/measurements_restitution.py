"""Snakemake adapter for rule measurements_restitution: fit what one user's impact CSV
identifies without (all) contact times into results/measurements/{name}/restitution_fit.nc.
The science is in viscoimpact.measurements.identify."""


from viscoimpact.io import script_log, write_netcdf
from viscoimpact.measurements.identify import restitution_dataset
from viscoimpact.measurements.read import read_impacts

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    entry = dict(smk.params.entry)
    log.info("measurement %s: %s", entry["name"], entry)
    imp = read_impacts(smk.input.csv, float(entry["gravity_m_s2"]))
    log.info("read %d impacts (%d with a contact time) from %s (speed from %s, restitution "
             "from %s)", imp.n, int(imp.has_time.sum()), imp.path, imp.speed_source,
             imp.restitution_source)
    ds = restitution_dataset(imp, entry, name=entry["name"])
    ds.attrs["source_sha256"] = imp.sha256  # the hash of the bytes that were parsed
    a = ds.attrs
    for k in ("q", "T_s", "C_Pa", "T_C25", "G_i_Pa", "eta_i_Pa_s", "P_eta_over_G35"):
        if k in a:
            log.info("%s = %.6g +- %.2g", k, a[k], a[f"{k}_stderr"])
    log.info("not identifiable: %s; notes: %s", a["not_identifiable"], a["notes"])
    # an approx7_warning reaches the log as the library's MeasurementsWarning (script_log)
    log.info("model %s (tolerance %g): served by %s; the ladder bounds the error of (7) at "
             "these impacts by %.3g", a["model"], a["model_tolerance"], a["model_served"],
             a["approx7_error_bound"])
    write_netcdf(ds, smk.output.nc, config={"measurement": entry})
    log.info("wrote %s", smk.output.nc)
