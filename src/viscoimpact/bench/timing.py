"""Timing of the project's solver: a warm batch, fresh processes, scipy DOP853 on the same
points."""

from __future__ import annotations

import time

import numpy as np

from .methods import paper_coefficients, solve_scipy


def best_of(f, repeats: int, clock=time.process_time):
    """The last result of ``repeats`` calls of ``f()`` and the shortest of them on ``clock``."""
    best = np.inf
    for _ in range(repeats):
        c = clock()
        out = f()
        best = min(best, clock() - c)
    return out, best


def batch_pairs(n: int, s_min: float, s_max: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` paper coefficient pairs (g1 + g2 = 1) with s log-uniform (i.i.d.) in the range."""
    rng = np.random.default_rng(seed)
    s = np.exp(rng.uniform(np.log(s_min), np.log(s_max), n))
    return paper_coefficients(s)


def time_batch(g1: np.ndarray, g2: np.ndarray, repeats: int = 5) -> tuple[float, float]:
    """Fastest of ``repeats`` warm calls of ``solve_impact`` on the whole batch: wall time and
    process CPU time (all threads), in seconds."""
    from ..model import solve_impact

    solve_impact(g1[:8], g2[:8])
    best = cpu = np.inf
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        solve_impact(g1, g2)
        best = min(best, time.perf_counter() - t0)
        cpu = min(cpu, time.process_time() - c0)
    return best, cpu


#: what the fresh process runs: import the package, draw the points, solve them
FRESH_CODE = """\
import json, sys, time
t0 = time.perf_counter()
import numpy as np
from viscoimpact import solve_impact
t1 = time.perf_counter()
rng = np.random.default_rng({seed})
s = np.exp(rng.uniform(np.log({s_min!r}), np.log({s_max!r}), {n}))
r = solve_impact(np.ones({n}), s)
t2 = time.perf_counter()
assert np.all(np.isfinite(r.K))
from viscoimpact.model import native
print(json.dumps({{"import": t1 - t0, "solve": t2 - t1, "numba": "numba" in sys.modules,
                  "kernel": native.status()["kernel"]}}))
"""


def time_fresh_process(n: int, s_min: float, s_max: float, seed: int, runs: int = 3) -> list:
    """Wall time of ``runs`` fresh Python processes that import viscoimpact and solve ``n``
    points (interpreter start, imports, loading the native kernel or numba's cache, solving);
    a list of dicts with ``wall``, ``cpu``, the child's own ``import`` and ``solve`` times,
    the ``kernel`` that served and whether it imported ``numba``."""
    import json
    import resource
    import subprocess
    import sys

    code = FRESH_CODE.format(n=n, s_min=float(s_min), s_max=float(s_max), seed=seed)
    out = []
    for _ in range(runs):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True, timeout=600)
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        out.append({"wall": wall, "cpu": cpu, **json.loads(p.stdout.strip().splitlines()[-1])})
    return out


def time_dop853(g1: np.ndarray, g2: np.ndarray, rtol: float, limits: dict) -> tuple[float,
                                                                                    float]:
    """Wall and CPU time per solve of scipy's DOP853 with events on the points (one pass)."""
    t0, c0 = time.perf_counter(), time.process_time()
    solve_scipy("DOP853", g1, g2, rtol, **{k: v for k, v in limits.items() if k != "max_steps"})
    return (time.perf_counter() - t0) / g1.size, (time.process_time() - c0) / g1.size
