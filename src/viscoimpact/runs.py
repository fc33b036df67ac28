"""Invert this file: read, check, fit, write.  The one orchestration of an own-data inversion,
run step by step by the workflow's measurements rules (workflow/scripts/measurements_*.py, one
step a job) and whole by ``viscoimpact invert`` (:func:`invert_file`).

A measurement entry is the config's ``measurements[]`` item with the schema defaults filled in
(workflow/schemas/measurements.schema.yaml; :func:`entry` builds one for the CLI).  Which fit
serves is :func:`kind`: ``spectrum`` (every row with its contact time: the paper's inversion,
spectrum.nc, then bootstrap.nc and the chart) or ``restitution`` (rows without contact times,
a given modulus or the constant-moduli law: restitution_fit.nc and its chart).  Progress and
results go to ``say`` (a callable of one line: the script's log, or ``print``).
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable, Mapping
from pathlib import Path

import xarray as xr

from .io import read_netcdf, write_netcdf
from .measurements.read import Impacts, MeasurementsError, read_impacts
from .replication.captions import identifiability_reason, law_hint

Say = Callable[[str], object]

#: the defaults of a measurement entry (those of workflow/schemas/measurements.schema.yaml)
DEFAULTS = {"grid_points": 200, "bootstrap_resamples": 2000, "seed": 1, "law": "spectrum",
            "modulus_kind": "shear", "gravity_m_s2": 9.80665, "model": "auto",
            "model_tolerance": 0.01}
#: the files each kind writes, by step (under the measurement's folder)
FILES = {"spectrum": ("spectrum.nc", "bootstrap.nc", "spectrum"),
         "restitution": ("restitution_fit.nc", None, "restitution_fit"),
         "prony": ("spectrum_prony.nc", None, "spectrum_prony")}
#: values the summary lines quote, with their units
_QUOTED = (("q", ""), ("T_s", " s"), ("C_Pa", " Pa"), ("T_C25", " s Pa^(2/5)"),
           ("G_i_Pa", " Pa"), ("eta_i_Pa_s", " Pa s"), ("P_eta_over_G35", ""))


def _quiet(_line: str) -> None:
    return None


def entry(name: str, file: str, poisson_ratio: float, modulus_Pa: float | None = None,
          **options) -> dict:
    """A measurement entry with the schema defaults (:data:`DEFAULTS`) under ``options``, as
    the workflow fills one in (``modulus_Pa``, which has no default, only when given)."""
    unknown = set(options) - set(DEFAULTS)
    if unknown:
        raise ValueError(f"unknown measurement options {sorted(unknown)}")
    e = {"name": name, "file": file, "poisson_ratio": float(poisson_ratio), **DEFAULTS,
         **options}
    if modulus_Pa is not None:
        e["modulus_Pa"] = float(modulus_Pa)
    return e


def _modulus(e: Mapping) -> float | None:
    from .measurements.identify import entry_modulus

    return entry_modulus(e)


def kind(imp: Impacts, e: Mapping) -> str:
    """``restitution`` where the entry goes through the restitution-only fit
    (:func:`viscoimpact.measurements.identify.uses_identify`), else ``spectrum``."""
    from .measurements.identify import uses_identify

    if e.get("law") == "prony":  # the spectrum without a family (measurements.prony_fit)
        return "prony"
    return "restitution" if uses_identify(imp, e) else "spectrum"


def read(csv: str | Path, e: Mapping, say: Say = _quiet) -> Impacts:
    """The impacts of ``csv`` for entry ``e``, checked: the file parsed (errors name file, line
    and column) and, for a restitution-only fit, what the data identify
    (:func:`viscoimpact.measurements.identify.plan`: refused before any fit)."""
    imp = read_impacts(csv, float(e["gravity_m_s2"]))
    if kind(imp, e) == "prony" and not imp.all_times and _modulus(e) is None:
        raise MeasurementsError(
            f"{imp.path}: law prony: {int((~imp.has_time).sum())} of {imp.n} rows have no "
            "contact time; give every contact time, or the equilibrium modulus (modulus_Pa, "
            "--modulus) as G_inf: K alone does not fix the time scale of a spectrum")
    if kind(imp, e) == "prony" and imp.all_times:
        from .measurements.prony_fit import SpectrumInversionError, check_data

        try:
            check_data(imp.contact_time_s, imp.n)
        except SpectrumInversionError as err:
            raise MeasurementsError(f"{imp.path}: {err}") from None
    if kind(imp, e) == "restitution":
        from .measurements.identify import plan

        plan(imp, e.get("law", "spectrum"), _modulus(e))
    say(f"read {imp.n} impacts ({int(imp.has_time.sum())} with a contact time) from "
        f"{imp.path} (speed from {imp.speed_source}, restitution from "
        f"{imp.restitution_source}): {kind(imp, e)} fit")
    return imp


def compute(imp: Impacts, e: Mapping, paper: Mapping | None = None,
            say: Say = _quiet) -> xr.Dataset:
    """The fit of entry ``e`` to ``imp`` as a Dataset (spectrum.nc or restitution_fit.nc's),
    with ``source_sha256`` the hash of the bytes parsed; ``paper``: the paper's BR law drawn
    beside a spectrum fit (:func:`viscoimpact.measurements.invert.paper_br_law`)."""
    from .measurements.fit import PROGRESS_SECONDS, reporting

    k = kind(imp, e)
    say(f"fitting {imp.n} impacts ({k} fit, model {e['model']})")
    start = time.perf_counter()
    with reporting(say):
        if k == "spectrum":
            from .measurements.dataset import spectrum_dataset

            ds = spectrum_dataset(imp, nu=float(e["poisson_ratio"]),
                                  n_grid=int(e["grid_points"]), paper=paper, name=e["name"],
                                  model=e["model"], tolerance=float(e["model_tolerance"]))
        elif k == "prony":
            from .measurements.prony_fit import SpectrumInversionError, impacts_prony_dataset

            try:
                ds = impacts_prony_dataset(imp, float(e["poisson_ratio"]),
                                           G_inf=_modulus(e), name=e["name"])
            except SpectrumInversionError as err:
                raise MeasurementsError(str(err)) from None
        else:
            from .measurements.identify import restitution_dataset

            ds = restitution_dataset(imp, e, name=e["name"])
    if time.perf_counter() - start > PROGRESS_SECONDS:
        say(f"fit done in {time.perf_counter() - start:.1f} s")
    if k == "spectrum" and "residual_sd_full" in ds.attrs:  # Eq. (10) through the full model
        import warnings

        from .measurements.prony_fit import law_misfit_message
        from .measurements.read import MeasurementsWarning

        msg = law_misfit_message(imp.ball_diameter_m, imp.speed_m_s, ds["res_lnK"].values,
                                 ds["res_lnt"].values, float(ds.attrs["residual_sd_full"]))
        if msg is not None:
            warnings.warn(f"{imp.path}: {msg}", MeasurementsWarning, stacklevel=2)
    ds.attrs["source_sha256"] = imp.sha256
    summary(ds, say)
    return ds


def summary(ds: xr.Dataset, say: Say) -> None:
    """The lines that report a fit (values with standard errors, the model that served)."""
    a = ds.attrs
    if a.get("inversion") == "prony":
        say(f"G_inf = {a['G_inf_Pa']:.4g} Pa, eta = {a['eta_Pa_s']:.4g} Pa s, "
            f"{ds.sizes['lam']} weights, alpha (GCV) {a['alpha']:.3g}, rms ln residual "
            f"{a['sigma_ln']:.3g}; the impacts sense relaxation times "
            f"{a['window_lo_s']:.3g}-{a['window_hi_s']:.3g} s")
        return
    say(", ".join(f"{k} = {a[k]:.6g} +- {a[k + '_stderr']:.2g}{u}" for k, u in _QUOTED
                  if k in a))
    if "not_identifiable" in a:
        reason = identifiability_reason(a)
        say(f"not identifiable: {a['not_identifiable']}" + (f": {reason}" if reason else ""))
    if law_hint(a):
        say(law_hint(a))
    say(f"model {a['model']} (tolerance {a['model_tolerance']:g}): served by "
        f"{a['model_served']}; the ladder bounds the error of (7) at these impacts by "
        f"{a['approx7_error_bound']:.3g}")
    if a.get("model_served") == "full" and "full_nfev" in a:
        say(f"full model: {a['full_nfev']} evaluations, {a['full_seconds']:.3g} s; the (7) "
            f"fit: T = {a['approx7_T_s']:.6g} s, q = {a['approx7_q']:.6g}, "
            f"C = {a['approx7_C_Pa']:.6g} Pa")


def write(ds: xr.Dataset, path: str | Path, e: Mapping, imp: Impacts) -> Path:
    """Write ``ds`` (NetCDF, the entry as its ``config``), then check that the CSV still has
    the bytes that were parsed: a file rewritten while it was read would leave a result that
    counts as up to date; then the result is removed and RuntimeError raised."""
    nc = write_netcdf(ds, path, config={"measurement": dict(e)})
    now = hashlib.sha256(Path(imp.path).read_bytes()).hexdigest()
    if now != imp.sha256:
        nc.unlink(missing_ok=True)
        raise RuntimeError(f"{imp.path} changed while it was read (SHA-256 {imp.sha256[:12]}... "
                           f"parsed, {now[:12]}... now): rerun")
    return nc


def bootstrap(nc: str | Path, e: Mapping, say: Say = _quiet) -> xr.Dataset:
    """The pairs bootstrap of a spectrum.nc (``bootstrap_resamples``, ``seed``), with progress
    lines."""
    from .measurements.bootstrap import bootstrap_dataset

    n, seed = int(e["bootstrap_resamples"]), int(e["seed"])
    ds = read_netcdf(nc)
    say(f"bootstrap of {e['name']}: {n} resamples of {ds.sizes['impact']} impacts, seed {seed}")

    def progress(done, total, width=30):
        k = width * done // total
        say(f"bootstrap [{'#' * k}{'-' * (width - k)}] {done}/{total} "
            f"({100.0 * done / total:3.0f} %)")

    boot = bootstrap_dataset(ds, n, seed, progress=progress, chunk=max(100, -(-n // 20)))
    a = boot.attrs
    say(f"bootstrap sd: T {a['T_s_boot_stderr']:.3g} s, q {a['q_boot_stderr']:.3g}, C "
        f"{a['C_Pa_boot_stderr']:.3g} Pa (covariance: {ds.attrs['T_s_stderr']:.3g}, "
        f"{ds.attrs['q_stderr']:.3g}, {ds.attrs['C_Pa_stderr']:.3g}); "
        f"{a['n_degenerate']} degenerate resamples")
    return boot


def draw(nc: str | Path, stem: str | Path, numbers: str | Path,
         boot: str | Path | None = None) -> list[Path]:
    """The chart (PNG, PDF at ``stem``) of a spectrum.nc (with its bootstrap.nc) or a
    restitution_fit.nc, and the numbers its caption quotes (``numbers``)."""
    from .replication.captions import (
        measurements_numbers,
        restitution_fit_numbers,
        write_fragment,
    )

    ds = read_netcdf(nc)
    if ds.attrs.get("inversion") == "prony":  # no caption numbers: the chart only
        from .plots.br_prony import plot_prony

        return plot_prony(ds, stem)
    if ds.attrs.get("inversion") == "restitution":
        from .plots.restitution_fit import plot_restitution_fit

        paths = plot_restitution_fit(ds, stem)
        return [*paths, write_fragment([restitution_fit_numbers(ds)], numbers)]
    from .plots.measurements import plot_measurement

    bds = read_netcdf(boot) if boot is not None else None
    paths = plot_measurement(ds, stem, boot=bds)
    return [*paths, write_fragment([measurements_numbers(ds, bds)], numbers)]


def invert_file(csv: str | Path, e: Mapping, out: str | Path, paper: Mapping | None = None,
                say: Say = _quiet, imp: Impacts | None = None) -> list[Path]:
    """Every step for one file into the folder ``out`` (created if missing): what the
    workflow's rules write under results/measurements/<name>/ (``imp``: the file already
    :func:`read`).  Raises MeasurementsError (bad file, not identifiable, no convergence)
    before anything is written."""
    imp = read(csv, e, say) if imp is None else imp
    k = kind(imp, e)
    ds = compute(imp, e, paper, say)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    result, boot_name, stem = FILES[k]
    written = [write(ds, out / result, e, imp)]
    boot = None
    if boot_name is not None and int(e["bootstrap_resamples"]) > 0:
        boot = write_netcdf(bootstrap(written[0], e, say), out / boot_name,
                            config={"measurement": dict(e)})
        written.append(boot)
    say(f"drawing {out / stem}.png, .pdf")
    written += draw(written[0], out / stem, out / f"{stem}_numbers.rst", boot)
    return written


__all__ = ["DEFAULTS", "FILES", "MeasurementsError", "bootstrap", "compute", "draw", "entry",
           "invert_file", "kind", "read", "summary", "write"]
