"""Snakemake adapter for rule bench_work_precision: every method at every setting on the
work-precision batch, then the speed measurements of solve_impact, all in this one process."""

import numba

from viscoimpact.bench.methods import PEER_METHODS, peer_method_available
from viscoimpact.bench.reference_set import reference_subset
from viscoimpact.bench.summary import attach_speed, speed_measurements
from viscoimpact.bench.work_precision import work_precision
from viscoimpact.io import read_netcdf, script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.bench)
    numba.set_num_threads(max(1, min(int(smk.threads), numba.config.NUMBA_NUM_THREADS)))
    log.info("numba threads: %d", numba.get_num_threads())
    ref = reference_subset(read_netcdf(smk.input.ref), "work_precision")
    wp = cfg["work_precision"]
    limits = dict(cfg["limits"])
    methods = ["rk2", "rk45", "dop853", "radau", "lsoda", "taylor", "interpolant", "eq11",
               "eq12"]
    # the peers configured and installed; the others are named, in the log and the dataset
    wanted = [m for m in PEER_METHODS if m in wp["peers"]]
    skipped = [m for m in wanted if not peer_method_available(m)]
    methods += [m for m in wanted if m not in skipped]
    if skipped:
        log.warning("peers skipped (package not installed; `pip install .[bench]`): %s",
                    ", ".join(skipped))
    ds = work_precision(
        ref, wp["settings"], methods, limits, repeats=wp["repeats"],
        repeat_below=wp["repeat_below"], vector_n=wp["vector_n"],
        tolerance_factor=cfg["tolerance_factor"], log=log,
    )
    sp = cfg["speed"]
    speed = speed_measurements(
        ds, n=sp["batch_n"], s_min=sp["s_min"], s_max=sp["s_max"], seed=cfg["seed"],
        dop853_n=sp["dop853_n"], fresh_n=sp["fresh_n"], fresh_runs=sp["fresh_runs"],
        repeats=sp["repeats"], limits=limits, log=log,
    )
    log.info("speed: %s", speed)
    ds = attach_speed(ds, speed)
    ds.attrs["skipped_peers"] = ", ".join(skipped) if skipped else "none"
    write_netcdf(ds, smk.output[0], config={"bench": cfg})
    log.info("wrote %s", smk.output[0])
