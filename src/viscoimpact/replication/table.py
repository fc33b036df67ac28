"""The replication table: each number the paper prints that the pipeline recomputes.

The paper's numbers, each with its sentence and the rule that judges it, are listed in
the shipped ``data/paper_numbers.yaml`` (package data, :data:`PAPER_NUMBERS_YAML`; values of
material quantities are taken from ``data/materials.yaml``).  The recomputed numbers are read
from the pipeline's results files
(Fig. 2 validity CSV, Fig. 3 and Fig. 4 NetCDF files) by :func:`reproduce`; nothing is typed in.

The verdict rules (:func:`verdict`), each a definition, are :data:`RULES_TEXT`, the text
results/replication.md states them in.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..materials import MaterialsError, shipped_data

if TYPE_CHECKING:  # pandas, xarray, scipy load lazily: the Snakefile checks the data with this
    import pandas as pd
    import xarray as xr

#: the shipped list of printed numbers (package data)
PAPER_NUMBERS_YAML = shipped_data("paper_numbers.yaml")

RULES = ("digits", "order", "upper_bound", "formula", "misprint")
VERDICTS = ("agrees", "differs", "corrected")
COLUMNS = ("id", "quantity", "paper_value", "reproduced_value", "unit", "rel_diff", "verdict",
           "note")
#: relative agreement of a recomputed value with a printed closed form (the routes are
#: accurate to ~1e-10 or better: solver 1e-12, quadrature 1e-11)
FORMULA_RTOL = 1e-8
#: half a decade: the tolerance of an order-of-magnitude claim, in log10
ORDER_HALF_WIDTH = 0.5
#: the ids the replication table must contain (the issue's list)
REQUIRED_IDS = (
    "tau_i_elastic", "coeff_3460", "slope_11136", "coeff_1444", "eta_PMMA", "eta_PS",
    "BR_G_ratio_2ms", "BR_G_ratio_20ms", "BR_eta_2ms", "BR_eta_20ms", "BR_H_slope", "NR_eta",
    "NR_H", "small_beta_validity_K", "large_beta_validity_K",
)

def _euler_beta(a: float, b: float) -> float:
    return math.exp(math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b))


_NAMESPACE = {"B": _euler_beta, "pi": math.pi, "tan": math.tan, "sqrt": math.sqrt}
_POWER = re.compile(r"^\s*(?:(?P<m>[0-9]+(?:[.,][0-9]+)?)\s*\\cdot\s*)?10\^\{?(?P<e>-?[0-9]+)\}?"
                    r"\s*$")
_PLAIN = re.compile(r"^\s*[0-9]+(?:[.,][0-9]+)?\s*$")


def parse_printed(token: str) -> tuple[float, int, bool]:
    """(value, significant digits, bare power of ten) of a number as printed: "3,460",
    "1.1 \\cdot 10^3", "10^{-4}", "50" (decimal comma allowed; integer trailing zeros are not
    significant)."""
    m = _POWER.match(token)
    if m:
        mant, exp = m.group("m"), int(m.group("e"))
        if mant is None:
            return 10.0**exp, 1, True
    elif _PLAIN.match(token):
        mant, exp = token.strip(), 0
    else:
        raise ValueError(f"not a printed number: {token!r}")
    mant = mant.replace(",", ".")
    digits = mant.replace(".", "").lstrip("0")
    if "." not in mant:
        digits = digits.rstrip("0")
    return float(mant) * 10.0**exp, max(len(digits), 1), False


def eval_formula(expr: str, symbols: dict[str, float] | None = None) -> float:
    """Value of a printed closed form in Python syntax with B (Euler beta), pi, tan, sqrt and
    the given symbols; any other name is an error."""
    ns = {**_NAMESPACE, **(symbols or {})}
    code = compile(expr, "<formula>", "eval")
    unknown = set(code.co_names) - set(ns)
    if unknown:
        raise ValueError(f"formula {expr!r}: unknown names {sorted(unknown)}")
    return float(eval(code, {"__builtins__": {}}, ns))  # noqa: S307 - names checked above


@dataclass(frozen=True)
class PaperNumber:
    """One printed number: its value and precision, the rule that judges it, its sentence."""

    id: str
    quantity: str
    rule: str
    printed: str
    value: float
    digits: int
    unit: str
    source: str
    note: str = ""
    printed_formula: str = ""
    corrected_formula: str = ""
    corrected_value: float = float("nan")


@dataclass(frozen=True)
class Reproduced:
    """A recomputed number: central value, optional range [lo, hi], and a computed note.

    ``verdict``, when given, is a verdict decided upstream by :func:`verdict` (the validity
    rows, decided once in results/fig2/asymptote_validity.csv): the table reads it instead of
    judging again.
    """

    value: float
    lo: float | None = None
    hi: float | None = None
    note: str = ""
    verdict: str | None = None

    @classmethod
    def spread(cls, x: np.ndarray, value: float | None = None, note: str = "") -> Reproduced:
        """Values ``x`` recomputed as a range [min, max] about ``value`` (default: the mean)."""
        return cls(float(np.mean(x)) if value is None else value, lo=float(np.min(x)),
                   hi=float(np.max(x)), note=note)

    @property
    def interval(self) -> tuple[float, float]:
        lo = self.value if self.lo is None else self.lo
        hi = self.value if self.hi is None else self.hi
        return min(lo, hi), max(lo, hi)


def _entry_error(path, key, msg) -> MaterialsError:
    return MaterialsError(f"{path}: {key}: {msg}")


def _materials_value(data: dict, key: str, index: Any, path, nid) -> tuple[float, str]:
    """The value of a materials.yaml entry in its printed unit (not SI), and its sentence."""
    e: Any = data
    for part in key.split("."):
        if not isinstance(e, dict) or part not in e:
            raise _entry_error(path, nid, f"'from': no entry {key!r} in the materials data")
        e = e[part]
    if not isinstance(e, dict) or "value" not in e:
        raise _entry_error(path, nid, f"'from': {key!r} is not a quantity")
    v = e["value"]
    if isinstance(v, dict):
        if index not in v:
            raise _entry_error(path, nid, f"'index' must be one of {sorted(v)} for {key}")
        v = v[index]
    elif isinstance(v, list):
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(v):
            raise _entry_error(path, nid, f"'index' must be an integer below {len(v)} for {key}")
        v = v[index]
    elif index is not None:
        raise _entry_error(path, nid, f"{key} is a single number: no 'index'")
    return float(v), str(e["source"])


def load_paper_numbers(path: str | Path, materials: dict) -> dict[str, PaperNumber]:
    """Read and validate paper_numbers.yaml; raise MaterialsError naming file and entry."""
    path = Path(path)
    from ..files import load_yaml_guarded

    raw = load_yaml_guarded(path, "paper-numbers YAML file", error=MaterialsError)
    if not isinstance(raw, dict) or not raw:
        raise MaterialsError(f"{path}: expected a non-empty mapping of ids to entries")
    return {nid: _paper_number(nid, e, partial(_entry_error, path, nid), materials, path)
            for nid, e in raw.items()}


def _paper_number(nid: str, e: Any, bad: Callable[[str], MaterialsError], materials: dict,
                  path: Path) -> PaperNumber:
    """One entry of paper_numbers.yaml checked (``bad(message)``: the error naming it)."""
    allowed = {"quantity", "rule", "printed", "from", "index", "formula", "printed_formula",
               "corrected_formula", "symbols", "unit", "source", "note"}
    if not isinstance(e, dict):
        raise bad("expected a mapping")
    extra = set(e) - allowed
    if extra:
        raise bad(f"unknown keys {sorted(extra)}")
    for k in ("quantity", "rule", "printed", "unit"):
        if not isinstance(e.get(k), str) or not e[k].strip():
            raise bad(f"'{k}' must be a non-empty string")
    rule = e["rule"]
    if rule not in RULES:
        raise bad(f"'rule' must be one of {RULES}; got {rule!r}")
    if ("from" in e) == ("source" in e):
        raise bad("give exactly one of 'from' (a materials.yaml key) or 'source'")
    symbols = {name: _materials_value(materials, key, None, path, nid)[0]
               for name, key in (e.get("symbols") or {}).items()}
    pf = cf = ""
    corrected = float("nan")
    try:
        if rule == "formula":
            if "formula" not in e:
                raise bad("rule formula needs 'formula'")
            value, digits = eval_formula(e["formula"], symbols), 0
        elif rule == "misprint":
            if "printed_formula" not in e or "corrected_formula" not in e:
                raise bad("rule misprint needs 'printed_formula' and 'corrected_formula'")
            pf, cf = e["printed_formula"], e["corrected_formula"]
            value, digits = eval_formula(pf, symbols), 0
            corrected = eval_formula(cf, symbols)
        else:
            value, digits, bare = parse_printed(e["printed"])
            if bare != (rule == "order"):
                raise bad("a bare power of ten takes rule 'order', and only it")
    except (ValueError, SyntaxError) as err:
        raise bad(str(err)) from None
    if "from" in e:
        v, source = _materials_value(materials, e["from"], e.get("index"), path, nid)
        if rule in ("digits", "order", "upper_bound") and not math.isclose(v, value,
                                                                            rel_tol=1e-12):
            raise bad(f"printed {e['printed']!r} is {value!r} but {e['from']} is {v!r}")
    else:
        source = e["source"]
    if not isinstance(source, str) or e["printed"] not in source:
        raise bad(f"'printed' {e['printed']!r} is not in its source")
    return PaperNumber(
        id=nid, quantity=" ".join(e["quantity"].split()), rule=rule, printed=e["printed"],
        value=value, digits=digits, unit=e["unit"], source=" ".join(source.split()),
        note=" ".join(str(e.get("note", "")).split()), printed_formula=pf,
        corrected_formula=cf, corrected_value=corrected,
    )


def _unit_of_last_digit(p: float, digits: int) -> float:
    return 10.0 ** (math.floor(math.log10(abs(p))) - digits + 1)


def round_sig(x: float, digits: int) -> float:
    """x rounded to ``digits`` significant digits."""
    return float(f"{x:.{digits - 1}e}")


def verdict(num: PaperNumber, rep: Reproduced) -> str:
    """``agrees``, ``differs`` or ``corrected`` by the rule of ``num`` (module docstring)."""
    lo, hi = rep.interval
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return "differs"
    p = num.value
    if num.rule == "digits":
        u = _unit_of_last_digit(p, num.digits)
        a, b = p - u / 2, p + u / 2
        ok = (hi >= a) and (lo < b)
    elif num.rule == "order":
        w = 10.0**ORDER_HALF_WIDTH
        ok = lo > 0 and hi >= p / w and lo <= p * w
    elif num.rule == "upper_bound":
        ok = round_sig(hi, num.digits) <= p
    elif num.rule == "formula":
        ok = abs(rep.value / p - 1.0) <= FORMULA_RTOL
    else:  # misprint
        if abs(rep.value / p - 1.0) <= FORMULA_RTOL:
            return "agrees"
        return "corrected" if abs(rep.value / num.corrected_value - 1.0) <= FORMULA_RTOL \
            else "differs"
    return "agrees" if ok else "differs"


#: the replication row that judges each asymptote's claimed range of validity (text after
#: Eq. 12), and the column of results/fig2/asymptote_validity.csv holding the measured edge
VALIDITY_IDS = {"small_beta": "small_beta_validity_K", "large_beta": "large_beta_validity_K"}
VALIDITY_EDGE = {"small_beta": "K_min", "large_beta": "K_max"}


def shipped_paper_numbers() -> dict[str, PaperNumber]:
    """The shipped paper_numbers.yaml, checked against the shipped materials.yaml."""
    from ..materials import load_materials

    return load_paper_numbers(PAPER_NUMBERS_YAML, load_materials())


def validity_verdicts(edges: dict[str, float],
                      paper: dict[str, PaperNumber] | None = None) -> dict[str, str]:
    """The verdict on each asymptote's claimed range, the one place it is decided.

    ``edges``: the measured edge K of each asymptote (``small_beta``: the smallest K where
    Eq. (11) is within the tolerance, ``large_beta``: the largest K for Eq. (12)). Each is
    judged by the rule its replication row states in paper_numbers.yaml (:data:`VALIDITY_IDS`;
    ``digits`` for both: the paper prints 0.7 and 0.02 to one digit), by :func:`verdict`.  The
    Fig. 2 CSV stores the result, and its caption, the replication table and the README read
    it.  ``paper``: the printed numbers (default: the shipped ones).
    """
    paper = shipped_paper_numbers() if paper is None else paper
    return {a: verdict(paper[VALIDITY_IDS[a]], Reproduced(float(k))) for a, k in edges.items()}


def validity_rows(validity: pd.DataFrame, k_br: np.ndarray) -> dict[str, Reproduced]:
    """The rows ``small_beta_validity_K`` and ``large_beta_validity_K`` from
    results/fig2/asymptote_validity.csv, with the verdicts that file holds (decided once there,
    by :func:`validity_verdicts`: read, not judged again); ``k_br``: the BR curve's K over the
    durations of the experiments (for the note)."""
    v = validity.set_index("asymptote")
    if "verdict" not in v.columns:
        raise ValueError("asymptote_validity.csv has no 'verdict' column: rerun fig2_compute")
    small, large = v.loc["small_beta"], v.loc["large_beta"]
    tol = float(small["tolerance"])
    k_br = np.asarray(k_br, dtype=float)
    return {
        VALIDITY_IDS["small_beta"]: Reproduced(float(small["K_min"]), verdict=str(
            small["verdict"]), note=(
            f"Eq. (11) is within {tol:g} of the solver for K >= {float(small['K_min']):.4g} "
            f"(beta <= {float(small['beta_max']):.4g}); its error at K = 0.7 is "
            f"{100 * float(small['rel_err_at_paper_bound']):.3g} %")),
        VALIDITY_IDS["large_beta"]: Reproduced(float(large["K_max"]), verdict=str(
            large["verdict"]), note=(
            f"Eq. (12) is within {tol:g} of the solver only for K <= "
            f"{float(large['K_max']):.3g} (beta >= {float(large['beta_min']):.4g}); at K = 0.02 "
            f"its error is {100 * float(large['rel_err_at_paper_bound']):.0f} %; BR K over the "
            f"durations of [11]: {k_br.min():.3g}-{k_br.max():.3g}")),
    }


def reproduce(validity: pd.DataFrame, fig3: xr.Dataset, br: xr.Dataset,
              fig4: xr.Dataset, paper: dict[str, PaperNumber]) -> dict[str, Reproduced]:
    """The recomputed value of every row, read from the pipeline's results (see module doc).

    ``validity``: results/fig2/asymptote_validity.csv; ``fig3``: results/fig3/fig3_energy.nc;
    ``br``: results/fig4/br_spectrum.nc; ``fig4``: results/fig4/fig4_impact.nc; ``paper``: the
    printed numbers (for notes that relate the two).
    """
    return {**_solver_rows(fig3), **validity_rows(validity, fig4["K_BR_at_t_experiments"].values),
            **_okuda_rows(fig3, fig4, paper), **_br_rows(br, paper), **_southern_rows(fig4)}


def _solver_rows(fig3: xr.Dataset) -> dict[str, Reproduced]:
    """The solver's coefficients beside their closed forms (Eqs. 11, 13), tau_i(1, 0)."""
    r: dict[str, Reproduced] = {}
    f = {k: float(fig3[k]) for k in ("c1", "coeff_eq13", "slope_eq11", "tau_i_elastic",
                                     "t_i_U0_exponent")}
    r["tau_i_elastic"] = Reproduced(f["tau_i_elastic"], note=(
        f"solver tau_i(1, 0) = {f['tau_i_elastic']:.15g}"))
    r["coeff_3460"] = Reproduced(f["c1"], note=(
        f"solver: Richardson extrapolation of (1 - K)/s to s = 0: {f['c1']:.12g}; closed form "
        f"3 (4/5)^(2/5) B(3/2, 3/5) = {float(fig3['c1'].attrs['closed_form']):.12g}"))
    r["coeff_3460_closed_form"] = Reproduced(f["c1"], note=f"solver c1 = {f['c1']:.12g}")
    r["slope_11136"] = Reproduced(f["slope_eq11"], note=(
        f"c1 tau_i(1, 0), both from the solver: {f['slope_eq11']:.12g}; (120 pi/11) tan(pi/10)"
        f" = {float(fig3['slope_eq11'].attrs['closed_form']):.12g}"))
    r["slope_11136_closed_form"] = Reproduced(f["slope_eq11"], note=(
        f"solver c1 tau_i(1, 0) = {f['slope_eq11']:.12g}"))
    r["coeff_1444"] = Reproduced(f["coeff_eq13"], note=(
        f"(c1/2)(2/pi)^(2/5) with the solver's c1: {f['coeff_eq13']:.12g} (closed form "
        f"{float(fig3['coeff_eq13'].attrs['closed_form']):.12g})"))
    r["t_i_U0_exponent"] = Reproduced(f["t_i_U0_exponent"], note=(
        f"dimensional solve at 35 and 200 m/s: {f['t_i_U0_exponent']:.12g}"))
    return r


def _okuda_rows(fig3: xr.Dataset, fig4: xr.Dataset,
                paper: dict[str, PaperNumber]) -> dict[str, Reproduced]:
    """The dynamic heads, and Fig. 3's durations, viscosities and law III of PMMA and PS."""
    r: dict[str, Reproduced] = {}
    smat = fig3["sample_material"].values
    pmat = smat[fig3["point_sample"].values]
    head = fig3["point_dynamic_head"].values
    per = ", ".join(f"{m} {head[pmat == m].max():.4f}" for m in fig3["material"].values)
    r["dynamic_head_okuda"] = Reproduced(float(head.max()), note=(
        f"largest rho U0^2/(2G) over the E_d points: {per}"))
    rub, dh, dht = (fig4[k].values for k in ("rubber", "rubber_dynamic_head",
                                             "rubber_dynamic_head_tensile"))
    r["dynamic_head_southern"] = Reproduced(float(dh.max()), note=(
        f"steel {float(fig4['density_steel']):g} kg/m^3 at 1.7 m/s, G = E/3: "
        + ", ".join(f"{n} {x:.4f}" for n, x in zip(rub, dh, strict=True))
        + f"; with the tensile moduli at most {dht.max():.4f}"))
    t_p, th = fig3["point_t_i"].values, fig3["point_t_i_hertz"].values
    r["okuda_t_i_min"] = Reproduced(float(t_p.min()), note=(
        f"Eq. (14) at the eta_i of Fig. 3: {t_p.min():.3g}-{t_p.max():.3g} s over the spheres "
        f"and speeds (Hertz {th.min():.3g}-{th.max():.3g} s)"))
    p_max = paper["okuda_t_i_max"].value if "okuda_t_i_max" in paper else float("nan")
    r["okuda_t_i_max"] = Reproduced(float(t_p.max()), note=(
        f"Eq. (14): at most {t_p.max():.3g} s, {np.log10(p_max / t_p.max()):.2f} decade below "
        f"the printed value; reaching it needs a modulus {(p_max / t_p.max()) ** 2.5:.3g} "
        "times smaller"))
    nu = float(fig3.attrs["poisson_ratio"])
    eta, eta_fit, eta_fit_se, pe, pK, diam = (fig3[k].values for k in (
        "eta_i", "eta_i_fit", "eta_i_fit_stderr", "point_eta_full", "point_K", "sample_diameter"))
    mats = list(fig3["material"].values)
    k = int(np.flatnonzero(smat == "PMMA")[0])
    mm = mats.index("PMMA")
    r["eta_PMMA"] = Reproduced(float(eta[k]), note=(
        f"Eq. (13), {fig3['eta_i_route'].values[k]} (c = {float(fig3['law_III_c']):g}), "
        f"G = {float(fig3['shear_modulus'][k]):.3g} Pa, R = {1e3 * float(fig3['radius'][k]):g}"
        f" mm, nu = {nu:g}: {eta[k]:.4g} Pa s (a handbook glassy nu = 0.35 gives "
        f"{eta[k] * (0.65 / (1 - nu)) ** 0.4:.3g})"
        f"; fixed-exponent fit to the table (c = {float(fig3['fit_fixed_c'][mm]):.4f} +- "
        f"{float(fig3['fit_fixed_c_stderr'][mm]):.4f}): {eta_fit[k]:.4g} +- {eta_fit_se[k]:.2g};"
        f" the data have K = {pK[pmat == 'PMMA'].min():.2f}-{pK[pmat == 'PMMA'].max():.2f}, "
        f"where Eq. (13) overestimates the loss: the full solver needs eta_i = "
        f"{pe[pmat == 'PMMA'].min():.3g}-{pe[pmat == 'PMMA'].max():.3g} (rising with U0)"))
    kps = np.flatnonzero(smat == "PS")
    mp = mats.index("PS")
    eta_ps = eta[kps]
    ps_note = ", ".join(f"{diam[j]:g} mm {eta[j]:.3g}" for j in kps)
    p_ps = paper["eta_PS"].value if "eta_PS" in paper else float("nan")
    nu_needed = [1 - (p_ps / eta[j]) ** 2.5 * (1 - nu) for j in kps]
    r["eta_PS"] = Reproduced.spread(eta_ps, note=(
        f"Eq. (13), fixed-exponent fit c = {float(fig3['fit_fixed_c'][mp]):.4f} +- "
        f"{float(fig3['fit_fixed_c_stderr'][mp]):.4f}, "
        f"G = {float(fig3['shear_modulus'][kps[0]]):.3g} Pa, nu = {nu:g}: {ps_note} Pa s; "
        f"{p_ps:.2g} would need nu = {', '.join(f'{x:.2f}' for x in nu_needed)} (a Poisson "
        "ratio is at most 0.5); the data have K = "
        f"{pK[pmat == 'PS'].min():.2f}-{pK[pmat == 'PS'].max():.2f}; the full solver needs "
        f"eta_i = {pe[pmat == 'PS'].min():.3g}-{pe[pmat == 'PS'].max():.3g} Pa s"))
    r["law_III_coeff"] = Reproduced(float(fig3["fit_fixed_c"][mm]), note=(
        f"least-squares fit of ln E_d with the exponent fixed at 2.2 to the PMMA table: "
        f"{float(fig3['fit_fixed_c'][mm]):.4f} +- {float(fig3['fit_fixed_c_stderr'][mm]):.4f}"
        f" (rms log residual {float(fig3['fit_fixed_rms'][mm]):.3f}); free fit n = "
        f"{float(fig3['fit_free_n'][mm]):.3f}"))
    H = fig3["point_H"].values
    r["H_glassy"] = Reproduced.spread(H, float(np.exp(np.mean(np.log(H)))), note=(
        "eta_i/t_i over the E_d points: " + ", ".join(
            f"{m} {H[pmat == m].min():.2g}-{H[pmat == m].max():.2g} Pa" for m in mats)))
    return r


def _br_rows(br: xr.Dataset, paper: dict[str, PaperNumber]) -> dict[str, Reproduced]:
    """BR's G_i, eta_i and H of Eq. (10), and NR's estimates (Eq. 11)."""
    r: dict[str, Reproduced] = {}
    Ge, E = float(br["G_e"]), float(br["E_minute"])
    for j, (gid, eid) in enumerate((("BR_G_ratio_2ms", "BR_eta_2ms"),
                                    ("BR_G_ratio_20ms", "BR_eta_20ms"))):
        tj = float(br["t_check"][j])
        g, gn = float(br["G_ratio_at"][j]), float(br["G_ratio_numeric_at"][j])
        e, en = float(br["eta_closed_at"][j]), float(br["eta_numeric_at"][j])
        r[gid] = Reproduced(g, note=(
            f"t_i = {tj:g} s, G_e = E/3 = {Ge:.4g} Pa: closed form {g:.5g}, quadrature {gn:.5g}"
            f" (rel. diff {abs(gn / g - 1):.1e}); with the printed exponent 1-q: "
            f"{float(br['G_ratio_printed_at'][j]):.3g}"))
        r[eid] = Reproduced(e, note=(
            f"t_i = {tj:g} s: closed form {e:.5g} Pa s, quadrature {en:.5g} (rel. diff "
            f"{abs(en / e - 1):.1e}); printed exponent: {float(br['eta_printed_at'][j]):.3g}; "
            f"G_e = tensile {E:.3g} Pa: {e * E / Ge:.3g}"))
    sl = br["H_local_slope_at"].values
    r["BR_H_slope"] = Reproduced(float(br["H_chord_slope"]), note=(
        f"mean slope -ln(H(t2)/H(t1))/ln(t2/t1) over {float(br['t_check'][0]):g}-"
        f"{float(br['t_check'][-1]):g} s: {float(br['H_chord_slope']):.4f} (quadrature "
        f"{float(br['H_chord_slope_numeric']):.4f}); the local slope falls from {sl[0]:.3f} to "
        f"{sl[-1]:.3f} and equals the mean at {1e3 * float(br['t_local_slope_chord']):.2f} ms"))
    ne, nh, lam = (br[k].values for k in ("nr_eta", "nr_H", "nr_eta_over_G"))
    r["NR_eta"] = Reproduced.spread(ne, note=(
        f"({lam[0]:.2g}-{lam[-1]:.2g}) s x G = E/3 = {float(br['nr_G']):.4g} Pa: {ne.min():.3g}-"
        f"{ne.max():.3g} Pa s; with the tensile modulus as G: {ne.min() * 3:.3g}-"
        f"{ne.max() * 3:.3g}"))
    ratio = ""
    if "NR_eta" in paper and "NR_H" in paper:
        ratio = (f"; the printed {paper['NR_eta'].value:g} Pa s / "
                 f"{paper['NR_H'].value:g} Pa = {paper['NR_eta'].value / paper['NR_H'].value:g}"
                 " s")
    r["NR_H"] = Reproduced.spread(nh, note=(
        f"eta_i/t_i at t_i = {float(br['nr_t_H']):g} s: {nh.min():.3g}-{nh.max():.3g} Pa{ratio}"))
    ex = br["exponent_numeric"].values
    r["eq10_exponent"] = Reproduced(float(np.mean(ex)), note=(
        f"ln(G_i/C)/ln(1 + beta) of the quadrature: {np.mean(ex):.10g}, constant to "
        f"{np.ptp(ex) / abs(np.mean(ex)):.1e} over t_i = {float(br['t'].min()):g}-"
        f"{float(br['t'].max()):g} s"))
    return r


def _southern_rows(fig4: xr.Dataset) -> dict[str, Reproduced]:
    """The durations of Southern & Thomas' impacts on the BR curve of Fig. 4a."""
    tc = fig4["t_curve_at_X_range"].values
    xr_ = (float(fig4["X_min"].min()), float(fig4["X_max"].max()))
    return {nid: Reproduced(float(tc[j]), note=(
        f"the BR curve (Eq. 14, C = 0.87 G_e) at (M^2/(R U0))^(1/5) = {xr_[j]:.3g} "
        f"(balls {100 * float(fig4['ball_diameter'].min()):g}-"
        f"{100 * float(fig4['ball_diameter'].max()):g} cm at 0.03-1.7 m/s): "
        f"{1e3 * tc[0]:.3g}-{1e3 * tc[1]:.3g} ms"))
        for j, nid in enumerate(("southern_t_i_min", "southern_t_i_max"))}


def replication_table(paper: dict[str, PaperNumber],
                      reproduced: dict[str, Reproduced]) -> pd.DataFrame:
    """One row per printed number, in the order of ``paper``; every id must be reproduced."""
    import pandas as pd

    missing = [k for k in paper if k not in reproduced]
    if missing:
        raise KeyError(f"no recomputed value for {missing}")
    rows = []
    for nid, num in paper.items():
        rep = reproduced[nid]
        lo, hi = rep.interval
        rng = f" [range {lo:.4g} to {hi:.4g}]" if hi > lo else ""
        notes = [n for n in (rep.note + rng, num.note) if n]
        if num.rule == "misprint":
            notes.append(f"printed {num.printed_formula} = {num.value:.6g}, corrected "
                         f"{num.corrected_formula} = {num.corrected_value:.6g}")
        rows.append({
            "id": nid, "quantity": num.quantity, "paper_value": num.value,
            "reproduced_value": rep.value, "unit": num.unit,
            "rel_diff": rep.value / num.value - 1.0,
            "verdict": verdict(num, rep) if rep.verdict is None else rep.verdict,
            "note": "; ".join(notes),
        })
    return pd.DataFrame(rows, columns=list(COLUMNS))


#: rows from beyond-the-paper stages that test an assertion of the paper (results/models):
#: that (7) applies (approx7), and the BR (T, q, C) refitted through the full model (br_full)
EXTRA_ROW_IDS = ("approx7.K.max_over_range", "approx7.K.max_over_range.other_dashpot",
                 *(f"br_full.{p}.{r}" for r in ("kept", "dropped")
                   for p in ("T", "q", "C_over_G_e")),
                 # the BR spectrum by the Prony inversion through the full model (issue 23)
                 *(f"br_prony.{p}.{t}" for t in ("1.52ms", "10ms") for p in ("G_i", "eta_i")))


def with_extra_rows(df: pd.DataFrame, extra: pd.DataFrame) -> pd.DataFrame:
    """Append the rows of ``extra`` named in EXTRA_ROW_IDS: assertions the paper makes in words
    (e.g. that approximation (7) applies) and its BR (T, q, C) refitted through the full
    model, judged by another stage by the ``tolerance`` rule."""
    import pandas as pd

    rows = extra[extra["id"].isin(EXTRA_ROW_IDS)]
    missing = set(EXTRA_ROW_IDS) - set(rows["id"])
    if missing:
        raise KeyError(f"extra rows missing: {sorted(missing)}")
    bad = set(rows["verdict"]) - set(VERDICTS)
    if bad:
        raise ValueError(f"extra rows with verdicts outside {VERDICTS}: {sorted(bad)}")
    return pd.concat([df, rows[list(COLUMNS)]], ignore_index=True)


RULES_TEXT = """\
Verdict rules (viscoimpact.replication):

* **digits** — a number printed with k significant digits (an integer's trailing zeros are not
  significant: "50" has one) *agrees* if the recomputed value rounds to it at k digits. A value
  recomputed as a range (from a printed range of inputs, or over several spheres) agrees if some
  value in the range does.
* **order** — a bare power of ten ("≈10^3", "∼10^8") is an order-of-magnitude claim: it *agrees*
  if |log10(recomputed/printed)| <= 1/2 (for a range: somewhere in it).
* **upper_bound** — "<= b" *agrees* if the largest recomputed value, rounded to the digits of b,
  does not exceed b.
* **formula** — a closed form printed without a number *agrees* if the recomputed value is within
  a relative 1e-8 of it.
* **misprint** — the recomputed value is compared with the printed and the corrected expression:
  *agrees* with the printed one, *corrected* if it matches only the corrected one.
* **tolerance** — a row from a beyond-the-paper stage (ids approx7.*, br_full.*: the paper's
  assertion that approximation (7) applies, and its BR T, q, C refitted through the full model)
  *agrees* if |rel_diff| <= the stage's configured tolerance (hereditary.tolerance,
  br_full.tolerance), stated in its note.

Anything else *differs*. rel_diff = recomputed/printed - 1.
"""


def _printed_cell(num: PaperNumber) -> str:
    """The paper's value at its printed precision: 3.460, 0.02, 50, 1.1e3, 2e-5, 1e-4."""
    x = num.value
    if num.rule in ("digits", "upper_bound"):
        e = math.floor(math.log10(abs(x)))
        if 1e-3 <= abs(x) < 1e3:
            return f"{x:.{max(0, num.digits - 1 - e)}f}"
        return f"{x / 10.0**e:.{num.digits - 1}f}e{e}"
    if num.rule == "order":
        return f"1e{round(math.log10(x))}"
    return f"{x:.10g}"


def to_markdown(df: pd.DataFrame, paper: dict[str, PaperNumber]) -> str:
    """results/replication.md: the rules, the table (paper values at their printed precision),
    and the sentence of each number."""
    def cell(x, d: int = 4) -> str:
        if isinstance(x, float):
            return f"{x:.{d}g}"
        return str(x).replace("|", "\\|")

    counts = df["verdict"].value_counts()
    summary = ", ".join(f"{counts.get(v, 0)} {v}" for v in VERDICTS)
    lines = ["# Replication table", "",
             "Each number the paper prints that the pipeline recomputes, generated from the "
             "pipeline's results files (results/fig2, results/fig3, results/fig4, "
             "results/models) by rule "
             "`replication` (also results/replication.csv).", "",
             f"{len(df)} numbers: {summary}.", "", RULES_TEXT,
             "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for _, row in df.iterrows():
        num = paper.get(row["id"])
        printed = _printed_cell(num) if num is not None else "(assertion, see note)"
        cells = [cell(row["id"]), cell(row["quantity"]), printed,
                 cell(row["reproduced_value"], 6), cell(row["unit"]), cell(row["rel_diff"], 3),
                 cell(row["verdict"]), cell(row["note"])]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "## Sentences", ""]
    for nid, num in paper.items():
        lines.append(f"* `{nid}` (printed `{num.printed}`): {num.source}")
    return "\n".join(lines) + "\n"
