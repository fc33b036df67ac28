"""The solver against other high-accuracy integrators, each written as an expert would use it.

Every peer solves the same problem as :func:`viscoimpact.model.solve_impact`, Eqs. (8)-(9) in
the regularised variables ``p = sqrt(y)``, ``dtau = 2 p dsigma`` (model's docstring), where
both stages are polynomial and regular at both ends::

    stage 1:  p' = u,            u' = -2 g1 p^4 - 3 g2 p^2 u,   tau' = 2 p,   until u = 0
    stage 2:  p' = -u - g2 p^3,  u' = 2 g1 p^4,                 tau' = 2 p,   until p = 0

* ``heyoka`` -- heyoka's scalar ``taylor_adaptive``: one integrator per stage, built once with
  g1, g2 as runtime parameters and the stage end as a terminal event, reused for every point
  (state, parameters and time reset).  heyoka's Taylor rule for ``pow`` divides by the base,
  so ``p^4`` is written ``(p*p)*(p*p)`` (NaN at p = 0 otherwise).
* ``heyoka_batch`` -- ``taylor_adaptive_batch`` with ``lanes`` SIMD lanes: points sorted by s
  and taken ``lanes`` at a time (similar points take similar steps).  A terminal event in one
  lane would stop the whole batch, so the event's callback records the lane's state at its
  event and lets the batch go on until the last lane's event: one propagation per stage.
* ``lsoda``, ``dop853`` -- numbalsoda's LSODA and DOP853 (a Fortran port of Hairer's code),
  called from a numba loop with numba ``cfunc`` right-hand sides.  numbalsoda's LSODA has no
  events and its DOP853 event search stops at 1e-8 in time, so each stage ends by shooting:
  the stage is marched in legs of growing sigma length (one call each) until the event
  variable changes sign, then the end is found by regula falsi (Illinois) on the length of a
  fresh integration from the last state before the change.  (Switching the independent
  variable to u near the end of stage 1 is no better: at large s, tau(u) has a logarithmic
  boundary layer at u ~ g1 p^2 / g2.)  atol = rtol * 1e-12: relative control of u ~ 1e-10.

:func:`compare_peers` times ours and every available peer interleaved in rotated rounds on one
thread (the minimum per method), with errors against the independent 30-digit reference
(:func:`viscoimpact.reference.reference_impact`) on a subset of the points.  The packages are
optional (``pip install heyoka numbalsoda``); they are imported on first use only.
"""

from __future__ import annotations

import importlib.util
import math
import os
import time

import numpy as np

from ..checks import bounded

#: the peers and the package each needs
PEERS = {"heyoka": "heyoka", "heyoka_batch": "heyoka", "lsoda": "numbalsoda",
         "dop853": "numbalsoda"}
#: tightest tolerance of each peer: heyoka's double epsilon; LSODA refuses rtol below ~4.4e-14
#: ("too much accuracy requested"); DOP853 runs at 1e-16 (its error estimate is then at the
#: rounding level, tests/test_bench_peers.py)
TIGHTEST = {"heyoka": 2.220446049250313e-16, "heyoka_batch": 2.220446049250313e-16,
            "lsoda": 5e-14, "dop853": 1e-16}

#: the peers as the work-precision chart names them (bench.methods.METHODS), and each one's
#: solver here
PEER_METHODS = {"heyoka": "heyoka", "heyoka_batch": "heyoka_batch",
                "numbalsoda_lsoda": "lsoda", "numbalsoda_dop853": "dop853"}

_OK, _FAILED = 0, 1


def peer_available(name: str) -> bool:
    """Whether peer ``name`` (a key of PEERS, or a package name) can run here."""
    pkg = PEERS.get(name, name)
    return importlib.util.find_spec(pkg) is not None


def _arrays(g1, g2) -> tuple[np.ndarray, np.ndarray, tuple]:
    """``g1`` (finite, > 0) and ``g2`` (finite, >= 0) broadcast and flattened, and their
    broadcast shape (:func:`viscoimpact.checks.bounded`: the message names the argument)."""
    b1, b2 = np.broadcast_arrays(bounded("g1", g1, 0.0, low_open=True), bounded("g2", g2, 0.0))
    return np.ascontiguousarray(b1).ravel(), np.ascontiguousarray(b2).ravel(), b1.shape


def _outputs(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """K, tau_i and the status of ``n`` points, to be filled."""
    return np.empty(n), np.empty(n), np.zeros(n, dtype=np.int64)


def _result(K, tau_i, status, shape) -> dict:
    return {"K": K.reshape(shape), "tau_i": tau_i.reshape(shape),
            "status": status.reshape(shape)}


# --- heyoka -----------------------------------------------------------------------------------

_HEYOKA: dict = {}  # (kind, tol, lanes) -> (stage-1 integrator, stage-2 integrator)
#: seconds spent building (JIT-compiling) each heyoka integrator pair
COMPILE_SECONDS: dict = {}


def _heyoka_systems():
    import heyoka as hy

    p, u, tau = hy.make_vars("p", "u", "tau")
    g1, g2 = hy.par[0], hy.par[1]
    p2 = p * p
    p4 = p2 * p2  # not p**4: heyoka's pow rule divides by the base, NaN at p = 0
    sys1 = [(p, u), (u, -2.0 * g1 * p4 - 3.0 * g2 * p2 * u), (tau, 2.0 * p)]
    sys2 = [(p, -u - g2 * p2 * p), (u, 2.0 * g1 * p4), (tau, 2.0 * p)]
    return hy, (p, u), sys1, sys2


def _heyoka_integrators(kind: str, tol: float, lanes: int = 1):
    key = (kind, float(tol), lanes)
    if key not in _HEYOKA:
        hy, (p, u), sys1, sys2 = _heyoka_systems()
        neg = hy.event_direction.negative
        t0 = time.perf_counter()
        if kind == "scalar":
            ta1 = hy.taylor_adaptive(sys1, [0.0, 1.0, 0.0], pars=[1.0, 0.0], tol=tol,
                                     t_events=[hy.t_event(u, direction=neg)])
            ta2 = hy.taylor_adaptive(sys2, [1.0, 0.0, 0.0], pars=[1.0, 0.0], tol=tol,
                                     t_events=[hy.t_event(p, direction=neg)])
        else:
            st = np.zeros((3, lanes))
            st[1] = 1.0
            pars = np.ones((2, lanes))
            ev1 = hy.t_event_batch(u, direction=neg, callback=_Catch(lanes))
            ta1 = hy.taylor_adaptive_batch(sys1, st, pars=pars, tol=tol, t_events=[ev1])
            st = np.zeros((3, lanes))
            st[0] = 1.0
            ev2 = hy.t_event_batch(p, direction=neg, callback=_Catch(lanes))
            ta2 = hy.taylor_adaptive_batch(sys2, st, pars=pars, tol=tol, t_events=[ev2])
        COMPILE_SECONDS[key] = time.perf_counter() - t0
        _HEYOKA[key] = (ta1, ta2)
    return _HEYOKA[key]


#: a time no stage reaches (the terminal event ends each propagation)
_T_END = 1e300


def solve_heyoka(g1, g2, rtol: float = TIGHTEST["heyoka"]) -> dict:
    """heyoka's scalar taylor_adaptive, one reused integrator per stage (module docstring)."""
    f1, f2, shape = _arrays(g1, g2)
    ta1, ta2 = _heyoka_integrators("scalar", rtol)
    K, tau_i, status = _outputs(f1.size)
    s1, s2 = ta1.state, ta2.state  # views into the integrators' state
    q1, q2 = ta1.pars, ta2.pars
    for i in range(f1.size):
        q1[0] = q2[0] = f1[i]
        q1[1] = q2[1] = f2[i]
        # the time is reset, so the cooldown of the last point's event must be too: otherwise
        # it can suppress this point's event, and the stage runs on to _T_END (seen at tol 1e-6
        # after s = 6.7e3, then s = 1e-4)
        ta1.time = 0.0
        ta1.reset_cooldowns()
        s1[0], s1[1], s1[2] = 0.0, 1.0, 0.0
        o1 = ta1.propagate_until(_T_END)[0]
        ta2.time = 0.0
        ta2.reset_cooldowns()
        s2[0], s2[1], s2[2] = s1[0], 0.0, 0.0
        o2 = ta2.propagate_until(_T_END)[0]
        # a terminal event i ends a propagation with outcome -(i + 1)
        status[i] = _OK if (int(o1.value) == -1 and int(o2.value) == -1) else _FAILED
        K[i] = s2[1] * s2[1]
        tau_i[i] = s1[2] + s2[2]
    return _result(K, tau_i, status, shape)


class _Catch:
    """Terminal-event callback of a batch stage: records each lane's state at its event and
    lets the batch go on (True) until the last lane's event, then stops it (False)."""

    def __init__(self, lanes: int):
        self.out = np.zeros((3, lanes))
        self.done = np.zeros(lanes, dtype=bool)

    def __call__(self, ta, d_sgn, j: int) -> bool:
        if not self.done[j]:
            self.out[:, j] = ta.state[:, j]
            self.done[j] = True
        return not self.done.all()


def _heyoka_stage(ta, lanes: int, state0: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Run one batch stage from ``state0`` (3 x lanes) until every lane's event fired (one
    propagation: lanes past their event run on until the last one's); each lane's state at
    its event goes into ``out``; returns per-lane success."""
    catch = ta.t_events[0].callback  # the integrator's own copy
    catch.done[:] = False
    ta.set_time(np.zeros(lanes))
    ta.reset_cooldowns()  # as in solve_heyoka: the last batch's cooldowns would carry over
    ta.state[:] = state0
    ta.propagate_until(np.full(lanes, _T_END))
    out[:] = catch.out
    return catch.done.copy()


def solve_heyoka_batch(g1, g2, rtol: float = TIGHTEST["heyoka_batch"], lanes: int = 8) -> dict:
    """heyoka's taylor_adaptive_batch with ``lanes`` lanes over points sorted by s."""
    f1, f2, shape = _arrays(g1, g2)
    ta1, ta2 = _heyoka_integrators("batch", rtol, lanes)
    m = f1.size
    order = np.argsort(f2 / f1**0.6, kind="stable")
    K, tau_i, status = _outputs(m)
    st1 = np.zeros((3, lanes))
    st2 = np.zeros((3, lanes))
    e1 = np.empty((3, lanes))
    e2 = np.empty((3, lanes))
    for a in range(0, m, lanes):
        idx = order[a:a + lanes]
        full = np.resize(idx, lanes)  # the last group repeats its points
        for q in (ta1.pars, ta2.pars):
            q[0] = f1[full]
            q[1] = f2[full]
        st1[:] = 0.0
        st1[1] = 1.0
        ok1 = _heyoka_stage(ta1, lanes, st1, e1)
        st2[:] = 0.0
        st2[0] = e1[0]
        ok2 = _heyoka_stage(ta2, lanes, st2, e2)
        k = idx.size
        K[idx] = e2[1, :k] ** 2
        tau_i[idx] = e1[2, :k] + e2[2, :k]
        status[idx] = np.where(ok1[:k] & ok2[:k], _OK, _FAILED)
    return _result(K, tau_i, status, shape)


# --- numbalsoda -------------------------------------------------------------------------------

_NUMBALSODA: dict = {}


def _shooting_driver(integrate, f1, f2):
    """The numba loop over the points of one numbalsoda integrator ``integrate`` (lsoda or
    dop853 with the call of :func:`_numbalsoda_kernels`) on the stage right-hand sides at the
    cfunc addresses ``f1``, ``f2``: each stage ended by shooting (module docstring)."""
    from numba import njit

    @njit(error_model="numpy")
    def leg(f, y0, x, d, rtol, atol):
        sol, ok = integrate(f, y0, np.array([0.0, x]), d, rtol, atol)
        return sol[1].copy(), ok

    @njit(error_model="numpy")
    def stage(f, y0, e, H, d, rtol, atol):
        """March from y0 in legs of growing length until component e changes sign, then
        find the end by regula falsi (Illinois) on the length of the last leg, each trial
        a fresh integration from the last state before the sign change."""
        y = y0.copy()
        dt = 0.25 * H
        y1 = y
        ok = True
        for _ in range(400):
            y1, ok = leg(f, y, dt, d, rtol, atol)
            if not ok or y1[e] <= 0.0:
                break
            y = y1
            dt *= 1.5
        if not ok or y1[e] > 0.0:
            return y1, False
        lo, hi = 0.0, dt
        flo, fhi = y[e], y1[e]
        best = y1
        side = 0
        for _ in range(60):
            x = (lo * fhi - hi * flo) / (fhi - flo)
            if not lo < x < hi:
                x = 0.5 * (lo + hi)
            yx, ok = leg(f, y, x, d, rtol, atol)
            if not ok:
                return yx, False
            best = yx
            fx = yx[e]
            if fx == 0.0 or hi - lo <= 4e-16 * hi:
                break
            if fx > 0.0:
                lo, flo = x, fx
                if side == 1:
                    fhi *= 0.5
                side = 1
            else:
                hi, fhi = x, fx
                if side == -1:
                    flo *= 0.5
                side = -1
            if abs(fx) <= 1e-16 * abs(y[e]):
                break
        return best, True

    @njit(error_model="numpy")
    def run(g1, g2, rtol, atol, K, tau_i, status):
        d = np.zeros(2)
        for i in range(g1.size):
            a, b = g1[i], g2[i]
            d[0] = a
            d[1] = b
            h1 = a**-0.2 if b == 0.0 else min(a**-0.2, b ** (-1.0 / 3.0))
            ym, ok1 = stage(f1, np.array([0.0, 1.0, 0.0]), 1, h1, d, rtol, atol)
            pm = ym[0]
            h2 = 1.0 / math.sqrt(a * pm * pm * pm)
            if b > 0.0:
                h2 = min(h2, 1.0 / (b * pm * pm))
            ye, ok2 = stage(f2, np.array([pm, 0.0, 0.0]), 0, h2, d, rtol, atol)
            K[i] = ye[1] * ye[1]
            tau_i[i] = ym[2] + ye[2]
            status[i] = 0 if (ok1 and ok2) else 1

    return run


def _numbalsoda_kernels():
    """Right-hand sides of the two stages (cfuncs) and the numba driver loops, built once."""
    if _NUMBALSODA:
        return _NUMBALSODA
    from numba import cfunc, njit
    from numbalsoda import dop853, lsoda, lsoda_sig

    @cfunc(lsoda_sig)
    def rhs1(s, y, dy, d):  # stage 1 in sigma, y = (p, u, tau), d = (g1, g2)
        p = y[0]
        p2 = p * p
        dy[0] = y[1]
        dy[1] = -2.0 * d[0] * p2 * p2 - 3.0 * d[1] * p2 * y[1]
        dy[2] = 2.0 * p

    @cfunc(lsoda_sig)
    def rhs2(s, y, dy, d):  # stage 2 in sigma
        p = y[0]
        p2 = p * p
        dy[0] = -y[1] - d[1] * p2 * p
        dy[1] = 2.0 * d[0] * p2 * p2
        dy[2] = 2.0 * p

    f1, f2 = rhs1.address, rhs2.address

    @njit
    def _lsoda(f, y0, t, d, rtol, atol):
        return lsoda(f, y0, t, data=d, rtol=rtol, atol=atol, mxstep=100000)

    @njit
    def _dop853(f, y0, t, d, rtol, atol):
        return dop853(f, y0, t, data=d, rtol=rtol, atol=atol, mxstep=100000)

    _NUMBALSODA["lsoda"] = _shooting_driver(_lsoda, f1, f2)
    _NUMBALSODA["dop853"] = _shooting_driver(_dop853, f1, f2)
    return _NUMBALSODA


def _solve_numbalsoda(name: str, g1, g2, rtol: float, atol: float | None) -> dict:
    f1, f2, shape = _arrays(g1, g2)
    run = _numbalsoda_kernels()[name]
    K, tau_i, status = _outputs(f1.size)
    key = ("numbalsoda", name)
    if key not in COMPILE_SECONDS:
        t0 = time.perf_counter()
        run(f1[:1], f2[:1], float(rtol), float(rtol) * 1e-12, K[:1], tau_i[:1], status[:1])
        COMPILE_SECONDS[key] = time.perf_counter() - t0
    run(f1, f2, float(rtol), float(rtol * 1e-12 if atol is None else atol), K, tau_i, status)
    return _result(K, tau_i, status, shape)


def solve_lsoda(g1, g2, rtol: float = TIGHTEST["lsoda"], atol: float | None = None) -> dict:
    """numbalsoda's LSODA, stages ended by shooting (module docstring; atol: rtol * 1e-12)."""
    return _solve_numbalsoda("lsoda", g1, g2, rtol, atol)


def solve_dop853(g1, g2, rtol: float = TIGHTEST["dop853"], atol: float | None = None) -> dict:
    """numbalsoda's DOP853, stages ended by shooting (module docstring; atol: rtol * 1e-12)."""
    return _solve_numbalsoda("dop853", g1, g2, rtol, atol)


def solve_ours(g1, g2, rtol: float | None = None) -> dict:
    """viscoimpact.model.solve_impact, in the peers' output format."""
    from ..model import DEFAULT_RTOL, solve_impact

    r = solve_impact(g1, g2, rtol=DEFAULT_RTOL if rtol is None else rtol)
    return {"K": r.K, "tau_i": r.tau_i, "status": np.zeros(np.shape(r.K), dtype=np.int64)}


# --- the comparison ---------------------------------------------------------------------------


def _max_rel_err(x: np.ndarray, ref: list) -> float:
    from mpmath import mpf

    return max(float(abs(mpf(float(v)) / r - 1)) for v, r in zip(x, ref, strict=True))


def _peer_methods(g1, g2, ours_rtol, lanes, peers) -> dict:
    """The rows of the comparison: name -> (call on the points, rtol, key of its build time in
    COMPILE_SECONDS or None); the peers that are installed, at their tightest tolerance."""
    from ..model import DEFAULT_RTOL

    methods = {}
    for r in ours_rtol:
        rt = DEFAULT_RTOL if r is None else r
        methods[f"ours rtol={rt:g}"] = (lambda rt=rt: solve_ours(g1, g2, rt), rt, None)
    for name in (list(PEERS) if peers is None else list(peers)):
        if not peer_available(name):
            continue
        tol = TIGHTEST[name]
        if name == "heyoka":
            methods["heyoka scalar"] = (lambda tol=tol: solve_heyoka(g1, g2, tol), tol,
                                        ("scalar", tol, 1))
        elif name == "heyoka_batch":
            for b in lanes:
                methods[f"heyoka batch {b}"] = (
                    lambda tol=tol, b=b: solve_heyoka_batch(g1, g2, tol, b), tol,
                    ("batch", tol, int(b)))
        elif name == "lsoda":
            methods["numbalsoda LSODA"] = (lambda tol=tol: solve_lsoda(g1, g2, tol), tol,
                                           ("numbalsoda", "lsoda"))
        elif name == "dop853":
            methods["numbalsoda DOP853"] = (lambda tol=tol: solve_dop853(g1, g2, tol), tol,
                                            ("numbalsoda", "dop853"))
    return methods


def _time_rotated(methods: dict, rounds: int) -> tuple[dict, dict, dict]:
    """On one numba thread: each row's first call (compiling, building integrators), then
    ``rounds`` rotated rounds; the first results, first-call and best times by row."""
    import numba

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        t_first = {}
        results = {}
        for name, (f, *_) in methods.items():  # first call: compiles, builds integrators
            t0 = time.perf_counter()
            results[name] = f()
            t_first[name] = time.perf_counter() - t0
        names = list(methods)
        best = dict.fromkeys(names, math.inf)
        for r in range(rounds):
            for name in names[r % len(names):] + names[: r % len(names)]:
                t0 = time.perf_counter()
                methods[name][0]()
                best[name] = min(best[name], time.perf_counter() - t0)
    finally:
        numba.set_num_threads(threads)
    return results, t_first, best


def compare_peers(n: int = 2000, s_min: float = 1e-6, s_max: float = 1e6, rounds: int = 11,
                  seed: int = 20240613, n_ref: int = 64, ours_rtol=(None, 2e-16),
                  lanes=(4, 8), peers=None):
    """Time ours and each available peer interleaved (rotated rounds, the minimum), one thread.

    ``n`` points with g1 = 1 and s = g2 log-uniform in [s_min, s_max]; errors are the maximum
    relative errors in K and tau_i against the 30-digit reference on ``n_ref`` of them; peers
    run at their tightest tolerance (TIGHTEST).  Returns an xarray.Dataset over ``solver``:
    ``us_per_solve``, ``err_K``, ``err_tau_i``, ``failed``, ``ratio`` (ours / method, ours
    being our fastest row with both errors <= 1e-14), ``compile_s``; attrs carry the load
    average before and after.
    """
    import xarray as xr
    from mpmath import mp

    from ..reference import reference_impact
    from .points import log_uniform_s

    load0 = os.getloadavg()
    s = log_uniform_s(n, s_min, s_max, seed)
    g1 = np.ones(n)
    g2 = s.copy()
    methods = _peer_methods(g1, g2, ours_rtol, lanes, peers)
    results, t_first, best = _time_rotated(methods, rounds)
    names = list(methods)
    sub = np.unique(np.linspace(0, n - 1, min(n_ref, n)).round().astype(int))
    with mp.workdps(30):
        refs = [reference_impact(1.0, float(g2[i])) for i in sub]
        rK = [r["K"] for r in refs]
        rT = [r["tau_i"] for r in refs]
        eK = {m: _max_rel_err(results[m]["K"][sub], rK) for m in names}
        eT = {m: _max_rel_err(results[m]["tau_i"][sub], rT) for m in names}
    us = {m: best[m] / n * 1e6 for m in names}
    ours = [m for m in names if m.startswith("ours") and max(eK[m], eT[m]) <= 1e-14]
    ours = min(ours, key=us.get) if ours else names[0]
    # build time of each row's integrators; ours: its first call
    compile_s = {m: t_first[m] if key is None else COMPILE_SECONDS.get(key, np.nan)
                 for m, (_, _, key) in methods.items()}
    return xr.Dataset(
        {
            "us_per_solve": ("solver", [us[m] for m in names]),
            "err_K": ("solver", [eK[m] for m in names]),
            "err_tau_i": ("solver", [eT[m] for m in names]),
            "failed": ("solver", [int(np.sum(results[m]["status"] != 0)) for m in names]),
            "ratio": ("solver", [us[ours] / us[m] for m in names]),
            "compile_s": ("solver", [compile_s[m] for m in names]),
            "rtol": ("solver", [float(methods[m][1]) for m in names]),
        },
        coords={"solver": names},
        attrs={
            "n": n, "s_min": s_min, "s_max": s_max, "rounds": rounds, "seed": seed,
            "n_ref": int(sub.size), "ours": ours, "threads": 1,
            "loadavg_before": " ".join(f"{x:.2f}" for x in load0),
            "loadavg_after": " ".join(f"{x:.2f}" for x in os.getloadavg()),
            "versions": _versions(),
        },
    )


def _versions() -> str:
    from importlib.metadata import PackageNotFoundError, version

    out = []
    for pkg in ("numba", "llvmlite", "numpy", "heyoka", "numbalsoda"):
        try:
            out.append(f"{pkg} {version(pkg)}")
        except PackageNotFoundError:
            pass
    return ", ".join(out)


def format_table(ds) -> str:
    """The comparison as a plain-text table."""
    lines = [f"{ds.attrs['n']} points, g1 = 1, s log-uniform in [{ds.attrs['s_min']:g}, "
             f"{ds.attrs['s_max']:g}], one thread, min over {ds.attrs['rounds']} rotated rounds; "
             f"errors vs the 30-digit reference on {ds.attrs['n_ref']} points",
             f"load average before {ds.attrs['loadavg_before']}, after "
             f"{ds.attrs['loadavg_after']}; {ds.attrs['versions']}",
             f"{'method':24s} {'rtol':>8s} {'us/solve':>9s} {'max err K':>10s} "
             f"{'max err tau_i':>13s} {'failed':>6s} {'ours/it':>8s} {'compile s':>9s}"]
    for i, m in enumerate(ds.solver.values):
        row = ds.isel(solver=i)
        lines.append(f"{m:24s} {float(row.rtol):8.1e} {float(row.us_per_solve):9.2f} "
                     f"{float(row.err_K):10.1e} {float(row.err_tau_i):13.1e} "
                     f"{int(row.failed):6d} {float(row.ratio):8.3f} "
                     f"{float(row.compile_s):9.2f}")
    lines.append(f"ours/it: time of '{ds.attrs['ours']}' (our fastest row with errors <= 1e-14) "
                 "over the row's")
    return "\n".join(lines)


def main() -> None:
    """Print the comparison table (python -m viscoimpact.bench.peers)."""
    print(format_table(compare_peers()))


if __name__ == "__main__":
    main()
