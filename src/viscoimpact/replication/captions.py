"""reStructuredText fragments that carry the pipeline's numbers into the report's captions.

A caption (workflow/report/<fig>.rst) is prose with substitution references such as
``|k_edge11|``.  The rule that draws the figure also writes a fragment that defines them from the
results (``.. |k_edge11| replace:: 0.718``) and may add a table; the caption ends with
``.. include:: {{ snakemake.output.numbers }}``.  ``snakemake --report`` renders a caption with
Jinja2 (which fills in the fragment's path) and then with docutils (which reads the fragment,
relative to the working directory of the run), so no number in a caption is typed in by hand.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from ..asymptotics import SLOPE_11136, TAU_I_ELASTIC
from ..io import write_text

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


def number(x: float, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits, written plainly: 0.718, 22.7, 3.5e-6, inf."""
    x = float(x)
    if not math.isfinite(x):
        return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    text = f"{x:.{digits}g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        if 1e-4 <= abs(x) < 1e6:  # 1000, not 1e3
            return f"{float(text):f}".rstrip("0").rstrip(".")
        text = f"{mantissa}e{int(exponent)}"
    return text


def percent(x: float, digits: int = 3) -> str:
    """The fraction ``x`` as a percentage: 0.1187 -> "11.9 %"."""
    return f"{number(100.0 * float(x), digits)} %"


def _inline(text: str) -> str:
    """``text`` escaped for an inline reStructuredText context (no markup taken from it)."""
    return re.sub(r"([\\*`|_])", r"\\\1", str(text))


def substitutions(values: Mapping[str, object]) -> str:
    """Substitution definitions ``.. |name| replace:: value``, one per entry, names sorted.

    Names are lower case letters, digits and underscores; values are written with ``str``
    (format numbers first with :func:`number` or :func:`percent`).
    """
    lines = []
    for name in sorted(values):
        if not _NAME.match(name):
            raise ValueError(f"substitution name must match {_NAME.pattern}; got {name!r}")
        text = str(values[name])
        if not text.strip() or "\n" in text:
            raise ValueError(f"substitution {name!r} must be one non-empty line; got {text!r}")
        lines.append(f".. |{name}| replace:: {_inline(text)}")
    return "\n".join(lines) + "\n"


def list_table(header: Sequence[str], rows: Sequence[Sequence[object]], title: str = "") -> str:
    """A ``list-table`` directive with a header row; cells are written with ``str``."""
    if any(len(r) != len(header) for r in rows):
        raise ValueError(f"every row needs {len(header)} cells")
    out = [f".. list-table:: {_inline(title)}".rstrip(), "   :header-rows: 1", ""]
    for row in [header, *rows]:
        for j, cell in enumerate(row):
            out.append(f"   {'*' if j == 0 else ' '} - {_inline(cell)}")
    return "\n".join(out) + "\n"


def _cell(x: object, digits: int) -> str:
    if isinstance(x, bool | np.bool_):
        return "yes" if x else "no"
    if isinstance(x, float | np.floating):
        return "" if math.isnan(x) else number(float(x), digits)
    return "" if x is None else str(x)


def data_table(df: pd.DataFrame, title: str = "", digits: int = 4) -> str:
    """A results table (one CSV) as a ``list-table`` for the report: floats to ``digits``
    significant digits (:func:`number`), booleans yes/no, missing cells empty; the CSV keeps
    every digit."""
    rows = [[_cell(x, digits) for x in row] for row in df.itertuples(index=False, name=None)]
    return list_table([str(c) for c in df.columns], rows, title)


def write_fragment(parts: Sequence[str], path: str | os.PathLike) -> Path:
    """Write the fragment made of ``parts`` (substitutions, tables) at ``path`` atomically."""
    return write_text("\n".join(p.rstrip("\n") + "\n" for p in parts), path)


def fig1_numbers(ds: xr.Dataset) -> str:
    """Fragment for the caption of Fig. 1: per s the solver's K, t_m/t_i, tau_i and y_m, and
    the elastic curve (s = 0) against Hertz's closed form tau_i(1, 0) = (4/5)^{3/5} B(2/5, 1/2).
    """
    s = ds["s"].values
    ratio = ds["tau_m"].values / ds["tau_i"].values
    rows = [
        (number(si, 4), percent(k, 4), number(r, 4), number(ti, 6), number(ym, 4))
        for si, k, r, ti, ym in zip(s, ds["K"].values, ratio, ds["tau_i"].values,
                                    ds["y_m"].values, strict=True)
    ]
    elastic = np.flatnonzero(s == 0.0)
    if elastic.size:
        i = int(elastic[0])
        hertz = (f"for s = 0 the solver gives tau_i = {number(ds['tau_i'].values[i], 9)} and "
                 f"t_m/t_i = {number(ratio[i], 9)}, against Hertz's "
                 f"(4/5)^(3/5) B(2/5, 1/2) = {number(TAU_I_ELASTIC, 9)} and 1/2")
    else:
        hertz = "this run has no elastic curve (s = 0) to compare with Hertz's closed form"
    viscous = s > 0
    values = {
        "n_s": str(s.size),
        "s_values": ", ".join(number(v, 4) for v in s),
        "hertz_check": hertz,
        "tm_ratio_min": number(ratio[viscous].min(), 4) if viscous.any() else "n/a",
    }
    table = list_table(["s", "K", "t_m/t_i", "tau_i(1, s)", "y_m(1, s)"], rows,
                       title="The solver's numbers for the curves shown")
    return substitutions(values) + "\n" + table


def fig2_numbers(ds: xr.Dataset, validity: pd.DataFrame) -> str:
    """Fragment for the caption of Fig. 2: the grid, K's range on it, the slope of Eq. (11) and
    the measured validity edges of Eqs. (11), (12) against the paper's claims, and the verdict
    on each (from results/fig2/asymptote_validity.csv,
    :func:`viscoimpact.replication.fig2.asymptote_validity`; the caption judges nothing)."""
    rows = validity.set_index("asymptote")
    small, large = rows.loc["small_beta"], rows.loc["large_beta"]
    beta, k = ds["beta"].values, ds["K"].values
    tolerances = set(validity["tolerance"])
    if len(tolerances) != 1:
        raise ValueError(f"asymptote_validity has several tolerances: {sorted(tolerances)}")

    def verdict(row):  # decided in the CSV (replication.table.validity_verdicts), read here
        return (f"{row['verdict']}, by the {row['rule']} rule of the replication table: the "
                "measured edge against the printed bound")

    values = {
        "n_beta": str(beta.size),
        "beta_min": number(beta.min()),
        "beta_max": number(beta.max()),
        "k_max": percent(np.nanmax(k), 4),
        "k_min": percent(np.nanmin(k), 3),
        "solver_rtol": number(ds.attrs.get("solver_rtol", float("nan")), 2),
        "slope11": number(SLOPE_11136, 6),
        "tolerance": percent(tolerances.pop()),
        "claim11": small["paper_claim"],
        "claim12": large["paper_claim"],
        "k_edge11": number(small["K_min"]),
        "beta_edge11": number(small["beta_max"]),
        "err11_at_claim": percent(small["rel_err_at_paper_bound"]),
        "verdict11": verdict(small),
        "k_edge12": number(large["K_max"], 2),
        "beta_edge12": number(large["beta_min"]),
        "err12_at_claim": percent(large["rel_err_at_paper_bound"]),
        "verdict12": verdict(large),
    }
    return substitutions(values)


def span(lo: float, hi: float, digits: int = 3) -> str:
    """The range ``lo``-``hi`` as "lo-hi", each to ``digits`` significant digits (one number
    when they print alike): span(0.03, 1.7) -> "0.03-1.7"."""
    a, b = number(lo, digits), number(hi, digits)
    return a if a == b else f"{a}-{b}"


def _log_crossings(x: np.ndarray, d: np.ndarray) -> list[float]:
    """The x where the piecewise-linear (in ln x) function d changes sign."""
    lx = np.log(x)
    out = []
    for i in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0):
        f = d[i] / (d[i] - d[i + 1])
        out.append(float(np.exp(lx[i] + f * (lx[i + 1] - lx[i]))))
    return out


def _join(items: Sequence[str]) -> str:
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def eq13_error_range(u0: np.ndarray, err: np.ndarray, lo: float,
                     hi: float) -> tuple[float, float] | None:
    """Smallest and largest relative error of Eq. (13) over speeds [lo, hi], ``err`` taken as
    piecewise linear in ln U0 on the grid ``u0`` (the interval is cut to the grid); None if
    the grid misses it."""
    lo, hi = max(lo, float(u0[0])), min(hi, float(u0[-1]))
    if lo > hi:
        return None
    inside = err[(u0 > lo) & (u0 < hi)]
    ends = np.interp(np.log([lo, hi]), np.log(u0), err)
    vals = np.concatenate([ends, inside])
    return float(vals.min()), float(vals.max())


def eq13_valid_below(u0: np.ndarray, err: np.ndarray, tolerance: float) -> float:
    """The speed up to which |err| <= tolerance from the start of the grid on (``err``
    piecewise linear in ln U0): inf if over the whole grid, 0 if not even at its first speed."""
    a = np.abs(err)
    bad = np.flatnonzero(~(a <= tolerance))
    if bad.size == 0:
        return math.inf
    i = int(bad[0])
    if i == 0:
        return 0.0
    f = (tolerance - a[i - 1]) / (a[i] - a[i - 1])
    return float(np.exp(np.log(u0[i - 1]) + f * np.log(u0[i] / u0[i - 1])))


def fig3_numbers(ds: xr.Dataset, tolerance: float) -> str:
    """Fragment for the caption of Fig. 3 (results/fig3/fig3_energy.nc): the spheres, the
    published laws I, II and line III of Okuda & Choi (materials.yaml, as carried by the
    dataset), the coefficient of Eq. (13) from the solver, (c1/2)(2/pi)^(2/5), and what
    panel (c) shows: the error of Eq. (13) against the full solution of Eqs. (8)-(9) over the
    speeds of the data, and the speed below which it is within ``tolerance``."""
    u0 = ds["U0"].values
    mats = [str(m) for m in ds["material"].values]
    smat = ds["sample_material"].values.astype(str)
    err = ds["eq13_rel_error"].values
    pu = ds["point_U0"].values
    lo, hi = float(pu.min()), float(pu.max())
    values = {
        "coeff13": number(ds["coeff_eq13"], 4),
        "law3": f"E_d = {number(ds['law_III_c'], 4)} U0^2.2",
        "u_data": span(lo, hi),
        "u_grid": span(u0[0], u0[-1]),
        "eq13_tolerance": percent(tolerance, 2),
    }
    ranges, below = [], []
    for m, mat in enumerate(mats):
        samples = np.flatnonzero(smat == mat)
        key = mat.lower()
        values[f"d_{key}"] = ", ".join(number(ds["sample_diameter"][k], 4) for k in samples)
        values[f"law_{key}"] = (f"E_d = {number(ds['published_c'][m], 4)} "
                                f"U0^{number(ds['published_n'][m], 4)}")
        r = [eq13_error_range(u0, err[k], lo, hi) for k in samples]
        r = [x for x in r if x is not None]
        ranges.append((mat, (min(x[0] for x in r), max(x[1] for x in r)) if r else None))
        below.append((mat, min(eq13_valid_below(u0, err[k], tolerance) for k in samples)))

    def error_clause(mat, r):
        if r is None:
            return f"is not evaluated at the speeds of the data ({mat}: outside the grid)"
        a, b = r
        if a > 0:
            return f"overestimates the loss by {span(100 * a, 100 * b)} % ({mat})"
        if b < 0:
            return f"underestimates the loss by {span(-100 * b, -100 * a)} % ({mat})"
        return f"is off by {number(100 * a)} to {number(100 * b)} % ({mat})"

    clauses = [error_clause(mat, r) for mat, r in ranges]
    verbs = {c.split(" by ")[0] for c in clauses}
    if len(verbs) == 1 and " by " in clauses[0]:
        verb = verbs.pop()
        values["eq13_error"] = f"{verb} by " + _join([c.split(" by ", 1)[1] for c in clauses])
    else:
        values["eq13_error"] = "; ".join(clauses)
    tol = values["eq13_tolerance"]
    if all(0 < u < math.inf for _, u in below):
        values["eq13_valid"] = (f"it is within {tol} only below about "
                                + _join([f"{number(u, 2)} m/s ({mat})" for mat, u in below]))
    else:
        def valid_clause(mat, u):
            if u == math.inf:
                return f"it is within {tol} over the whole grid ({mat})"
            if u == 0:
                return f"it exceeds {tol} from the smallest speed of the grid on ({mat})"
            return f"it is within {tol} only below about {number(u, 2)} m/s ({mat})"
        values["eq13_valid"] = "; ".join(valid_clause(mat, u) for mat, u in below)
    return substitutions(values)


def fig4_numbers(impact: xr.Dataset, spectrum: xr.Dataset) -> str:
    """Fragment for the caption of Fig. 4 and of the BR spectrum (results/fig4/fig4_impact.nc,
    br_spectrum.nc): the paper's BR constants (E, T, q, C/G_e of Eq. 10, as carried by the
    datasets), the ranges of the experiments, where the Hertz line with the legend's modulus
    taken as a shear modulus crosses the viscoelastic curve of Eq. (14), the NR eta_i/G_i, the
    range of the NR lines (universal curve), where Eq. (11) is valid on them (its tolerance,
    the K above which and the t_i from which), and the paper's BR numbers beside Eq. (10) with
    the exponent (1-q)/q."""
    t = impact["t"].values
    Xv = impact["X_viscoelastic"].values
    X = impact["X"].values
    inside = (Xv >= X.min()) & (Xv <= X.max())
    d = (np.interp(np.log(Xv[inside]), np.log(X), np.log(impact["t_hertz_legend_as_shear"].values))
         - np.log(t[inside]))
    cross = _log_crossings(t[inside], d)
    if cross:
        legend = ("would cross the viscoelastic curve near t_i = "
                  + _join([f"{number(1e3 * c, 2)} ms" for c in cross]) + ", against the text")
    elif inside.any():
        side = "above" if d[0] > 0 else "below"
        legend = (f"would stay {side} the viscoelastic curve over t_i = "
                  f"{span(1e3 * t[inside].min(), 1e3 * t[inside].max(), 2)} ms")
    else:
        legend = "would not meet the viscoelastic curve on the X grid"
    E, Ge = float(spectrum["E_minute"]), float(spectrum["G_e"])
    lam = impact["nr_eta_over_G"].values
    t_exp = impact["t_experiments"].values
    k_exp = impact["K_BR_at_t_experiments"].values
    tc = spectrum["t_check"].values
    values = {
        "e_tensile": number(E, 4),
        "e_over_ge": number(E / Ge, 4),
        "g_e": number(Ge, 3),
        "g_legend": number(impact["G_legend"], 4),
        "legend_crossing": legend,
        "br_t": number(spectrum["T"], 4),
        "br_q": number(spectrum["q"], 4),
        "c_over_ge": number(float(spectrum["C"]) / Ge, 4),
        "speeds": span(*impact["speed_experiments"].values),
        "nr_eta_over_g": f"{number(lam.min(), 3)} to {number(lam.max(), 3)}",
        "nr_k": span(float(impact["K_NR"].min()), float(impact["K_NR"].max()), 2),
        "eq11_tol": number(100 * float(impact["eq11_tolerance"]), 3),
        "eq11_k_min": number(impact["eq11_K_min"], 3),
        "nr_t_eq11": span(1e3 * float(impact["t_eq11_min"].min()),
                          1e3 * float(impact["t_eq11_min"].max()), 2),
        "t_exp": span(1e3 * t_exp.min(), 1e3 * t_exp.max()),
        "k_exp": span(k_exp.min(), k_exp.max(), 2),
        "t_check": span(1e3 * tc.min(), 1e3 * tc.max()),
        "paper_g_ratio": ", ".join(number(v, 3) for v in spectrum["G_ratio_reported_at"].values),
        "paper_eta": ", ".join(number(v, 3) for v in spectrum["eta_reported_at"].values),
        "g_ratio": ", ".join(number(v, 3) for v in spectrum["G_ratio_at"].values),
        "eta": ", ".join(number(v, 3) for v in spectrum["eta_closed_at"].values),
        "h_slope": number(spectrum["H_chord_slope"], 3),
        "paper_h_slope": number(spectrum["H_slope_reported"], 3),
    }
    return substitutions(values)


def approx7_numbers(br: xr.Dataset, one: xr.Dataset, br_alt: xr.Dataset | None = None) -> str:
    """Fragment for the caption of the approximation-(7) figure (results/models/approx7_br.nc,
    approx7_one_mode.nc): the balls and speeds of the BR comparison, the ranges of
    K_full/K_7 and t_full/t_7 (the full hereditary impact, Eqs. 1-6, over approximation 7
    with Eqs. 8-9), and the largest error of (7) in K for the one-mode solid; with ``br_alt``
    (approx7_br_alt.nc) the reading of Eq. (10)'s Newtonian part C T of each grid and the
    K_full/K_7 range of the other one."""
    speed = br["speed"].values
    k_ratio = (br["K_full"] / br["K_7"]).values
    t_ratio = (br["t_full"] / br["t_7"]).values
    dk = np.abs(one["dK"].values)
    i = np.unravel_index(np.nanargmax(dk), dk.shape)
    values = {
        "diameters": ", ".join(number(100 * d, 3) for d in br["diameter"].values),
        "n_speeds": str(speed.size),
        "speeds": span(speed.min(), speed.max()),
        "k_ratio": span(np.nanmin(k_ratio), np.nanmax(k_ratio)),
        "t_ratio": span(np.nanmin(t_ratio), np.nanmax(t_ratio)),
        "one_mode_max": number(dk[i], 2),
        "one_mode_at": number(one["lam_over_ti"].values[i], 2),
    }
    if br_alt is not None:
        alt = (br_alt["K_full"] / br_alt["K_7"]).values
        values["newtonian"] = str(br.attrs["newtonian_part"])
        values["newtonian_alt"] = str(br_alt.attrs["newtonian_part"])
        values["k_ratio_alt"] = span(np.nanmin(alt), np.nanmax(alt))
    return substitutions(values)


def br_full_numbers(ds: xr.Dataset) -> str:
    """Fragment for the caption of the BR full-model figure (results/models/br_full.nc): the
    paper's and each full-model fit's T, q, C/G_e of Eq. (10) with standard errors, the rms of
    ln(model/data), and K of the full model at the paper's (T, q, C) over the stand-in K."""
    Ge = float(ds.attrs["G_e"])
    values: dict[str, str] = {"n_impacts": str(ds.sizes["impact"]),
                              "n_balls": str(np.unique(ds["diameter"].values).size),
                              "rtol": number(float(ds.attrs["rtol"]), 2),
                              "speeds": span(float(ds["speed"].min()), float(ds["speed"].max()))}
    for m in ds["model"].values:
        m = str(m)
        for var, sfx, digits in (("params", "", 3), ("params_se", "_se", 2)):
            if m == "paper" and sfx:  # the paper's T, q, C have no standard errors
                break
            T, q, C = (float(x) for x in ds[var].sel(model=m).values)
            values.update({f"{k}_{m}{sfx}": number(x, digits)
                           for k, x in zip("tqc", (1e3 * T, q, C / Ge), strict=True)})
        if m != "paper":
            values[f"rms_{m}"] = percent(float(ds["rms_residual"].sel(reading=m)), 2)
            values[f"rms_paper_{m}"] = percent(float(ds["rms_residual_paper"].sel(reading=m)), 2)
            ratio = (ds["K_paper_full"].sel(reading=m) / ds["K_data"]).values
            values[f"k_paper_ratio_{m}"] = span(np.min(ratio), np.max(ratio))
    return substitutions(values)


def _model_sentence(a, panels: bool = True) -> str:
    """What served an inversion (attrs of spectrum.nc or restitution_fit.nc: model,
    model_served, approx7_error_bound, ...); ``panels``: name the crosses of the spectrum
    figure's (a) and (f)."""
    if "model_served" not in a:
        return "Fitted through approximation (7)."
    bound = f"{number(a['approx7_error_bound'], 2)} (tolerance {number(a['model_tolerance'], 2)})"
    if a["model_served"] == "full":
        seven = ", ".join(f"{lab} = {number(f * a['approx7_' + k], 4)}{unit}"
                          for k, lab, f, unit in (("T_s", "T", 1e3, " ms"), ("q", "q", 1.0, ""),
                                                  ("C_Pa", "C", 1.0, " Pa"),
                                                  ("T_C25", "T C^(2/5)", 1.0, " s Pa^(2/5)"))
                          if "approx7_" + k in a)
        where = ("; crosses in (a) and (f): the full model at the impacts; the lines of (a) and "
                 "(f) and the points of (a)-(d): the fitted law and the impacts read through "
                 "approximation (7)" if panels else "")
        return (f"Fitted through the full hereditary model, Eqs. (1)-(6) (model {a['model']})"
                f"{where}; the fit through (7) gives {seven}; the ladder bounds the error of (7)"
                f" at these impacts by {bound}.")
    out = (f"Fitted through approximation (7) (model {a['model']}); the ladder bounds its "
           f"error at these impacts by {bound}")
    if a.get("approx7_warning", "none") != "none":
        out += ": WARNING, beyond the tolerance, the fit may be biased (model: full or auto)"
    return out + "."


def measurements_numbers(ds: xr.Dataset, boot: xr.Dataset | None = None) -> str:
    """Fragment for the caption of an inverted measurement (results/measurements/<name>/
    spectrum.nc): the fitted beta = (T/t_i)^q and C of Eq. (10) with their standard errors
    (covariance; bootstrap ones from bootstrap.nc when given), and the paper's BR law
    (T, q, C = (C/G_e) G_e with G_e = E/(2(1+nu)), as carried by the dataset's attributes)."""
    a = ds.attrs
    Ge = float(a["paper_G_e_Pa"])
    values = {
        "fit_t": number(1e3 * a["T_s"], 4),
        "fit_t_se": number(1e3 * a["T_s_stderr"], 2),
        "fit_q": number(a["q"], 4),
        "fit_q_se": number(a["q_stderr"], 2),
        "fit_c": number(a["C_Pa"], 4),
        "fit_c_se": number(a["C_Pa_stderr"], 2),
        "n_impacts": str(int(a["n_impacts"])),
        "n_fit": str(int(a["n_fit"])),
        "paper_t": number(1e3 * a["paper_T_s"], 4),
        "paper_q": number(a["paper_q"], 4),
        "paper_c": number(a["paper_C_Pa"], 4),
        "paper_c_over_ge": number(a["paper_C_Pa"] / Ge, 4),
        "paper_ge": number(Ge, 4),
        "paper_e": number(2.0 * (1.0 + float(a["paper_poisson_ratio"])) * Ge, 4),
        "paper_nu": number(a["paper_poisson_ratio"], 3),
    }
    values["model_sentence"] = _model_sentence(a)
    if boot is not None:
        b = boot.attrs
        values["bootstrap"] = (
            ("linearised " if b.get("model_served") == "full" else "")
            + f"pairs bootstrap ({int(b['n_resamples'])} resamples): standard errors "
            f"{number(1e3 * b['T_s_boot_stderr'], 2)} ms, {number(b['q_boot_stderr'], 2)}, "
            f"{number(b['C_Pa_boot_stderr'], 2)} Pa")
    else:
        values["bootstrap"] = "no bootstrap"
    return substitutions(values)


def _within(table: pd.DataFrame, material: str, law: str, quantity: str, tol: float) -> str:
    """The speed range (m/s) about U_ref where a law is within ``tol`` (adequacy_table row)."""
    row = table[(table["material"] == material) & (table["law"] == law)
                & (table["quantity"] == quantity) & np.isclose(table["tolerance"], tol)]
    if row.empty:
        return "-"
    r = row.iloc[0]
    if not np.isfinite(r["U_low"]):
        return "none"
    if r["whole_low"] and r["whole_high"]:
        return "all"
    return span(r["U_low"], r["U_high"])


def contact_laws_numbers(ds: xr.Dataset, table: pd.DataFrame) -> str:
    """Fragment for the caption of the contact-law figure (results/models/contact_laws.nc and
    contact_laws_adequacy.csv): per material its ball, speeds and calibration (e, t_i at
    U_ref), the law closest to the model in e, and a table of each law's largest error in e
    and t_c over the speeds with the speed ranges where it is within each tolerance."""
    tols = sorted({float(t) for t in table["tolerance"]})
    mats = [str(m) for m in ds["material"].values]
    cases, best, rows = [], [], []
    for m in mats:
        d = ds.sel(material=m)
        U = d["speed"].values[np.isfinite(d["speed"].values)]
        cases.append(f"{m}: M = {number(1e3 * float(d['ball_mass']))} g, R = "
                     f"{number(1e3 * float(d['ball_radius']))} mm, {U.size} speeds "
                     f"{span(U.min(), U.max())} m/s, U_ref = {number(float(d['U_ref']))} m/s "
                     f"(e = {number(float(d['e_ref']))}, t_i = "
                     f"{number(1e3 * float(d['t_ref']), 3)} ms)")
        err_e = np.nanmax(np.abs(d["rel_err_e"].values), axis=1)
        err_t = np.nanmax(np.abs(d["rel_err_t"].values), axis=1)
        laws = [str(x) for x in d["law"].values]
        i = int(np.nanargmin(err_e))
        best.append(f"{m} {laws[i]} ({percent(err_e[i], 2)})")
        for j, law in enumerate(laws):
            rows.append([m, law, percent(err_e[j], 2), percent(err_t[j], 2)]
                        + [_within(table, m, law, q, t) for t in tols for q in ("e", "t_c")])
    header = ["material", "law", "max |err e|", "max |err t_c|"] + [
        f"{q} within {percent(t, 2)} (m/s)" for t in tols for q in ("e", "t_c")]
    values = {"cases": "; ".join(cases), "best_e": ", ".join(best),
              "tolerances": _join([percent(t, 2) for t in tols])}
    return substitutions(values) + "\n" + list_table(
        header, rows, "Each law against the paper's model over the speed range")


#: the physical quantities a restitution-only fit may report, with units for the caption
_RESTITUTION_QUANTITIES = (("q", "q", ""), ("T_s", "T", " s"), ("C_Pa", "C", " Pa"),
                           ("T_C25", "T C^(2/5)", " s Pa^(2/5)"), ("G_i_Pa", "G_i", " Pa"),
                           ("eta_i_Pa_s", "eta_i", " Pa s"),
                           ("P_eta_over_G35", "eta_i/G_i^(3/5)", " Pa^(2/5) s"))


#: q within this of 1 (or within two standard errors): Eq. (10) at q = 1 is constant moduli
#: (G_i = C, eta_i = C T), the two-parameter law the paper starts from
Q_NEAR_ONE = 0.05


def law_hint(attrs: Mapping[str, object], option: str = "law: constant") -> str:
    """A hint to try the constant law when a spectrum fit finds q close to 1 (within
    :data:`Q_NEAR_ONE` or two standard errors), else "".  ``option`` names the setting as the
    reader gives it: the config key (workflow) or ``--law constant`` (CLI)."""
    if attrs.get("law") != "spectrum" or "q" not in attrs:
        return ""
    q, se = float(attrs["q"]), float(attrs.get("q_stderr", 0.0))
    if abs(1.0 - q) > max(Q_NEAR_ONE, 2.0 * se):
        return ""
    return (f"q = {number(q, 3)} is close to 1, where Eq. (10) has constant moduli (G_i = C, "
            f"eta_i = C T): try {option}, the paper's model with constant G_i, eta_i, which "
            "has one parameter fewer")


def identifiability_reason(attrs: Mapping[str, object]) -> str:
    """The fit's notes without the leading "not identifiable: <names>: " that repeats the
    ``not_identifiable`` attribute."""
    notes = str(attrs.get("notes", ""))
    names = str(attrs.get("not_identifiable", ""))
    prefix = f"not identifiable: {names}: "
    return notes[len(prefix):] if names and notes.startswith(prefix) else notes


def restitution_fit_numbers(ds: xr.Dataset) -> str:
    """Fragment for the caption of a restitution-only fit (restitution_fit.nc): the law, the
    fitted quantities with their standard errors, what is not identifiable and why."""
    a = ds.attrs
    fitted = [f"{label} = {number(a[k], 4)} +- {number(a[k + '_stderr'], 2)}{unit}"
              for k, label, unit in _RESTITUTION_QUANTITIES if k in a]
    return substitutions({
        "law": str(a["law"]), "fitted": "; ".join(fitted),
        "not_identifiable": str(a["not_identifiable"]),
        "notes": identifiability_reason(a) or "none",
        "law_hint": law_hint(a) or "The fit gives no reason to try another law.",
        "n_impacts": str(int(a["n_impacts"])), "n_times": str(int(a["n_contact_times"])),
        "speed_source": str(a["speed_source"]), "residual_sd": number(a["residual_sd"], 3),
        "model_sentence": _model_sentence(a, panels=False),
    })
