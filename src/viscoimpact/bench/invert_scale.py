"""How an inversion scales with the number of impacts: ``viscoimpact invert`` of 1e3, 1e4 and
1e5 valid impacts through approximation (7), wall time and peak memory (issue 25, "Scale").

Each size runs the command as a user does (``python -m viscoimpact invert FILE --poisson 0.5
--model approx7 --bootstrap 0 --out DIR``) in a fresh process, timed from outside, its peak
resident memory from the kernel's accounting of that one child (``os.wait4``).  The impacts
are the shipped BR example's rows (data/examples/br_synthetic.csv) repeated with 2 % (t_i)
and 3 % (K) lognormal scatter, written with 6 significant digits: valid rows of the same
physics at any size.  Targets: 1e5 impacts within :data:`TARGET_SECONDS` and
:data:`TARGET_MB`.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from .. import __version__

#: the sizes of the benchmark
SIZES = (1000, 10000, 100000)
#: targets at 1e5 impacts through approx7 (issue 25)
TARGET_SECONDS, TARGET_MB = 30.0, 500.0
#: lognormal scatter added to the repeated rows, and its seed
SCATTER = {"t_rel": 0.02, "K_rel": 0.03, "seed": 25}


def impacts_file(n: int, path: str | Path) -> Path:
    """``n`` impacts (the shipped BR example's rows repeated, with :data:`SCATTER`) as a CSV."""
    from ..materials import shipped_data

    lines = [ln for ln in shipped_data("examples/br_synthetic.csv").read_text().splitlines()
             if ln and not ln.startswith("#")]
    header = lines[0].split(",")
    base = np.array([[float(x) for x in ln.split(",")[:5]] for ln in lines[1:]])
    if header[:5] != ["ball_diameter_m", "ball_density_kg_m3", "speed_m_s", "contact_time_s",
                      "K"]:
        raise ValueError(f"unexpected columns in br_synthetic.csv: {header}")
    rng = np.random.default_rng(SCATTER["seed"])
    d = base[np.arange(n) % len(base)]
    d[:, 3] *= np.exp(SCATTER["t_rel"] * rng.standard_normal(n))
    d[:, 4] = np.minimum(d[:, 4] * np.exp(SCATTER["K_rel"] * rng.standard_normal(n)), 0.999)
    p = Path(path)
    with open(p, "w", encoding="utf-8") as fh:
        fh.write(",".join(header[:5]) + ",synthetic\n")
        fh.writelines(",".join(f"{v:.6g}" for v in r) + ",true\n" for r in d)
    return p


def run_invert(csv: str | Path, out: str | Path, model: str = "approx7") -> dict:
    """One ``viscoimpact invert`` in a fresh process: ``seconds`` (wall), ``peak_MB`` (its
    maximum resident set), ``returncode`` and the last line of its error stream."""
    cmd = [sys.executable, "-m", "viscoimpact", "invert", str(csv), "--poisson", "0.5",
           "--model", model, "--bootstrap", "0", "--out", str(out)]
    start = time.perf_counter()
    with tempfile.TemporaryFile() as err:
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(p.pid, 0)
        seconds = time.perf_counter() - start
        p.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        tail = err.read().decode("utf-8", "replace").strip().splitlines()
    return {"seconds": seconds, "peak_MB": usage.ru_maxrss / 1024.0,
            "returncode": p.returncode, "stderr_tail": tail[-1] if tail else ""}


def scale_dataset(sizes: Sequence[int] = SIZES, model: str = "approx7",
                  log=None) -> xr.Dataset:
    """Time and peak memory of :func:`run_invert` at each size, with the targets at 1e5."""
    sizes = [int(n) for n in sizes]
    rows = []
    with tempfile.TemporaryDirectory(prefix="viscoimpact-scale-") as tmp:
        for n in sizes:
            csv = impacts_file(n, Path(tmp) / f"impacts_{n}.csv")
            r = run_invert(csv, Path(tmp) / f"out_{n}", model)
            if r["returncode"] != 0:
                raise RuntimeError(f"viscoimpact invert of {n} impacts failed (exit "
                                   f"{r['returncode']}): {r['stderr_tail']}")
            if log is not None:
                log.info("%d impacts: %.1f s, %.0f MB", n, r["seconds"], r["peak_MB"])
            rows.append(r)
    sec = np.array([r["seconds"] for r in rows])
    mb = np.array([r["peak_MB"] for r in rows])
    at = {n: i for i, n in enumerate(sizes)}
    meets = ("yes" if 100000 in at and sec[at[100000]] <= TARGET_SECONDS
             and mb[at[100000]] <= TARGET_MB else "no" if 100000 in at else "not measured")
    return xr.Dataset(
        {"seconds": ("n_impacts", sec, {"long_name": "wall time of viscoimpact invert",
                                        "units": "s"}),
         "peak_memory": ("n_impacts", mb, {"long_name": "peak resident memory of the process",
                                           "units": "MiB"})},
        coords={"n_impacts": ("n_impacts", np.array(sizes),
                              {"long_name": "number of impacts in the file", "units": "1"})},
        attrs={"title": "viscoimpact invert against the number of impacts",
               "command": f"python -m viscoimpact invert FILE --poisson 0.5 --model {model} "
                          "--bootstrap 0 --out DIR",
               "data": "the rows of data/examples/br_synthetic.csv repeated with 2 % (t_i) "
                       "and 3 % (K) lognormal scatter (seed 25), 6 significant digits",
               "target_1e5": f"<= {TARGET_SECONDS:g} s and <= {TARGET_MB:g} MiB",
               "meets_target_1e5": meets, "package_version": __version__},
    )


def scale_text(ds: xr.Dataset) -> str:
    """The benchmark as a few lines of text."""
    out = [f"{ds.attrs['command']}"]
    for n, s, m in zip(ds["n_impacts"].values, ds["seconds"].values, ds["peak_memory"].values,
                       strict=True):
        out.append(f"{int(n):>7d} impacts: {s:7.1f} s  {m:6.0f} MiB")
    out.append(f"target at 1e5 impacts: {ds.attrs['target_1e5']}: "
               f"{ds.attrs['meets_target_1e5']}")
    return "\n".join(out) + "\n"
