"""Stability map: where each method fails (NaN, missed or wrong event, no finish) over s."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .methods import SETTING_KIND, STATUS, Progress, nominal_tolerance, run_method
from .work_precision import _common_attrs, _compare, _status_attrs


def stability(method: str, settings: Sequence[float] | None, ref, limits: dict,
              tolerance_factor: float = 100.0, log=None):
    """Status of ``method`` at every setting and every reference point ``ref`` (one solve per
    point, bounded by ``limits``): Dataset over (level, point)."""
    import xarray as xr

    levels = list(settings) if SETTING_KIND[method] != "none" else [None]
    g1 = ref["g1"].values
    g2 = ref["g2"].values
    n = g1.size
    shape = (len(levels), n)
    out = {k: np.full(shape, np.nan) for k in ("err_K", "err_tau_i", "seconds")}
    status = np.full(shape, -1, dtype=np.int8)
    negative = np.zeros(shape, dtype=np.int64)
    steps = np.zeros(shape, dtype=np.int64)
    run_method(method, levels[0], g1[:1], g2[:1], **limits)  # compile / import outside timing
    prog = Progress(log, len(levels) * n, f"stability {method}")
    for j, st in enumerate(levels):
        for k in range(n):
            r = run_method(method, st, g1[k:k + 1], g2[k:k + 1], **limits)
            c = _compare(method, r, ref.isel(point=[k]), nominal_tolerance(method, st,
                                                                           tolerance_factor))
            out["err_K"][j, k], out["err_tau_i"][j, k] = c["err_K"][0], c["err_tau_i"][0]
            out["seconds"][j, k] = r["seconds"][0]
            status[j, k] = c["status"][0]
            negative[j, k] = r["negative"][0]
            steps[j, k] = r["steps"][0]
            prog.step(note=f"setting {st}, s={ref['s'].values[k]:.2g}: {STATUS[status[j, k]]}")
    tol = [nominal_tolerance(method, st, tolerance_factor) for st in levels]
    ds = xr.Dataset(
        {
            "status": (("level", "point"), status, _status_attrs()),
            "err_K": (("level", "point"), out["err_K"], {
                "long_name": "relative error in K vs the reference", "units": "1"}),
            "err_tau_i": (("level", "point"), out["err_tau_i"], {
                "long_name": "relative error in tau_i vs the reference", "units": "1"}),
            "seconds": (("level", "point"), out["seconds"], {"long_name": "wall time of the "
                                                                          "solve", "units": "s"}),
            "negative": (("level", "point"), negative, {
                "long_name": "right-hand-side evaluations at y < 0 or y_e < 0", "units": "1"}),
            "steps": (("level", "point"), steps, {
                "long_name": "steps (rk2, taylor) or right-hand-side evaluations (scipy)",
                "units": "1"}),
            "setting": ("level", np.array([np.nan if st is None else float(st) for st in levels]),
                        {"long_name": "dt (rk2) or rtol; NaN: none", "units": "1"}),
            "tolerance": ("level", np.array(tol), {
                "long_name": "error above which a result is 'inaccurate'", "units": "1"}),
        },
        coords={
            "level": ("level", np.arange(len(levels)), {"long_name": "setting index",
                                                        "units": "1"}),
            "point": ("point", np.arange(n), {"long_name": "point index", "units": "1"}),
            "s": ("point", ref["s"].values, {"long_name": "s = g2/g1^(3/5)", "units": "1"}),
        },
    )
    ds.attrs.update(_common_attrs(tolerance_factor))
    ds.attrs["limits"] = (f"rk2: {limits['max_steps']} steps; scipy: {limits['max_nfev']} "
                          f"right-hand-side evaluations or {limits['max_seconds']} s per solve")
    return ds


def gather_stability(parts: dict):
    """Stack the per-method stability Datasets (``{method: ds}``) along ``method``; levels a
    method does not have are padded (status -1, setting NaN)."""
    import xarray as xr

    names = list(parts)
    levels = max(parts[m].sizes["level"] for m in names)
    padded = []
    for m in names:
        ds = parts[m].reindex(level=np.arange(levels), fill_value={
            "status": -1, "negative": -1, "steps": -1, "err_K": np.nan, "err_tau_i": np.nan,
            "seconds": np.nan, "setting": np.nan, "tolerance": np.nan})
        padded.append(ds.expand_dims(method=[m]))
    out = xr.concat(padded, dim="method", combine_attrs="override")
    out["method"].attrs.update({"long_name": "method", "units": "1"})
    out["status"] = out["status"].astype(np.int8)
    out["status"].attrs.update(_status_attrs())
    return out
