"""Snakemake adapter for rule material_compute: a master curve read and fitted
(viscoimpact.material_files), steel balls on it by every model
(viscoimpact.replication.material.material_dataset).  A bad file raises before any solve."""

import time

import numpy as np

from viscoimpact.io import script_log, write_netcdf
from viscoimpact.material_files import read_material
from viscoimpact.replication.material import material_dataset

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg, mcfg = dict(smk.params.material), dict(smk.params.materials)
    t0 = time.perf_counter()
    nu = float(cfg["poisson_ratio"])
    mat = read_material(smk.input.curve, nu=nu)
    log.info("read %s: %s", smk.input.curve, "; ".join(mat.notes))
    speeds = np.geomspace(float(cfg["speed_min"]), float(cfg["speed_max"]), int(cfg["n_speeds"]))
    ds = material_dataset(mat, 1e-3 * np.asarray(cfg["diameters_mm"], float), speeds,
                          float(mcfg["density_steel"]), nu, tol=float(cfg["tolerance"]),
                          calibration=bool(cfg["calibration"]), log=log)
    ds.attrs["material_file"] = str(cfg["file"])  # as configured, not this machine's path
    log.info("done in %.1f s", time.perf_counter() - t0)
    write_netcdf(ds, smk.output.nc, config={"material": cfg, "materials": mcfg})
    log.info("wrote %s", smk.output.nc)
