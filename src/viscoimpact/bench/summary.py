"""The speed measurements attached to the work-precision dataset, and the text summary."""

from __future__ import annotations

import os

import numpy as np

from .methods import OK, PEER_METHODS, SETTING_KIND, STATUS, first_reaching
from .timing import batch_pairs, time_batch, time_dop853, time_fresh_process

#: 0-d variables of the speed measurements: name -> (long_name, units)
SPEED_VARIABLES = {
    "batch_n": ("points of the timing batch (g1 + g2 = 1, s log-uniform)", "1"),
    "batch_seconds": ("warm solve_impact on the batch, default rtol, all numba threads", "s"),
    "batch_seconds_1thread": ("the same on one numba thread", "s"),
    "batch_threads": ("numba threads of the batch timing", "1"),
    "dop853_n": ("points of the batch solved by scipy DOP853 for the ratio", "1"),
    "dop853_rtol": ("rtol of DOP853 for the ratio: its most accurate setting in the "
                    "work-precision run", "1"),
    "dop853_max_err": ("max relative error in K or tau_i of DOP853 at that rtol", "1"),
    "taylor_max_err": ("max relative error in K or tau_i of solve_impact at default rtol", "1"),
    "dop853_seconds_per_solve": ("DOP853 wall time per solve on those points", "s"),
    "taylor_seconds_per_solve": ("solve_impact wall time per solve in the batch", "s"),
    "ratio_dop853": ("DOP853 time per solve / solve_impact time per solve", "1"),
    "ratio_dop853_1thread": ("the same with solve_impact on one thread", "1"),
    "fresh_n": ("points solved by the fresh process", "1"),
    "fresh_wall_first": ("first fresh process: start, import, solve, exit", "s"),
    "fresh_wall_best": ("fastest of the fresh processes", "s"),
    "fresh_wall_worst": ("slowest of the fresh processes", "s"),
    "fresh_import_best": ("import time inside the fastest fresh process", "s"),
    "fresh_cpu_best": ("least CPU time (user + system) of a fresh process", "s"),
    "batch_native": ("1 if the warm batch ran the native kernel (0: numba's, the same code)",
                     "1"),
    "fresh_numba_imported": ("1 if a fresh process imported numba to solve (no native kernel)",
                             "1"),
    "batch_cpu_1thread": ("CPU time of the one-thread batch", "s"),
    "dop853_cpu_per_solve": ("DOP853 CPU time per solve", "s"),
    "ratio_dop853_cpu": ("DOP853 CPU time per solve / one-thread solve_impact CPU time per "
                         "solve (less sensitive to other processes than wall time)", "1"),
    "cores": ("CPU cores of the machine", "1"),
    "load_start": ("1-minute load average when the timing job started", "1"),
    "load_end": ("1-minute load average when the speed measurements ended", "1"),
}


def _best_level(ds, method: str) -> int | None:
    """Level of ``method`` with the smallest max error in K or tau_i and no failure."""
    i = list(ds["method"].values).index(method)
    err = np.fmax(ds["max_err_K"].values[i], ds["max_err_tau_i"].values[i])
    ok = np.isfinite(err) & (ds["n_fail"].values[i] == 0)
    return int(np.flatnonzero(ok)[np.argmin(err[ok])]) if np.any(ok) else None


def _max_err(wp, i: int, j: int) -> float:
    """The larger of the max errors in K and tau_i of level ``j`` of method ``i``."""
    return float(max(wp["max_err_K"].values[i, j], wp["max_err_tau_i"].values[i, j]))


def speed_measurements(wp, n: int, s_min: float, s_max: float, seed: int, dop853_n: int,
                       fresh_n: int, fresh_runs: int, repeats: int, limits: dict,
                       log=None) -> dict:
    """The batch timing of solve_impact, its ratio to DOP853 on every (n/dop853_n)-th point of
    the same batch, and the fresh-process timing; values keyed as :data:`SPEED_VARIABLES`."""
    import numba

    from ..model import DEFAULT_RTOL, native

    g1, g2 = batch_pairs(n, s_min, s_max, seed)
    batch_native = float(native.kernel() is not None)
    threads = numba.get_num_threads()
    t_all, _ = time_batch(g1, g2, repeats)
    numba.set_num_threads(1)
    try:
        t_one, c_one = time_batch(g1, g2, repeats)
    finally:
        numba.set_num_threads(threads)
    if log:
        log.info("batch of %d: %.4f s (%d threads), %.4f s (1 thread)", n, t_all, threads, t_one)
    j = _best_level(wp, "dop853")
    if j is None:
        raise RuntimeError("DOP853 failed at every setting of the work-precision run")
    i = list(wp["method"].values).index("dop853")
    rtol = float(wp["setting"].values[i, j])
    step = max(1, n // dop853_n)
    t_dop, c_dop = time_dop853(g1[::step][:dop853_n], g2[::step][:dop853_n], rtol, limits)
    if log:
        log.info("DOP853 at rtol %g: %.4g s per solve", rtol, t_dop)
    it = list(wp["method"].values).index("taylor")
    is_default = np.isclose(wp["setting"].values[it], DEFAULT_RTOL, rtol=1e-6, atol=0.0)
    lt = int(np.flatnonzero(is_default)[0]) if np.any(is_default) else None
    fresh = time_fresh_process(fresh_n, s_min, s_max, seed, fresh_runs)
    if log:
        log.info("fresh processes: %s", fresh)
    best = min(fresh, key=lambda f: f["wall"])
    return {
        "batch_n": n, "batch_seconds": t_all, "batch_seconds_1thread": t_one,
        "batch_threads": threads, "dop853_n": len(g1[::step][:dop853_n]), "dop853_rtol": rtol,
        "dop853_max_err": _max_err(wp, i, j),
        "taylor_max_err": np.nan if lt is None else _max_err(wp, it, lt),
        "dop853_seconds_per_solve": t_dop, "taylor_seconds_per_solve": t_all / n,
        "ratio_dop853": t_dop / (t_all / n), "ratio_dop853_1thread": t_dop / (t_one / n),
        "fresh_n": fresh_n, "fresh_wall_first": fresh[0]["wall"], "fresh_wall_best": best["wall"],
        "fresh_wall_worst": max(f["wall"] for f in fresh), "fresh_import_best": best["import"],
        "fresh_cpu_best": min(f["cpu"] for f in fresh), "batch_cpu_1thread": c_one,
        "fresh_numba_imported": float(any(f["numba"] for f in fresh)),
        "batch_native": batch_native,
        "dop853_cpu_per_solve": c_dop, "ratio_dop853_cpu": c_dop / (c_one / n),
        "cores": os.cpu_count() or 0, "load_start": float(wp.attrs.get("load_start", np.nan)),
        "load_end": os.getloadavg()[0],
    }


def attach_speed(ds, speed: dict):
    """``ds`` with the speed measurements as 0-d variables."""
    out = ds.copy()
    for k, (name, units) in SPEED_VARIABLES.items():
        out[k] = ((), speed[k], {"long_name": name, "units": units})
    return out


def _fmt_setting(method: str, x: float) -> str:
    kind = SETTING_KIND[method]
    return "-" if kind == "none" or not np.isfinite(x) else f"{kind}={x:.0e}"


def _peer_lines(wp, methods: list, it: int, target: float) -> list[str]:
    """Ours against the peers (heyoka, numbalsoda) at equal accuracy: at ``target`` and at the
    tightest max error in K that both reach with no failure, the ratio ours / best peer."""
    peers = [m for m in methods if m in PEER_METHODS]
    lines = ["", "Peers (heyoka, numbalsoda; one thread each; ours on the job's numba threads "
             "here, on one thread in results/bench/peers.txt)"]
    skipped = wp.attrs.get("skipped_peers", "none")
    if not peers:
        return lines + [f"  no peer ran (skipped: {skipped}; `pip install .[bench]`)"]
    if skipped != "none":
        lines.append(f"  skipped (package not installed): {skipped}")
    err = _usable_err_k(wp)
    tps = wp["time_per_solve"].values

    def cheapest(i, level):
        js = [j for j in range(err.shape[1]) if np.isfinite(err[i, j]) and err[i, j] <= level]
        return min(js, key=lambda j: tps[i, j]) if js else None

    best_peer = np.nanmin(err[[methods.index(m) for m in peers]])
    tight = max(float(np.nanmin(err[it])), float(best_peer))
    for level, what in ((target, f"{target:g}"), (tight, f"{tight:.1e} (tightest both reach)")):
        jo = cheapest(it, level)
        if jo is None:
            lines.append(f"  at max error in K <= {what}: ours never")
            continue
        row = []
        for m in peers:
            j = cheapest(methods.index(m), level)
            if j is not None:
                row.append((tps[methods.index(m), j], m))
        if not row:
            lines.append(f"  at max error in K <= {what}: no peer reaches it")
            continue
        t_peer, m_best = min(row)
        lines.append(f"  at max error in K <= {what}: ours {tps[it, jo]:.3g} s/solve, best peer "
                     f"{m_best} {t_peer:.3g} s/solve: ours/best peer {tps[it, jo] / t_peer:.3g}")
    return lines


def _usable_err_k(wp) -> np.ndarray:
    """Max error in K of each (method, level), NaN where some point failed."""
    return np.where(wp["n_fail"].values == 0, wp["max_err_K"].values, np.nan)


def _speed_lines(wp) -> list[str]:
    """The header and the speed measurements (:data:`SPEED_VARIABLES`) against their targets."""
    v = {k: float(wp[k]) for k in SPEED_VARIABLES}
    return [
        "viscoimpact benchmark: speed against accuracy (written by `make bench`)",
        "=" * 72,
        "",
        f"Work-precision batch: {wp.sizes['point']} points, s log-uniform in "
        f"[{wp['s'].values.min():.3g}, {wp['s'].values.max():.3g}] (stratified), "
        "g1 + g2 = 1; errors against the 30-digit reference (viscoimpact.reference).",
        "",
        "Project's solver (numba Taylor series, ORDER 24, default rtol 1e-15):",
        f"  {int(v['batch_n'])} pairs, s log-uniform in [1e-4, 1e4], warm: "
        f"{v['batch_seconds']:.3f} s on {int(v['batch_threads'])} threads "
        f"({'native kernel' if v['batch_native'] else 'numba kernel'}) "
        f"({v['batch_seconds'] / v['batch_n'] * 1e6:.1f} us per solve), "
        f"{v['batch_seconds_1thread']:.3f} s on 1 thread   [target <= 0.05 s on 2 threads, "
        "issue #13]",
        f"  fresh process (start python, import viscoimpact, solve {int(v['fresh_n'])} points): "
        f"first {v['fresh_wall_first']:.2f} s, best {v['fresh_wall_best']:.2f} s, worst "
        f"{v['fresh_wall_worst']:.2f} s (import {v['fresh_import_best']:.2f} s; "
        + ("numba's kernel: numba imported" if v["fresh_numba_imported"] else
           "native kernel, numba not imported") + ")   [target <= 0.8 s, issue #13]",
        f"  scipy DOP853 with events on {int(v['dop853_n'])} of the same points at rtol "
        f"{v['dop853_rtol']:.0e} (its most accurate setting: max error {v['dop853_max_err']:.1e}"
        f", vs {v['taylor_max_err']:.1e} for ours): {v['dop853_seconds_per_solve'] * 1e3:.2f} "
        f"ms per solve",
        f"  ratio DOP853 / ours: {v['ratio_dop853']:.0f}x ({v['ratio_dop853_1thread']:.0f}x "
        "with ours on one thread)   [target >= 400x]",
        f"  in CPU time (less sensitive to other processes): DOP853 "
        f"{v['dop853_cpu_per_solve'] * 1e3:.2f} ms per solve, ours on one thread "
        f"{v['batch_cpu_1thread'] / v['batch_n'] * 1e6:.1f} us: {v['ratio_dop853_cpu']:.0f}x; "
        f"fresh process {v['fresh_cpu_best']:.2f} s CPU",
        f"  machine: {int(v['cores'])} cores, 1-minute load average {v['load_start']:.1f} at "
        f"the start of the timing job and {v['load_end']:.1f} at its end (a load above the "
        "core count means other processes competed for the CPU during the timings)",
    ]


def _row(wp, m: str, i: int, j: int) -> str:
    """Method, setting, time per solve and max error in K of level ``j`` of method ``i``."""
    return (f"  {m:<18} {_fmt_setting(m, wp['setting'].values[i, j]):<12} "
            f"{wp['time_per_solve'].values[i, j]:>10.3g} {wp['max_err_K'].values[i, j]:>10.1e}")


def _equal_accuracy_lines(wp, methods: list, it: int, target: float) -> list[str]:
    """Each method at its first setting reaching ``target`` with no failure, against ours."""
    err = _usable_err_k(wp)
    jt = first_reaching(err[it], target)
    t_ours = float(wp["time_per_solve"].values[it, jt]) if jt is not None else np.nan
    lines = ["", f"Equal accuracy: first setting with max relative error in K <= {target:g} and "
             "no failure",
             f"  {'method':<18} {'setting':<12} {'s/solve':>10} {'max err K':>10} {'vs ours':>9}"]
    for i, m in enumerate(methods):
        j = first_reaching(err[i], target)
        if j is None:
            finite = np.isfinite(wp["max_err_K"].values[i])
            best = np.nanmin(wp["max_err_K"].values[i]) if np.any(finite) else np.nan
            lines.append(f"  {m:<18} never (best max error in K {best:.1e})")
        else:
            t = float(wp["time_per_solve"].values[i, j])
            lines.append(f"{_row(wp, m, i, j)} {t / t_ours:>8.3g}x")
    return lines


def _table_lines(wp, methods: list) -> list[str]:
    """The work-precision table: every method at every setting it ran."""
    lines = ["", "Work-precision table (time per solve; max / median relative error; "
             "failures of the points)",
             f"  {'method':<18} {'setting':<12} {'s/solve':>10} {'max err K':>10} "
             f"{'med err K':>10} {'max err tau':>11} {'fail':>5}"]
    for i, m in enumerate(methods):
        for j in np.flatnonzero(wp["n_fail"].values[i] >= 0):
            lines.append(f"{_row(wp, m, i, j)} {wp['median_err_K'].values[i, j]:>10.1e} "
                         f"{wp['max_err_tau_i'].values[i, j]:>11.1e} "
                         f"{int(wp['n_fail'].values[i, j]):>5}")
    return lines


def _stability_lines(stab) -> list[str]:
    """Per method of the stability map: its statuses other than ok, with where they occur."""
    s = stab["s"].values
    lines = [
        "", f"Stability map: s in [{s.min():.0e}, {s.max():.0e}] ({stab.sizes['point']} points)"
        " x settings; statuses other than ok, with the smallest and largest s where they occur.",
        "  guards: rk2, rk45, dop853, radau, lsoda take sqrt(max(y, 0)); the *_nan variants take"
        " sqrt(y), NaN at y < 0.",
        f"  limits per solve: {stab.attrs.get('limits', '?')} (-> dnf).",
        f"  {stab.attrs.get('tolerance', '?')}.",
        "  eq11, eq12 'nan': outside the range where the formula gives a K (Eq. 11: K <= 0; "
        "Eq. 12: mu >= 9/4 or y_m <= 0).", ""]
    for m in stab["method"].values:
        st = stab["status"].sel({"method": m}).values
        sets = stab["setting"].sel({"method": m}).values
        parts = []
        for code, name in enumerate(STATUS):
            hit = st == code
            if code != OK and np.any(hit):
                cols = np.flatnonzero(hit.any(axis=0))
                levels = [_fmt_setting(str(m), sets[j]) for j in np.flatnonzero(hit.any(axis=1))]
                parts.append(f"{name} {int(hit.sum())} (s {s[cols].min():.0e} to "
                             f"{s[cols].max():.0e}; {', '.join(levels)})")
        ran = st >= 0
        nneg = int(((stab["negative"].sel({"method": m}).values > 0) & ran).sum())
        head = f"  {m:<18} {int((st == OK).sum())}/{int(ran.sum())} ok"
        lines.append(head + ("; " + "; ".join(parts) if parts else ""))
        if nneg:
            lines.append(f"  {'':<12} y < 0 visited (a step or stage overshooting the stop) in "
                         f"{nneg} of {int(ran.sum())} solves")
    return lines


def summary(wp, stab, target: float = 1e-10) -> str:
    """The benchmark summary: the speed measurements, the speed ratios at equal accuracy
    (each method at the first setting whose max error in K is <= ``target`` with no failure,
    against the project's solver at its first such setting and at its default), the
    work-precision table and where each method fails in the stability sweep."""
    methods = list(wp["method"].values)
    it = methods.index("taylor")
    return "\n".join([*_speed_lines(wp), *_equal_accuracy_lines(wp, methods, it, target),
                      *_peer_lines(wp, methods, it, target), *_table_lines(wp, methods),
                      *_stability_lines(stab), ""])
