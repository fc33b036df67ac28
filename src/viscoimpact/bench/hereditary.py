"""Work against precision of the fast hereditary solver, with the Radau solver timed alongside.

For the butyl-rubber Prony series of :mod:`viscoimpact.approx7` built with several modes per
decade, :func:`hereditary_work_precision` times :func:`viscoimpact.hereditary_fast.
solve_hereditary_fast` at several tolerances (best of a few repeats) and
:func:`viscoimpact.hereditary.solve_hereditary_reference` (Radau) at the settings the pipeline
used before the fast solver (rtol 1e-8, n_steps 100), interleaved in one run so that both see
the same machine, and compares both with a reference computed another way: the Radau solver at
rtol 1e-11 on the same series.  Times are CPU seconds of the process per impact (one thread: the
fast solver is serial numba, Radau is scipy on small matrices), less disturbed by other jobs on
a shared machine than wall time, which is recorded too.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np
import xarray as xr

from .. import __version__
from ..hereditary import solve_hereditary_reference
from ..hereditary_fast import solve_hereditary_fast
from ..replication.approx7 import br_material, br_prony
from ..scales import sphere_mass
from .timing import best_of

#: BR scenes (ball diameter m, speed m/s): the smallest ball at the highest speed (shortest,
#: most viscous impact), the largest at the lowest, and one in between
SCENES = ((0.0064, 1.7), (0.0254, 0.3), (0.0508, 0.03))
#: the Radau solver as the pipeline ran it before the fast solver (rtol 1e-8, n_steps 100)
RADAU_DEFAULT = {"rtol": 1e-8, "n_steps": 100}
#: the reference: Radau at rtol 1e-11 (within ~1e-10 of rtol 1e-8, tests/test_hereditary.py)
RADAU_REFERENCE = {"rtol": 1e-11, "n_steps": 200}


def hereditary_work_precision(per_decade: Sequence[int] = (1, 2, 3, 5),
                              rtols: Sequence[float] = (1e-4, 1e-6, 1e-8, 1e-10),
                              scenes: Sequence[tuple[float, float]] = SCENES,
                              repeats: int = 5, radau_repeats: int = 1,
                              lam_min: float = 1e-9, lam_max: float = 1e3,
                              log: Callable[[str], None] | None = None) -> xr.Dataset:
    """Time per impact and max relative error in K and t_i of the fast solver at each
    ``rtols`` for the BR series with each ``per_decade`` (modes per decade on [lam_min,
    lam_max] s, Newtonian mode kept), over the ``scenes`` (diameter m, speed m/s), with the
    Radau solver at rtol 1e-8 (RADAU_DEFAULT) timed in the same run (``radau_repeats`` times,
    interleaved with the fast solver's ``repeats``) and both compared with Radau at rtol 1e-11.
    ``log``: a callable for progress lines.  Returns a dataset over (per_decade, rtol, scene).
    """
    _check_work_precision(per_decade, rtols, scenes, repeats, radau_repeats)
    mat = br_material()
    nu = mat["nu"]
    balls = [(float(sphere_mass(d / 2, mat["rho_steel"])), d / 2, float(v)) for d, v in scenes]
    npd, nr, ns = len(per_decade), len(rtols), len(balls)
    shape = (npd, nr, ns)
    fast_K, fast_t, fast_steps = np.empty(shape), np.empty(shape), np.empty(shape)
    fast_cpu, fast_wall = np.full((npd, nr), np.inf), np.full((npd, nr), np.inf)
    ref_K, ref_t = np.empty((npd, ns)), np.empty((npd, ns))
    rad_K, rad_t = np.empty((npd, ns)), np.empty((npd, ns))
    rad_cpu, rad_wall = np.full(npd, np.inf), np.full(npd, np.inf)
    n_modes = np.empty(npd, dtype=int)
    say = log or (lambda _msg: None)
    for a, pd in enumerate(per_decade):
        prony = br_prony(mat["C"], mat["T"], mat["q"], lam_min, lam_max, int(pd), dashpot=True)
        n_modes[a] = prony.G.size
        for c, (M, R, U0) in enumerate(balls):
            w = time.perf_counter()
            ref = solve_hereditary_reference(prony, M, R, U0, nu, **RADAU_REFERENCE)
            w = time.perf_counter() - w
            ref_K[a, c], ref_t[a, c] = ref.K, ref.t_i
            say(f"per_decade {pd}: reference {c + 1}/{ns} in {w:.1f} s")
        solve_hereditary_fast(prony, *balls[0], nu)  # compile / load the cache
        for rep in range(max(repeats, radau_repeats)):
            if rep < repeats:
                for b, rtol in enumerate(rtols):
                    c0, w0 = time.process_time(), time.perf_counter()
                    out = [solve_hereditary_fast(prony, M, R, U0, nu, rtol=rtol)
                           for M, R, U0 in balls]
                    fast_cpu[a, b] = min(fast_cpu[a, b], (time.process_time() - c0) / ns)
                    fast_wall[a, b] = min(fast_wall[a, b], (time.perf_counter() - w0) / ns)
                    for c, r in enumerate(out):
                        fast_K[a, b, c], fast_t[a, b, c], fast_steps[a, b, c] = r.K, r.t_i, r.steps
            if rep < radau_repeats:
                c0, w0 = time.process_time(), time.perf_counter()
                out = [solve_hereditary_reference(prony, M, R, U0, nu, **RADAU_DEFAULT)
                       for M, R, U0 in balls]
                rad_cpu[a] = min(rad_cpu[a], (time.process_time() - c0) / ns)
                rad_wall[a] = min(rad_wall[a], (time.perf_counter() - w0) / ns)
                for c, r in enumerate(out):
                    rad_K[a, c], rad_t[a, c] = r.K, r.t_i
        say(f"per_decade {pd}: fast {1e3 * fast_cpu[a].min():.2f}-{1e3 * fast_cpu[a].max():.2f}"
            f" ms, Radau {1e3 * rad_cpu[a]:.0f} ms per impact")
    m = dict(fast_K=fast_K, fast_t=fast_t, fast_steps=fast_steps, fast_cpu=fast_cpu,
             fast_wall=fast_wall, ref_K=ref_K, ref_t=ref_t, rad_K=rad_K, rad_t=rad_t,
             rad_cpu=rad_cpu, rad_wall=rad_wall, n_modes=n_modes)
    return _work_precision_dataset(m, per_decade, rtols, scenes, repeats, radau_repeats,
                                   lam_min, lam_max)


def _check_work_precision(per_decade, rtols, scenes, repeats, radau_repeats) -> None:
    if not per_decade or any(int(p) < 1 for p in per_decade):
        raise ValueError(f"per_decade must be integers >= 1; got {per_decade!r}")
    if not rtols or any(not (1e-12 <= r <= 1e-2) for r in rtols):
        raise ValueError(f"rtols must lie in [1e-12, 1e-2]; got {rtols!r}")
    if not scenes:
        raise ValueError("scenes must not be empty")
    if repeats < 1 or radau_repeats < 1:
        raise ValueError(f"repeats and radau_repeats must be >= 1; got {repeats}, "
                         f"{radau_repeats}")


def _work_precision_dataset(m: dict, per_decade, rtols, scenes, repeats, radau_repeats,
                            lam_min, lam_max) -> xr.Dataset:
    """The measurements ``m`` of :func:`hereditary_work_precision` (times, K and t_i of the
    fast solver, Radau and the reference) as its dataset, with the errors."""
    fast_K, fast_t, fast_steps = m["fast_K"], m["fast_t"], m["fast_steps"]
    fast_cpu, fast_wall, ref_K, ref_t = m["fast_cpu"], m["fast_wall"], m["ref_K"], m["ref_t"]
    rad_K, rad_t, rad_cpu, rad_wall = m["rad_K"], m["rad_t"], m["rad_cpu"], m["rad_wall"]
    n_modes, ns = m["n_modes"], len(scenes)
    err_fk = np.abs(fast_K / ref_K[:, None, :] - 1)
    err_ft = np.abs(fast_t / ref_t[:, None, :] - 1)
    err_rk = np.abs(rad_K / ref_K - 1)
    err_rt = np.abs(rad_t / ref_t - 1)
    PR, PRS, PS = ("per_decade", "rtol"), ("per_decade", "rtol", "scene"), ("per_decade", "scene")
    v = {
        "fast_time": (PR, fast_cpu, "fast solver: CPU time per impact, best of repeats", "s"),
        "fast_wall_time": (PR, fast_wall, "fast solver: wall time per impact, best of repeats",
                           "s"),
        "fast_err_K": (PR, err_fk.max(axis=-1),
                       "fast solver: max relative error in K over the scenes", "1"),
        "fast_err_t_i": (PR, err_ft.max(axis=-1),
                         "fast solver: max relative error in t_i over the scenes", "1"),
        "fast_steps": (PR, fast_steps.mean(axis=-1),
                       "fast solver: accepted steps per impact (mean over the scenes)", "1"),
        "radau_time": (("per_decade",), rad_cpu,
                       "Radau solver at rtol 1e-8: CPU time per impact", "s"),
        "radau_wall_time": (("per_decade",), rad_wall,
                            "Radau solver at rtol 1e-8: wall time per impact", "s"),
        "radau_err_K": (("per_decade",), err_rk.max(axis=-1),
                        "Radau at rtol 1e-8: max relative error in K", "1"),
        "radau_err_t_i": (("per_decade",), err_rt.max(axis=-1),
                          "Radau at rtol 1e-8: max relative error in t_i", "1"),
        "time_ratio": (PR, fast_cpu / rad_cpu[:, None],
                       "fast / Radau (rtol 1e-8) CPU time per impact", "1"),
        "n_modes": (("per_decade",), n_modes, "modes of the Prony series (Newtonian one included)",
                    "1"),
        "K_reference": (PS, ref_K, "K of the reference (Radau, rtol 1e-11)", "1"),
        "t_i_reference": (PS, ref_t, "t_i of the reference (Radau, rtol 1e-11)", "s"),
        "fast_scene_err_K": (PRS, err_fk, "fast solver: relative error in K per scene", "1"),
        "fast_scene_err_t_i": (PRS, err_ft, "fast solver: relative error in t_i per scene", "1"),
    }
    d = np.array([s[0] for s in scenes], dtype=float)
    u = np.array([s[1] for s in scenes], dtype=float)
    ds = xr.Dataset(
        {k: (dims, val, {"long_name": ln, "units": un}) for k, (dims, val, ln, un) in v.items()},
        coords={
            "per_decade": ("per_decade", np.asarray(per_decade, dtype=int),
                           {"long_name": "Prony modes per decade of relaxation time",
                            "units": "1"}),
            "rtol": ("rtol", np.asarray(rtols, dtype=float),
                     {"long_name": "local tolerance of the fast solver", "units": "1"}),
            "scene": ("scene", np.arange(ns), {"long_name": "BR scene index", "units": "1"}),
            "diameter": ("scene", d, {"long_name": "steel ball diameter", "units": "m"}),
            "speed": ("scene", u, {"long_name": "impact speed U0", "units": "m/s"}),
        },
    )
    ds.attrs = {
        "title": "Fast hereditary solver: work against precision, Radau timed alongside",
        "equations": "full hereditary impact, Eqs. (1)-(6), BR Prony series (approx7.br_prony)",
        "reference": f"viscoimpact.solve_hereditary_reference (Radau) at {RADAU_REFERENCE}",
        "radau_settings": f"{RADAU_DEFAULT} (the pipeline's before the fast solver)",
        "timing": (f"CPU seconds of the process per impact, best of {repeats} (fast) and "
                   f"{radau_repeats} (Radau) interleaved repeats over {ns} scenes; one thread"),
        "prony": f"lam_min {lam_min:g} s, lam_max {lam_max:g} s, Newtonian mode C T kept",
        "package_version": __version__,
    }
    return ds


def hereditary_table(ds: xr.Dataset) -> str:
    """The work-precision dataset of :func:`hereditary_work_precision` as a text table: per
    series (modes per decade) and rtol, the fast solver's CPU ms per impact, its max errors in
    K and t_i, steps, Radau's ms and error at rtol 1e-8, and the time ratio."""
    lines = [f"{'per_dec':>7} {'modes':>5} {'rtol':>7} {'fast ms':>8} {'err K':>9} "
             f"{'err t_i':>9} {'steps':>6} {'Radau ms':>9} {'Radau errK':>10} "
             f"{'fast/Radau':>10}"]
    for pd in ds.per_decade.values:
        row = ds.sel(per_decade=pd)
        for rt in ds.rtol.values:
            r = row.sel(rtol=rt)
            lines.append(
                f"{pd:>7d} {int(row.n_modes):>5d} {rt:>7.0e} {1e3 * float(r.fast_time):>8.2f} "
                f"{float(r.fast_err_K):>9.1e} {float(r.fast_err_t_i):>9.1e} "
                f"{float(r.fast_steps):>6.0f} {1e3 * float(row.radau_time):>9.0f} "
                f"{float(row.radau_err_K):>10.1e} {float(r.time_ratio):>10.2e}")
    return "\n".join(lines)


def hereditary_summary(ds: xr.Dataset, target_error: float = 1e-6,
                       target_seconds: float = 5e-3) -> str:
    """Summary lines of the hereditary benchmark for ``summary.txt``: for each series, the
    fastest rtol whose max error in K and t_i is <= ``target_error``, its time against
    ``target_seconds`` and its speed-up over Radau at rtol 1e-8; then the table."""
    lines = ["Full hereditary model, Eqs. (1)-(6), BR Prony series "
             f"(solve_hereditary_fast; errors against {ds.attrs.get('reference', 'Radau')}):"]
    for pd in ds.per_decade.values:
        row = ds.sel(per_decade=pd)
        err = np.maximum(row.fast_err_K.values, row.fast_err_t_i.values)
        ok = np.flatnonzero(err <= target_error)
        head = f"  {int(row.n_modes)} modes ({int(pd)} per decade): "
        if ok.size == 0:
            lines.append(head + f"no rtol reaches {target_error:.0e}")
            continue
        j = ok[np.argmin(row.fast_time.values[ok])]
        t = float(row.fast_time.values[j])
        lines.append(
            head + f"{1e3 * t:.2f} ms per impact at rtol {float(ds.rtol.values[j]):.0e} "
            f"(max error {err[j]:.1e}) [target <= {1e3 * target_seconds:g} ms at "
            f"<= {target_error:.0e}]; Radau (rtol 1e-8) "
            f"{1e3 * float(row.radau_time):.0f} ms, {float(row.radau_time) / t:.0f}x slower")
    lines += ["", hereditary_table(ds)]
    return "\n".join(lines)


def main() -> None:
    """Run the default benchmark and print its table."""
    ds = hereditary_work_precision(log=print)
    print(hereditary_summary(ds))


if __name__ == "__main__":
    main()


def _timed_inversion(base, d, u, mat, lam, n_weights):
    """:func:`invert_prony` of the impacts ``base`` with 1 % noise on a grid of ``n_weights``
    over ``lam``'s span: the fit, its CPU and wall seconds."""
    from ..measurements.prony_fit import invert_prony

    rng = np.random.default_rng(23)
    K = base.K * np.exp(0.01 * rng.standard_normal(d.size))
    t = base.t_i * np.exp(0.01 * rng.standard_normal(d.size))
    per_decade = (n_weights - 0.5) / np.log10(lam[-1] / lam[0])
    w = time.perf_counter()
    c = time.process_time()
    f = invert_prony(d, mat["rho_steel"], u, K, t, nu=mat["nu"], per_decade=per_decade)
    return f, time.process_time() - c, time.perf_counter() - w


def prony_inversion_bench(repeats: int = 5, n_weights: int = 40, rtol: float = 1e-6,
                          log: Callable[[str], None] | None = None) -> dict[str, float]:
    """The speed targets of issue 23, measured side by side in one run (CPU seconds of the
    process, best of ``repeats``; one thread):

    * one solve of the 37-mode BR series (:func:`viscoimpact.replication.approx7.br_prony`,
      3 per decade on [1e-9, 1e3] s, Newtonian mode kept) at ``rtol``, the middle scene,
      reduced (the default) and on every mode (``one_solve_full_ms``), with their max
      relative errors in K and t_i against the Radau reference (RADAU_REFERENCE);
    * the 36 impacts of the Southern-Thomas balls (0.64-5.08 cm) and speeds (0.03-1.7 m/s)
      in one batch, per impact, against one at a time;
    * the sensitivities of K and t_i to ``n_weights`` weights
      (:func:`viscoimpact.hereditary_fast.hereditary_sensitivities`, the tangent) against one
      solve, at the 36 impacts, and the forward differences (``method="difference"``) beside;
    * the Prony inversion (:func:`viscoimpact.measurements.prony_fit.invert_prony`, GCV
      included) of those 36 impacts (synthesised by the full model from the BR series, 1 %
      noise) with a grid of ``n_weights`` weights.

    Returns a dict of the numbers (ms, ratios, s) with the targets."""
    from ..hereditary_fast import hereditary_sensitivities, solve_hereditary_fast_batch
    from ..laws import Prony
    from ..measurements.prony_fit import PAD

    say = log or (lambda _msg: None)
    mat = br_material()
    nu = mat["nu"]
    prony = br_prony(mat["C"], mat["T"], mat["q"], 1e-9, 1e3, 3, dashpot=True)
    M, R, U0 = (float(sphere_mass(0.0254 / 2, mat["rho_steel"])), 0.0254 / 2, 0.3)
    d = np.repeat(np.geomspace(0.0064, 0.0508, 6), 6)
    u = np.tile(np.geomspace(0.03, 1.7, 6), 6)
    Mb = sphere_mass(d / 2, mat["rho_steel"])
    solve_hereditary_fast(prony, M, R, U0, nu, rtol=rtol)  # compile / load the caches
    base = solve_hereditary_fast_batch(prony, Mb, d / 2, u, nu, rtol=rtol)
    lam = np.geomspace(base.t_i.min() / PAD, base.t_i.max() * PAD, n_weights)
    grid = Prony(prony.g_inf, np.interp(np.log(lam), np.log(prony.lam), prony.G), lam)
    for method in ("tangent", "difference"):  # compile / load the caches
        hereditary_sensitivities(grid, Mb[:1], d[:1] / 2, u[:1], nu, rtol=rtol, method=method)

    def best(fn, n=repeats):
        return best_of(fn, n)[1]

    one = best(lambda: [solve_hereditary_fast(prony, M, R, U0, nu, rtol=rtol)
                        for _ in range(20)]) / 20
    solve_hereditary_fast(prony, M, R, U0, nu, rtol=rtol, reduce=False)
    one_full = best(lambda: [solve_hereditary_fast(prony, M, R, U0, nu, rtol=rtol, reduce=False)
                             for _ in range(20)]) / 20
    ref = solve_hereditary_reference(prony, M, R, U0, nu, **RADAU_REFERENCE)
    errs = [max(abs(r.K / ref.K - 1), abs(r.t_i / ref.t_i - 1)) for r in (
        solve_hereditary_fast(prony, M, R, U0, nu, rtol=rtol, reduce=red) for red in (True, False))]
    singles = best(lambda: [solve_hereditary_fast(prony, float(m), r, v, nu, rtol=rtol)
                            for m, r, v in zip(Mb, d / 2, u, strict=True)]) / d.size
    batch = best(lambda: solve_hereditary_fast_batch(prony, Mb, d / 2, u, nu,
                                                     rtol=rtol)) / d.size
    grid_one = best(lambda: solve_hereditary_fast_batch(grid, Mb, d / 2, u, nu,
                                                        rtol=rtol)) / d.size
    sens = best(lambda: hereditary_sensitivities(grid, Mb, d / 2, u, nu, rtol=rtol)) / d.size
    sens_fd = best(lambda: hereditary_sensitivities(grid, Mb, d / 2, u, nu, rtol=rtol,
                                                    method="difference"), 1) / d.size
    f, inv_cpu, inv_wall = _timed_inversion(base, d, u, mat, lam, n_weights)
    out = {
        "one_solve_ms": 1e3 * one, "one_solve_target_ms": 0.3,
        "one_solve_err": errs[0], "one_solve_full_ms": 1e3 * one_full,
        "one_solve_full_err": errs[1],
        "single_per_impact_ms": 1e3 * singles, "batch_per_impact_ms": 1e3 * batch,
        "sensitivity_weights": float(n_weights),
        "sensitivity_ratio": sens / grid_one, "sensitivity_ratio_target": 3.0,
        "sensitivity_ratio_difference": sens_fd / grid_one,
        "inversion_cpu_s": inv_cpu, "inversion_wall_s": inv_wall,
        "inversion_weights": float(f.lam.size), "inversion_impacts": float(d.size),
        "inversion_target_s": 30.0, "inversion_jacobians": float(f.n_jacobians),
    }
    say(", ".join(f"{k} {v:.4g}" for k, v in out.items()))
    return out
