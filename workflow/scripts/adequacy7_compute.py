"""Snakemake adapter for rule adequacy7_compute: the error of approximation (7) against the full
hereditary model and the ladder's bound on it, for BR over ball and speed and over the breadth
of a spectrum.  Science: viscoimpact.replication.adequacy7, viscoimpact.ladder."""

from viscoimpact.io import script_log, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.replication.adequacy7 import adequacy_dataset

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    mcfg = dict(smk.params.materials)
    ds = adequacy_dataset(nu=float(mcfg["poisson_ratio_rubber"]),
                          rho_steel=float(mcfg["density_steel"]),
                          materials=load_materials(smk.input.materials), log=log)
    log.info("BR: error of (7) %.3g-%.3g; bound %.3g-%.3g", float(ds.err_br.min()),
             float(ds.err_br.max()), float(ds.bound_br.min()), float(ds.bound_br.max()))
    write_netcdf(ds, smk.output[0], config={"materials": mcfg})
    log.info("wrote %s", smk.output[0])
