"""Snakemake adapter for rule approx7_compute: gather the scattered hereditary grids and write
the replication rows.  The science is in viscoimpact.approx7."""

import json

from viscoimpact.io import read_netcdf, script_log, write_csv, write_netcdf
from viscoimpact.replication.approx7 import ALT_VARIANT, approx7_rows, gather

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive


def part_config(ds):
    """The hereditary settings a scattered part recorded (write_netcdf's config attribute)."""
    return json.loads(ds.attrs["config"])["hereditary"]


with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.hereditary)
    br = gather([read_netcdf(p) for p in smk.input.br], "diameter")
    br_alt = gather([read_netcdf(p) for p in smk.input.br_alt], "diameter")
    one = gather([read_netcdf(p) for p in smk.input.one], "g1")
    log.info("BR: K_full/K_7 - 1 from %.3g to %.3g, t_full/t_7 - 1 from %.3g to %.3g",
             float(br["dK"].min()), float(br["dK"].max()), float(br["dt"].min()),
             float(br["dt"].max()))
    rows = approx7_rows(br, one, tol=float(cfg["tolerance"]), br_alt=br_alt)
    log.info("rows:\n%s", rows[["id", "paper_value", "reproduced_value", "verdict"]].to_string())
    # each file records the settings its parts ran with and the gather's own
    br_cfg = {**part_config(br), **cfg}
    write_netcdf(br, smk.output.br, config={"hereditary": br_cfg})
    # the other reading of dashpot: the settings it ran with are those but that key
    alt_cfg = {k: v for k, v in br_cfg.items() if k != "dashpot"}
    write_netcdf(br_alt.assign_attrs(variant=ALT_VARIANT), smk.output.br_alt,
                 config={"hereditary": alt_cfg})
    write_netcdf(one, smk.output.one,
                 config={"hereditary": {**part_config(one), "tolerance": cfg["tolerance"]}})
    write_csv(rows, smk.output.rows)
    log.info("wrote %s, %s, %s, %s", smk.output.br, smk.output.br_alt, smk.output.one,
             smk.output.rows)
