"""Benchmarks of issue 22 (real materials in): speed of a restitution from a 25-mode Prony
series at <= 1e-6 in K and t_i, and of ``viscoimpact impact --material master.csv`` for 10
speeds in a fresh process, with the costs of its import and of its Prony fit.

``python -m viscoimpact.bench.material [OUT.json]`` (or ``snakemake bench_material``) prints
the numbers and writes them as JSON.  Times are CPU seconds of one thread per impact (best of
``repeats``; the fast solver is serial numba) and wall seconds of the fresh processes (best of
``repeats``), all measured in the same run.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from functools import partial
from pathlib import Path

from .timing import best_of as _best

#: the impacts timed: steel balls (diameter m) at speeds (m/s), as the issue's measurement
SCENES = tuple((d, u) for d in (0.002, 0.01, 0.05) for u in (0.1, 1.0))
#: tolerances of the fast solver tried, loosest first: the first within 1e-6 is timed
RTOLS = (1e-5, 1e-6, 1e-7, 1e-8)
#: accuracy target in K and t_i
TARGET = 1e-6

_FRESH = r"""
import sys, time
t0 = time.perf_counter()
import viscoimpact
from viscoimpact import material_files as mf
t1 = time.perf_counter()
mat = mf.read_material(sys.argv[1], nu=0.5)
t2 = time.perf_counter()
rows = mf.impacts_of(mat, 0.0040841, 0.005, [0.1 * 10 ** (k / 9) for k in range(10)], 0.5)
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2, len(mat.law.G))
"""

#: the floor of any fresh process that solves: Python with the libraries the solver needs
_FLOOR = "import numpy, scipy.integrate, scipy.optimize, numba"


def prony_25():
    """A 25-mode series: the synthetic BR law of Eq. (10) (material_files.SYNTHETIC_LAW) at one
    mode per decade over 1e-14-1e10 s (pyvisco's layout for its example), faster modes lumped
    into one."""
    from ..material_files import SYNTHETIC_LAW

    return SYNTHETIC_LAW.prony(1e-14, 1e10, per_decade=1)


def prony_speed(repeats: int = 5) -> dict:
    """CPU time per impact of solve_hereditary_fast on :func:`prony_25` at the loosest of
    :data:`RTOLS` within :data:`TARGET` of the Radau reference (solve_hereditary_reference at rtol
    1e-11, another method) over :data:`SCENES`; and of :func:`viscoimpact.restitution` (the
    ladder at tol 1e-2) on the same impacts."""
    from ..hereditary import solve_hereditary_reference
    from ..hereditary_fast import solve_hereditary_fast
    from ..ladder import restitution
    from ..scales import sphere_mass

    p = prony_25()
    ref = []
    for d, u in SCENES:
        M = float(sphere_mass(d / 2, 7800.0))
        ref.append((M, solve_hereditary_reference(p, M, d / 2, u, 0.5, rtol=1e-11,
                                                  n_steps=200)))
    for d, u in SCENES[:1]:  # compile outside the timing
        solve_hereditary_fast(p, ref[0][0], d / 2, u, 0.5, rtol=RTOLS[0])
    out = {"modes": int(p.G.size), "rtols": {}}
    for rtol in RTOLS:
        err, cpu = 0.0, 0.0
        for (d, u), (M, r) in zip(SCENES, ref, strict=True):
            h, best = _best(partial(solve_hereditary_fast, p, M, d / 2, u, 0.5, rtol=rtol),
                            repeats)
            cpu += best
            err = max(err, abs(h.K / r.K - 1), abs(h.t_i / r.t_i - 1))
        out["rtols"][f"{rtol:g}"] = {"max_rel_error": err, "cpu_s_per_impact": cpu / len(SCENES)}
    # the ladder as served (restitution, tol 1e-2): (7)'s self-consistent t_i, then a rung
    cpu, levels = 0.0, []
    for (d, u), (M, _r) in zip(SCENES, ref, strict=True):
        served, best = _best(partial(restitution, p, M, d / 2, u, 0.5), repeats)
        cpu += best
        levels.append(served.level)
    out["restitution_cpu_s_per_impact"] = cpu / len(SCENES)
    out["restitution_levels"] = levels
    ok = [k for k, v in out["rtols"].items() if v["max_rel_error"] <= TARGET]
    out["served_rtol"] = ok[0] if ok else None
    out["cpu_s_per_impact"] = out["rtols"][ok[0]]["cpu_s_per_impact"] if ok else None
    return out


def fresh_process(master: Path, repeats: int = 3) -> dict:
    """Wall time of ``viscoimpact impact --material master --speed-range 0.1 1 --n 10`` in a
    fresh process (best of ``repeats``), and, in another fresh process, the split into import,
    read + Prony fit, and the 10 restitutions; ``floor_wall_s``: a fresh process that only
    imports numpy, scipy.integrate, scipy.optimize and numba (:data:`_FLOOR`)."""
    env = {**os.environ, "NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    cmd = [sys.executable, "-m", "viscoimpact", "impact", "--material", str(master),
           "--diameter", "0.01", "--mass", "0.0040841", "--speed-range", "0.1", "1",
           "--n", "10", "--poisson", "0.5", "--csv"]
    _, wall = _best(partial(subprocess.run, cmd, env=env, check=True, capture_output=True),
                    repeats, time.perf_counter)
    parts = []
    for _ in range(repeats):
        r = subprocess.run([sys.executable, "-c", _FRESH, str(master)], env=env, check=True,
                           capture_output=True, text=True)
        parts.append([float(x) for x in r.stdout.split()])
    best = min(parts, key=sum)
    _, floor = _best(partial(subprocess.run, [sys.executable, "-c", _FLOOR], env=env,
                             check=True), repeats, time.perf_counter)
    return {"file": str(master), "wall_s": wall, "import_s": best[0], "read_fit_s": best[1],
            "solve_10_s": best[2], "modes": int(best[3]), "floor_wall_s": floor}


def run(repeats: int = 5, masters=()) -> dict:
    """Both benchmarks: :func:`prony_speed` and :func:`fresh_process` on the shipped synthetic
    master curve and on each of ``masters``."""
    from .. import __version__
    from ..material_files import SYNTHETIC_MASTER
    from ..materials import shipped_data

    files = [shipped_data(SYNTHETIC_MASTER), *[Path(m) for m in masters if Path(m).is_file()]]
    return {"package_version": __version__, "target_rel_error": TARGET,
            "prony_25": prony_speed(repeats),
            "fresh_process": [fresh_process(f, max(1, repeats // 2)) for f in files]}


def main(argv=None) -> int:
    """Print :func:`run` (with pyvisco's example from ../shared when present) and write it to
    the JSON file given."""
    argv = sys.argv[1:] if argv is None else argv
    res = run(masters=["../shared/data/dma/freq_user_master.csv"])
    text = json.dumps(res, indent=2)
    print(text)
    if argv:
        Path(argv[0]).write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
