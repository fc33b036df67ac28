"""Snakemake adapter for rule measurements_bootstrap: pairs bootstrap of T, q, C, with
progress lines in the log.  The science is in viscoimpact.measurements."""

from viscoimpact.io import read_netcdf, script_log, write_netcdf
from viscoimpact.measurements.bootstrap import bootstrap_dataset

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    entry = dict(smk.params.entry)
    n, seed = int(entry["bootstrap_resamples"]), int(entry["seed"])
    ds = read_netcdf(smk.input.nc)
    log.info("bootstrap of %s: %d resamples of %d impacts, seed %d", entry["name"], n,
             ds.sizes["impact"], seed)

    def progress(done, total, width=30):
        k = width * done // total
        log.info("bootstrap [%s%s] %d/%d (%3.0f %%)", "#" * k, "-" * (width - k), done, total,
                 100.0 * done / total)

    boot = bootstrap_dataset(ds, n, seed, progress=progress, chunk=max(100, -(-n // 20)))
    a = boot.attrs
    log.info("bootstrap sd: T %.3g s, q %.3g, C %.3g Pa (covariance: %.3g, %.3g, %.3g); "
             "%d degenerate resamples", a["T_s_boot_stderr"], a["q_boot_stderr"],
             a["C_Pa_boot_stderr"], ds.attrs["T_s_stderr"], ds.attrs["q_stderr"],
             ds.attrs["C_Pa_stderr"], a["n_degenerate"])
    write_netcdf(boot, smk.output.nc, config={"measurement": entry})
    log.info("wrote %s", smk.output.nc)
