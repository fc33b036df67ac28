"""Snakemake adapter for rule bench_peers: ours against heyoka and numbalsoda, timed in one
process.  The science is in viscoimpact.bench.peers."""

from viscoimpact.bench.peers import PEERS, compare_peers, format_table, peer_available
from viscoimpact.io import atomic_path, script_log, write_netcdf

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    cfg = dict(smk.params.bench)
    p = cfg["peers"]
    missing = sorted({PEERS[k] for k in PEERS if not peer_available(k)})
    if missing:
        log.info("skipped: the peers of %s (not installed; `make bench` installs the [bench] "
                 "extra)", ", ".join(missing))
    ds = compare_peers(n=int(p["n"]), s_min=float(p["s_min"]), s_max=float(p["s_max"]),
                       rounds=int(p["rounds"]), seed=int(cfg["seed"]), n_ref=int(p["n_ref"]))
    ds.attrs["skipped_packages"] = ", ".join(missing) or "none"
    table = format_table(ds)
    if missing:
        table += f"\nskipped (not installed): {', '.join(missing)}"
    log.info("%s", table)
    write_netcdf(ds, smk.output.nc, config={"bench": cfg})
    with atomic_path(smk.output.txt, suffix=".txt") as tmp:
        tmp.write_text(table + "\n")
    log.info("wrote %s and %s", smk.output.nc, smk.output.txt)
