"""Snakemake adapter for rule fig2_compute: K(beta) on the configured grid, and the validity
ranges of the asymptotes (11), (12).  The science is in viscoimpact.replication.fig2."""

from viscoimpact.io import script_log, write_csv, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.replication.fig2 import asymptote_validity, k_beta_dataset
from viscoimpact.replication.table import load_paper_numbers

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.fig2)
    log.info("fig2 settings: %s", cfg)
    ds = k_beta_dataset(
        beta_min=float(cfg["beta_min"]),
        beta_max=float(cfg["beta_max"]),
        n_beta=int(cfg["n_beta"]),
        rtol=float(cfg["rtol"]),
        served_tolerance=float(cfg["served_tolerance"]),
    )
    log.info("K(beta) on %d points, K from %.6g to %.6g", ds.sizes["beta"],
             float(ds["K"].max()), float(ds["K"].min()))
    paper = load_paper_numbers(smk.input.paper_numbers, load_materials(smk.input.data))
    validity = asymptote_validity(ds, tolerance=float(cfg["validity_tolerance"]), paper=paper)
    log.info("asymptote validity:\n%s", validity.to_string(index=False))
    write_netcdf(ds, smk.output.nc, config={"fig2": cfg})
    write_csv(validity, smk.output.csv)
    log.info("wrote %s and %s", smk.output.nc, smk.output.csv)
