"""Work-precision: every method at every setting on the same points, timed, against the
reference."""

from __future__ import annotations

import os
import time
import warnings
from collections.abc import Callable, Sequence

import numpy as np

from ..paper import PAPER
from .methods import (
    ATOL_FACTOR,
    INACCURATE,
    OK,
    PEER_METHODS,
    SETTING_KIND,
    STATUS,
    WRONG_EVENT_REL,
    Progress,
    classify,
    nominal_tolerance,
    relative_error,
    run_method,
    solve_taylor,
    solve_vector,
    vector_method,
)


def _locates_events(method: str) -> bool:
    """Whether the method reports y_m (the peers stop at the events but do not report it)."""
    return SETTING_KIND[method] != "none" and method not in PEER_METHODS


def _compare(method: str, res: dict, ref, tolerance: float) -> dict:
    """Errors against the reference points ``ref`` and the :data:`STATUS` codes."""
    err_k = relative_error(res["K"], ref["K"].values)
    err_tau = relative_error(res["tau_i1"], ref["tau_i1"].values)
    err_ym = relative_error(res["y_m"], ref["y_m"].values) if _locates_events(method) \
        else None
    status = classify(res["raw"], err_k, err_tau, tolerance, err_ym)
    return {"err_K": err_k, "err_tau_i": err_tau, "status": status}


def _time_passes(run: Callable[[], dict], repeats: int, repeat_below: float):
    """Run ``run`` up to ``repeats`` times (only once more while a pass takes less than
    ``repeat_below`` seconds); return the last result and the fastest pass's wall time."""
    best = np.inf
    res = None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        res = run()
        dt = time.perf_counter() - t0
        best = min(best, dt)
        if dt >= repeat_below:
            break
    return res, best


def _levels(method: str, settings: dict[str, Sequence[float]]) -> list:
    """The settings of ``method``, ``[None]`` for one that takes none."""
    return list(settings[method]) if SETTING_KIND[method] != "none" else [None]


def _timed_level(m: str, st, g1, g2, limits: dict, repeats: int, repeat_below: float,
                 vector_n: int) -> tuple[dict, float]:
    """Method ``m`` at setting ``st`` on the points: its results and the wall time per solve
    (a vectorised method timed on the points tiled to at least ``vector_n``, in one call)."""
    if SETTING_KIND[m] == "none" or m == "taylor":
        reps = -(-vector_n // g1.size)
        t1, t2 = np.tile(g1, reps), np.tile(g2, reps)
        f = vector_method(m, st)
        _, best = _time_passes(lambda: f(t1, t2), repeats, 0.0)
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            r = solve_vector(m, g1, g2, st) if m != "taylor" else solve_taylor(g1, g2, st)
        return r, best / t1.size
    r, best = _time_passes(lambda: run_method(m, st, g1, g2, **limits), repeats, repeat_below)
    return r, best / g1.size


def work_precision(ref, settings: dict[str, Sequence[float]], methods: Sequence[str],
                   limits: dict, repeats: int = 3, repeat_below: float = 1.0,
                   vector_n: int = 10_000, tolerance_factor: float = 100.0, log=None):
    """Every method at every setting on the reference points ``ref``, in this one process.

    Per-point methods are timed over the whole batch (fastest of up to ``repeats`` passes);
    vectorised ones (taylor, interpolant, asymptotes) on the batch tiled to at least
    ``vector_n`` points in one call, as they would be used.  Returns a Dataset over
    (method, level, point) and the per-(method, level) statistics: time per solve, max and
    median relative error in K and tau_i(1, s) over the points that returned finite values,
    and the number of failures (any status but ok and inaccurate).
    """
    g1 = ref["g1"].values
    g2 = ref["g2"].values
    n = g1.size
    levels = max(len(_levels(m, settings)) for m in methods)
    shape3 = (len(methods), levels, n)
    per = {k: np.full(shape3, np.nan) for k in ("K", "tau_i1", "err_K", "err_tau_i")}
    per["status"] = np.full(shape3, -1, dtype=np.int8)
    per["negative"] = np.full(shape3, -1, dtype=np.int64)
    setting = np.full((len(methods), levels), np.nan)
    tps = np.full((len(methods), levels), np.nan)
    load_start = os.getloadavg()[0]
    # compile and warm up every method once, outside the timing; each peer at every setting
    # (heyoka compiles one integrator pair per tolerance)
    for m in methods:
        for st in (settings[m] if m in PEER_METHODS else _levels(m, settings)[:1]):
            run_method(m, st, g1[:1], g2[:1], **limits)
    prog = Progress(log, sum(len(_levels(m, settings)) for m in methods), "work-precision")
    for i, m in enumerate(methods):
        for j, st in enumerate(_levels(m, settings)):
            r, tps[i, j] = _timed_level(m, st, g1, g2, limits, repeats, repeat_below, vector_n)
            c = _compare(m, r, ref, nominal_tolerance(m, st, tolerance_factor))
            per["K"][i, j], per["tau_i1"][i, j] = r["K"], r["tau_i1"]
            per["err_K"][i, j], per["err_tau_i"][i, j] = c["err_K"], c["err_tau_i"]
            per["status"][i, j] = c["status"]
            per["negative"][i, j] = r["negative"]
            setting[i, j] = np.nan if st is None else float(st)
            prog.step(note=f"{m} {st}: {tps[i, j]:.3g} s/solve, max err K "
                      f"{np.nanmax(c['err_K']) if np.any(np.isfinite(c['err_K'])) else np.nan:.2g}")
    ds = _work_precision_dataset(ref, methods, per, setting, tps)
    ds.attrs.update(_common_attrs(tolerance_factor))
    ds.attrs["load_start"] = load_start
    ds.attrs["timing"] = (
        f"per-point methods: fastest of up to {repeats} passes over the {n} points (one pass "
        f"if it took >= {repeat_below} s); vectorised methods (taylor, interpolant, eq11, eq12):"
        f" fastest of {repeats} calls on the points tiled to >= {vector_n}"
    )
    return ds


def _work_precision_dataset(ref, methods: Sequence[str], per: dict, setting: np.ndarray,
                            tps: np.ndarray):
    """The per-point results ``per`` and the statistics over the points as a Dataset over
    (method, level, point)."""
    import xarray as xr

    status = per["status"]
    fail = (status != OK) & (status != INACCURATE) & (status >= 0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # all-NaN slices of the padding levels
        stats = {
            "max_err_K": np.nanmax(per["err_K"], axis=2),
            "median_err_K": np.nanmedian(per["err_K"], axis=2),
            "max_err_tau_i": np.nanmax(per["err_tau_i"], axis=2),
            "median_err_tau_i": np.nanmedian(per["err_tau_i"], axis=2),
        }
    levels = setting.shape[1]
    n_fail = np.where(np.isfinite(setting) | (np.arange(levels) == 0)[None, :],
                      fail.sum(axis=2), -1)
    d3 = ("method", "level", "point")
    d2 = ("method", "level")
    return xr.Dataset(
        {
            "K": (d3, per["K"], {"long_name": "restitution coefficient K", "units": "1"}),
            "tau_i": (d3, per["tau_i1"], {"long_name": "impact duration tau_i(1, s)",
                                          "units": "1"}),
            "err_K": (d3, per["err_K"], {"long_name": "relative error in K vs the reference",
                                         "units": "1"}),
            "err_tau_i": (d3, per["err_tau_i"], {
                "long_name": "relative error in tau_i vs the reference", "units": "1"}),
            "status": (d3, status, _status_attrs()),
            "negative": (d3, per["negative"], {
                "long_name": "right-hand-side evaluations at y < 0 or y_e < 0 (-1: not run)",
                "units": "1"}),
            "setting": (d2, setting, {
                "long_name": "step size dt (rk2) or rtol (scipy, taylor); NaN: none or padding",
                "units": "1"}),
            "time_per_solve": (d2, tps, {"long_name": "wall time per solve", "units": "s"}),
            "n_fail": (d2, n_fail, {
                "long_name": "points with status nan, wrong_event, missed_event, failed or dnf "
                             "(-1: padding)", "units": "1"}),
            **{k: (d2, v, {"long_name": k.replace("_", " ").replace("err", "relative error in")
                           + " over the finite results", "units": "1"})
               for k, v in stats.items()},
        },
        coords={
            "method": ("method", list(methods), {"long_name": "method", "units": "1"}),
            "level": ("level", np.arange(levels), {"long_name": "setting index, loose to tight",
                                                   "units": "1"}),
            "point": ("point", np.arange(ref.sizes["point"]), {"long_name": "point index",
                                                                "units": "1"}),
            "s": ("point", ref["s"].values, {"long_name": "s = g2/g1^(3/5)", "units": "1"}),
            "g1": ("point", ref["g1"].values, {"long_name": "g1 (g1 + g2 = 1)", "units": "1"}),
            "g2": ("point", ref["g2"].values, {"long_name": "g2", "units": "1"}),
            "K_ref": ("point", ref["K"].values, {"long_name": "reference K", "units": "1"}),
            "tau_i_ref": ("point", ref["tau_i1"].values, {
                "long_name": "reference tau_i(1, s)", "units": "1"}),
        },
    )


def _status_attrs() -> dict:
    return {
        "long_name": "outcome against the reference (-1: not run)", "units": "1",
        "flag_values": np.arange(len(STATUS), dtype=np.int8),
        "flag_meanings": " ".join(STATUS),
    }


def _common_attrs(tolerance_factor: float) -> dict:
    return {
        "paper": PAPER,
        "equations": "Eqs. (8)-(9) at the paper's scale g1 + g2 = 1; K = u^2 and tau_i at "
                     "y_e = 0; tau_i reported as tau_i(1, s) = g1^(2/5) tau_i(g1, g2)",
        "solver": "methods of viscoimpact.bench against viscoimpact.reference (mpmath)",
        "tolerance": f"status 'inaccurate': error > {tolerance_factor:g} x rtol (scipy, taylor),"
                     f" x dt^2 (rk2), x INTERP_RTOL (interpolant); 0.1 for eq11, eq12; "
                     f"'wrong_event': y_m or tau_i off by more than {WRONG_EVENT_REL:g}",
        "guards": "rk2, rk45, dop853, radau, lsoda take sqrt(max(y, 0)); the *_nan variants "
                  "take sqrt(y), NaN for y < 0",
        "atol": f"scipy: atol = {ATOL_FACTOR:g} rtol in stage 1; in stage 2 times (y_m, "
                "sqrt(0.8 g1 y_m^2.5)) for (y_e, u)",
        "rk2": "Heun's method, fixed step dt in tau, events by linear interpolation",
        "peers": "heyoka (scalar, batch), numbalsoda (LSODA, DOP853) as in "
                 "viscoimpact.bench.peers (one thread; heyoka compiled outside the timing); "
                 "'taylor' here runs on the job's numba threads, results/bench/peers.nc "
                 "compares on one thread each",
    }
