"""Snakemake adapter for rule fig4_compute: butyl-rubber G_i, eta_i, H from beta(t_i) (Eq. 10),
NR estimates (Eq. 11), and the curves of Fig. 4.  Science: viscoimpact.fig4."""

import numpy as np

from viscoimpact.io import script_log, write_netcdf
from viscoimpact.materials import load_materials
from viscoimpact.replication.fig4 import br_spectrum_dataset, fig4_dataset

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg, mcfg = dict(smk.params.fig4), dict(smk.params.materials)
    log.info("fig4 settings: %s; materials: %s", cfg, mcfg)
    data = load_materials(smk.input.data)
    nu = float(mcfg["poisson_ratio_rubber"])
    t = np.geomspace(float(cfg["t_min"]), float(cfg["t_max"]), int(cfg["n_t"]))
    br = br_spectrum_dataset(data, nu, t, float(mcfg["nr_duration_for_H"]))
    log.info("BR G/G_e at %s s: %s; eta_i: %s Pa s; H chord slope %.4f",
             br["t_check"].values, br["G_ratio_at"].values, br["eta_closed_at"].values,
             float(br["H_chord_slope"]))
    f4 = fig4_dataset(data, nu, float(mcfg["density_steel"]), t, float(cfg["tolerance"]),
                      validity_tolerance=float(smk.params.fig2["validity_tolerance"]))
    log.info("Eq. (11) within %g for beta <= %.6g: NR t_i >= %s s", float(f4["eq11_tolerance"]),
             float(f4["eq11_beta_max"]), f4["t_eq11_min"].values)
    log.info("BR curve t_i over the experiments' X range: %s s", f4["t_curve_at_X_range"].values)
    cfg_attr = {"fig4": cfg, "materials": mcfg, "fig2": dict(smk.params.fig2)}
    write_netcdf(br, smk.output.spectrum, config=cfg_attr)
    write_netcdf(f4, smk.output.impact, config=cfg_attr)
    log.info("wrote %s and %s", smk.output.spectrum, smk.output.impact)
