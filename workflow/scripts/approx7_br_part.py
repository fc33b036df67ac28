"""Snakemake adapter for rule approx7_br_part: one BR ball, full hereditary model vs
approximation (7).  The science is in viscoimpact.replication.approx7 and
viscoimpact.hereditary_fast."""

from viscoimpact.io import script_log, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.replication.approx7 import br_dataset, br_grid

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.hereditary)
    i = int(smk.wildcards.i)
    materials = load_materials(smk.input.materials)
    diameters, speeds = br_grid(cfg, materials)
    dashpot = smk.wildcards.newtonian == "kept"
    log.info("BR ball %d of %d: diameter %g m, %d speeds, Newtonian part C T %s; settings %s",
             i + 1, diameters.size, diameters[i], speeds.size, smk.wildcards.newtonian, cfg)
    br = br_dataset(diameters[i:i + 1], speeds, lam_min=float(cfg["lam_min"]),
                    lam_max=float(cfg["lam_max"]), per_decade=int(cfg["per_decade"]),
                    rtol=float(cfg["rtol"]), dashpot=dashpot, materials=materials,
                    nu=float(smk.params.materials["poisson_ratio_rubber"]),
                    rho_steel=float(smk.params.materials["density_steel"]), log=log)
    log.info("K_full/K_7 - 1 from %.3g to %.3g", float(br["dK"].min()), float(br["dK"].max()))
    write_netcdf(br, smk.output[0], config={"hereditary": cfg})
    log.info("wrote %s", smk.output[0])
