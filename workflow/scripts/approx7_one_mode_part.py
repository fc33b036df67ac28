"""Snakemake adapter for rule approx7_one_mode_part: one one-mode solid (the j-th G_1/G_inf)
over the lambda grid, full hereditary model vs approximation (7)."""

from viscoimpact.io import script_log, write_netcdf
from viscoimpact.replication.approx7 import one_mode_dataset, one_mode_grid

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.hereditary)
    j = int(smk.wildcards.j)
    g1, lam = one_mode_grid(cfg)
    log.info("one-mode solid %d of %d: G_1/G_inf = %g, %d lambda; settings %s", j + 1, g1.size,
             g1[j], lam.size, cfg)
    one = one_mode_dataset(lam, g1[j:j + 1], rtol=float(cfg["rtol"]), log=log)
    write_netcdf(one, smk.output[0], config={"hereditary": cfg})
    log.info("wrote %s", smk.output[0])
