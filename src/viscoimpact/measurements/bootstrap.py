"""Pairs bootstrap of T, q, C (refits only; the K -> beta inversion is not repeated; a fit
through the full model is refitted by one linearised Gauss-Newton step, :func:`.full.
bootstrap_full`)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import xarray as xr

from .. import __version__
from ..paper import PAPER
from ..spectrum import beta_power_law, effective_viscosity, relaxation_modulus, spectrum
from .dataset import _v
from .full import bootstrap_full
from .invert import _log_law


def bootstrap(t, beta, G, in_fit, n_resamples: int, seed: int, chunk: int = 1000,
              progress: Callable[[int, int], None] | None = None) -> dict[str, np.ndarray]:
    """Pairs bootstrap of (T, q, C): resample impacts with replacement, refit the beta law on
    the resampled impacts with K < 1 and C on the same impacts; ``numpy.random.
    default_rng(seed)``.  Resamples with a single distinct t_i give NaN (counted in
    ``degenerate``).  ``progress(done, total)`` is called after each chunk."""
    t = np.asarray(t, float)
    lx, ly, lG = np.log(t), np.log(np.asarray(beta, float)), np.log(np.asarray(G, float))
    fitmask = np.asarray(in_fit, bool)
    n = t.size
    rng = np.random.default_rng(seed)
    out = {k: np.full(n_resamples, np.nan) for k in ("T", "q", "C")}
    done = 0
    while done < n_resamples:
        m = min(chunk, n_resamples - done)
        idx = rng.integers(0, n, size=(m, n))
        w = fitmask[idx]  # the beta fit uses only the resampled impacts with K < 1
        x = lx[idx]
        cnt = np.maximum(w.sum(axis=1), 1)
        xm = np.where(w, x, 0.0).sum(axis=1) / cnt
        ym = np.where(w, ly[idx], 0.0).sum(axis=1) / cnt
        dx = np.where(w, x - xm[:, None], 0.0)
        dy = np.where(w, ly[idx] - ym[:, None], 0.0)
        bad = ~(np.where(w, x, -np.inf).max(axis=1) > np.where(w, x, np.inf).min(axis=1))
        b = np.sum(dx * dy, axis=1) / np.where(bad, 1.0, np.sum(dx * dx, axis=1))
        a = ym - b * xm
        with np.errstate(all="ignore"):
            q = -b
            T = np.exp(-a / b)
            r = lG[idx] - _log_law(t[idx], T[:, None], q[:, None])
            C = np.exp(np.where(w, r, 0.0).sum(axis=1) / cnt)
        sl = slice(done, done + m)
        out["T"][sl] = np.where(bad, np.nan, T)
        out["q"][sl] = np.where(bad, np.nan, q)
        out["C"][sl] = np.where(bad, np.nan, C)
        done += m
        if progress is not None:
            progress(done, n_resamples)
    out["degenerate"] = np.isnan(out["q"])
    return out


def bootstrap_dataset(ds: xr.Dataset, n_resamples: int, seed: int, chunk: int = 1000,
                      progress: Callable[[int, int], None] | None = None) -> xr.Dataset:
    """Bootstrap of the fit in ``ds`` (from :func:`spectrum_dataset`): resampled T, q, C
    (dim ``resample``), their standard deviations and 95 % percentile intervals, and percentile
    bands of beta, G_i/C, eta_i and H on the t_i grid of ``ds``."""
    full = ds.attrs.get("model_served") == "full"
    if full:  # one-step linearised refits of the full model (no solver call)
        x = bootstrap_full(ds["jac_lnK"].values, ds["jac_lnt"].values, ds["res_lnK"].values,
                           ds["res_lnt"].values, ds.attrs["full_x"], n_resamples, seed,
                           chunk=chunk, progress=progress)
        i = {k: j for j, k in enumerate(ds["parameter"].values.tolist())}
        with np.errstate(all="ignore"):
            res = {"T": np.exp(x[:, i["ln_T"]]), "q": x[:, i["q"]], "C": np.exp(x[:, i["ln_C"]])}
        res["degenerate"] = ~np.isfinite(res["q"])
    else:
        res = bootstrap(ds["contact_time"].values, ds["beta"].values, ds["G_i"].values,
                        ds["in_fit"].values.astype(bool), n_resamples, seed, chunk=chunk,
                        progress=progress)
    ok = ~res["degenerate"]
    T, q, C = res["T"][ok], res["q"][ok], res["C"][ok]
    tg = ds["t_i"].values
    bands: dict[str, tuple] = {}
    for name, f, units in (
        ("beta", lambda tt: beta_power_law(tt, T, q), "1"),
        ("G_over_C", lambda tt: relaxation_modulus(tt, T, q, 1.0), "1"),
        ("eta", lambda tt: effective_viscosity(tt, T, q, C), "Pa s"),
        ("H", lambda tt: spectrum(tt, T, q, C), "Pa"),
    ):
        lo = np.empty(tg.size)
        hi = np.empty(tg.size)
        for k, tk in enumerate(tg):
            with np.errstate(all="ignore"):
                v = f(tk)
            lo[k], hi[k] = np.nanpercentile(v, [2.5, 97.5])
        bands[f"{name}_lo"] = _v("t_i", lo, f"2.5th percentile of bootstrapped {name}", units)
        bands[f"{name}_hi"] = _v("t_i", hi, f"97.5th percentile of bootstrapped {name}", units)
    attrs = {
        "title": "Pairs bootstrap of the fit beta = (T/t_i)^q and C",
        "paper": PAPER,
        "method": (
            "resample impacts with replacement (numpy default_rng(seed)); full model: one "
            "Gauss-Newton step from the fit on the resampled impacts' ln K and ln t_i rows, "
            "with the Jacobian at the fit (linearised refit, viscoimpact.measurements.full."
            "bootstrap_full); singular resamples dropped" if full else
            "resample impacts with replacement (numpy default_rng(seed)), refit ln beta on "
            "ln t_i (impacts with K < 1) and C; degenerate resamples (one distinct t_i) dropped"
        ),
        "model_served": "full" if full else "approx7",
        "n_resamples": int(n_resamples), "seed": int(seed),
        "n_degenerate": int(res["degenerate"].sum()),
        "source_file": ds.attrs["source_file"],
        "package_version": __version__,
    }
    for key, v in (("T_s", T), ("q", q), ("C_Pa", C)):
        attrs[f"{key}_boot_stderr"] = float(np.std(v, ddof=1)) if v.size > 1 else float("nan")
        lo, hi = np.percentile(v, [2.5, 97.5]) if v.size else (np.nan, np.nan)
        attrs[f"{key}_boot_ci95"] = np.array([lo, hi])
    return xr.Dataset(
        {
            "T": _v("resample", res["T"], "bootstrapped T", "s"),
            "q": _v("resample", res["q"], "bootstrapped q", "1"),
            "C": _v("resample", res["C"], "bootstrapped C", "Pa"),
            **bands,
        },
        coords={"resample": ("resample", np.arange(n_resamples),
                             {"long_name": "bootstrap resample", "units": "1"}),
                "t_i": ("t_i", tg, dict(ds["t_i"].attrs))},
        attrs=attrs,
    )
