"""Snakemake adapter for rule contact_laws_compute: the DEM/multibody contact laws against the
paper's model for the paper's materials.  The science is in
viscoimpact.replication.contact_laws."""

from viscoimpact.io import script_log, write_csv, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.replication.contact_laws import paper_adequacy, paper_comparison

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg, mcfg = dict(smk.params.models), dict(smk.params.materials)
    log.info("settings: %s, %s", cfg, mcfg)
    names = list(cfg["laws_materials"])
    nu = {n: float(mcfg["poisson_ratio_rubber"] if n in ("BR", "NR")
                   else mcfg["poisson_ratio_glassy"]) for n in names}
    ds = paper_comparison(names, int(cfg["laws_n_speeds"]), nu,
                          data=load_materials(smk.input.materials),
                          rho_steel=float(mcfg["density_steel"]))
    table = paper_adequacy(ds, [float(t) for t in cfg["laws_tolerances"]])
    log.info("adequacy:\n%s", table.to_string(index=False))
    write_netcdf(ds, smk.output.nc, config={"models": cfg, "materials": mcfg})
    write_csv(table, smk.output.csv)
    log.info("wrote %s and %s", smk.output.nc, smk.output.csv)
