"""Bring your own impact data: read ball-drop measurements and invert them as the paper does for BR.

A user's CSV lists impacts of rigid (steel) balls on a flat polymer specimen, one per row::

    ball_diameter_m, ball_density_kg_m3, speed_m_s, contact_time_s, K      (or e instead of K)

``K`` is the energy restitution coefficient (the paper's K), ``e`` the velocity ratio; K = e^2.
:func:`read_impacts` rejects malformed files naming file, line and column.

The inversion (:func:`invert_impacts`) uses the user's numbers alone:

1. beta_i of each impact from K_i through the universal curve K(beta) (Fig. 2): s_i = s(K_i) by
   root-finding on ``universal.k_of_s`` in ln s, beta_i = s_i / tau_i(1, s_i);
2. the law beta = (T/t_i)^q by linear least squares of ln beta_i on ln t_i (Fig. 4b), standard
   errors from the covariance matrix, the delta method for T;
3. G_i(t_i) of each impact from Eq. (14) and the measured t_i: with g1^{3/5} beta/g2 =
   1/tau_i(1, s),  G_i = (3(1-nu)/8) [X tau_i(1, s_i)/t_i]^{5/2},  X = (M^2/(R U0))^{1/5},
   M and R the ball's mass and radius; eta_i = beta_i G_i t_i;
4. the constant C of Eq. (10) (derived exponent (1-q)/q, see :mod:`viscoimpact.spectrum`) from
   the G_i: ln C = mean_i [ln G_i - ((1-q)/q) ln(1 + (T/t_i)^q)] at the fitted T, q (least
   squares in ln G with only the offset free, :func:`fit_constant`);
   H(t_i) = (1-q) G_i/(1 + (t_i/T)^q), Eq. (10).

:func:`forward_impacts` is the forward model (the solver itself, not the interpolant): for a
ball and speed it finds the self-consistent t_i of Eq. (14) with G_i(t_i) = C (1+beta)^{(1-q)/q}.
:func:`br_synthetic_rows` uses it to generate the shipped example data/examples/br_synthetic.csv
from the paper's BR spectrum (synthetic, flagged so).
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.optimize import brentq
from scipy.stats import t as student_t

from . import __version__, universal
from .curve import PAPER
from .materials import DATA_DIR, load_materials, quantity
from .model import DEFAULT_RTOL, S_MAX, solve_impact
from .scales import HERTZ_TAU_I, eq14_mass_speed, mass_speed_variable, sphere_mass
from .spectrum import beta_power_law, effective_viscosity, relaxation_modulus, spectrum

#: columns every file needs, in SI units
REQUIRED_COLUMNS = ("ball_diameter_m", "ball_density_kg_m3", "speed_m_s", "contact_time_s")
#: at least one of these: K the energy restitution, e the velocity ratio (K = e^2)
RESTITUTION_COLUMNS = ("K", "e")
#: optional: true/false per row, true for generated (not measured) impacts
OPTIONAL_COLUMNS = ("synthetic",)
ALLOWED_COLUMNS = (*REQUIRED_COLUMNS, *RESTITUTION_COLUMNS, *OPTIONAL_COLUMNS)
#: the fit beta = (T/t_i)^q needs this many distinct contact times among impacts with K < 1
MIN_DISTINCT_TIMES = 3
#: safe identifier for a measurement's name (it becomes a directory and a wildcard value)
NAME_PATTERN = r"[A-Za-z][A-Za-z0-9_]*"

EXAMPLES_DIR = DATA_DIR / "examples"
BR_SYNTHETIC_CSV = EXAMPLES_DIR / "br_synthetic.csv"

EQUATIONS = (
    "universal curve K(beta) of Eqs. (8)-(9) inverted for beta_i; beta = (T/t_i)^q (Fig. 4b); "
    "Eq. (14) solved for G_i; eta_i = beta G_i t_i; Eq. (10) with the derived exponent (1-q)/q"
)
SOLVER_NOTE = (
    "K(s) and tau_i(1, s) from viscoimpact.universal (piecewise Chebyshev interpolant of "
    "viscoimpact.solve_impact, relative error <= 1e-11 on s in [1e-6, 1e6], the solver "
    "outside); s(K) by Brent's method in ln s to |d ln s| <= 1e-13"
)


class MeasurementsError(ValueError):
    """A malformed impact file or measurements config entry."""


# ---------------------------------------------------------------------------------------------
# reader


@dataclass(frozen=True)
class Impacts:
    """Impacts read from a CSV, one entry per data row; all SI."""

    path: str
    line: np.ndarray
    ball_diameter_m: np.ndarray
    ball_density_kg_m3: np.ndarray
    speed_m_s: np.ndarray
    contact_time_s: np.ndarray
    K: np.ndarray
    #: which column K came from: "K", "e" (K = e^2) or "K,e" (both, checked consistent)
    restitution_source: str
    synthetic: np.ndarray

    @property
    def n(self) -> int:
        return int(self.K.size)

    @property
    def ball_radius_m(self) -> np.ndarray:
        return 0.5 * self.ball_diameter_m

    @property
    def ball_mass_kg(self) -> np.ndarray:
        return sphere_mass(self.ball_radius_m, self.ball_density_kg_m3)

    @property
    def mass_speed(self) -> np.ndarray:
        """X = (M^2/(R U0))^{1/5} of Eq. (14) and Fig. 4a."""
        return mass_speed_variable(self.ball_mass_kg, self.ball_radius_m, self.speed_m_s)


def _half_unit(text: str) -> float:
    """Half a unit in the last printed digit of a number (its rounding resolution)."""
    mant, _, exp = text.strip().lower().partition("e")
    dec = len(mant.split(".", 1)[1]) if "." in mant else 0
    try:
        e = int(exp) if exp else 0
    except ValueError:
        e = 0
    return 0.5 * 10.0 ** (e - dec)


def _where(path: Path, line: int, col: str) -> str:
    return f"{path}:{line}: column '{col}'"


def _number(path: Path, line: int, col: str, text: str) -> float:
    if not text:
        raise MeasurementsError(f"{_where(path, line, col)}: empty cell")
    try:
        x = float(text)
    except ValueError:
        raise MeasurementsError(f"{_where(path, line, col)}: not a number: {text!r}") from None
    if not math.isfinite(x):
        raise MeasurementsError(f"{_where(path, line, col)}: must be finite; got {text!r}")
    return x


def _positive(path: Path, line: int, col: str, text: str) -> float:
    x = _number(path, line, col, text)
    if not x > 0:
        raise MeasurementsError(f"{_where(path, line, col)}: must be > 0; got {text!r}")
    return x


def _ratio(path: Path, line: int, col: str, text: str) -> float:
    x = _number(path, line, col, text)
    if not 0 < x <= 1:
        what = "the energy ratio K" if col == "K" else "the velocity ratio e"
        hint = f" (a percentage? write {x / 100:g})" if 1 < x <= 100 else ""
        raise MeasurementsError(
            f"{_where(path, line, col)}: {what} must lie in (0, 1]; got {text!r}{hint}"
        )
    return x


def _rows(path: Path) -> list[tuple[int, list[str]]]:
    """(first physical line, fields) of every row that is not blank or a '#' comment."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as err:
        raise MeasurementsError(
            f"{path}: not UTF-8 text ({err.reason} at byte {err.start})"
        ) from None
    reader = csv.reader(io.StringIO(text, newline=""))
    out = []
    line = 1
    try:
        for row in reader:
            start, line = line, reader.line_num + 1
            if not row or all(not f.strip() for f in row) or row[0].lstrip().startswith("#"):
                continue
            out.append((start, [f.strip() for f in row]))
    except csv.Error as err:
        raise MeasurementsError(f"{path}:{reader.line_num}: not valid CSV: {err}") from None
    return out


def _header(path: Path, line: int, header: list[str]) -> dict[str, int]:
    seen: dict[str, int] = {}
    for j, h in enumerate(header):
        if not h:
            raise MeasurementsError(f"{path}:{line}: header field {j + 1} is empty")
        if h in seen:
            raise MeasurementsError(
                f"{path}:{line}: column '{h}' appears twice in the header "
                f"(fields {seen[h] + 1} and {j + 1})"
            )
        seen[h] = j
    unknown = [h for h in header if h not in ALLOWED_COLUMNS]
    if unknown:
        raise MeasurementsError(
            f"{path}:{line}: column '{unknown[0]}': unknown column; allowed: "
            f"{', '.join(ALLOWED_COLUMNS)} (SI units)"
        )
    missing = [c for c in REQUIRED_COLUMNS if c not in seen]
    if missing:
        raise MeasurementsError(
            f"{path}:{line}: column '{missing[0]}': missing from the header; required: "
            f"{', '.join(REQUIRED_COLUMNS)} and K or e"
        )
    if not any(c in seen for c in RESTITUTION_COLUMNS):
        raise MeasurementsError(
            f"{path}:{line}: column 'K': missing from the header; give K (energy restitution) "
            "or e (velocity ratio, K = e^2)"
        )
    return seen


def _restitution(path: Path, line: int, f: dict[str, str]) -> float:
    has_k, has_e = bool(f.get("K")), bool(f.get("e"))
    if not has_k and not has_e:
        if "K" in f and "e" in f:
            raise MeasurementsError(f"{path}:{line}: columns 'K' and 'e': both cells empty")
        raise MeasurementsError(f"{_where(path, line, 'K' if 'K' in f else 'e')}: empty cell")
    K = _ratio(path, line, "K", f["K"]) if has_k else None
    e = _ratio(path, line, "e", f["e"]) if has_e else None
    if K is not None and e is not None:
        tol = 2.0 * e * _half_unit(f["e"]) + _half_unit(f["K"]) + 1e-12
        if abs(K - e * e) > tol:
            raise MeasurementsError(
                f"{path}:{line}: columns 'K' and 'e' disagree: K = {f['K']} but e^2 = "
                f"{e * e:.6g} (K = e^2 to within the printed digits, +-{tol:.2g})"
            )
    return K if K is not None else e * e


def read_impacts(path: str | Path) -> Impacts:
    """Read and check an impact CSV (columns in any order, '#' comment lines allowed).

    Raises :class:`MeasurementsError` naming the file, the line and the column on: a missing,
    unknown, empty or duplicated header column; a row with the wrong number of fields; an
    empty, non-numeric or non-finite cell; a non-positive diameter, density, speed or time;
    K or e outside (0, 1]; K and e both given but K != e^2 beyond their printed digits; an
    empty or header-only file; fewer than MIN_DISTINCT_TIMES distinct contact times with K < 1.
    """
    p = Path(path)
    if not p.is_file():
        raise MeasurementsError(f"{p}: no such file")
    rows = _rows(p)
    if not rows:
        raise MeasurementsError(f"{p}: empty file (no header)")
    hline, header = rows[0]
    idx = _header(p, hline, header)
    cols: dict[str, list] = {c: [] for c in (*REQUIRED_COLUMNS, "K", "synthetic", "line")}
    for line, row in rows[1:]:
        if len(row) != len(header):
            raise MeasurementsError(
                f"{p}:{line}: expected {len(header)} fields as in the header (line {hline}), "
                f"got {len(row)}"
            )
        f = {c: row[j] for c, j in idx.items()}
        for c in REQUIRED_COLUMNS:
            cols[c].append(_positive(p, line, c, f[c]))
        cols["K"].append(_restitution(p, line, f))
        flag = f.get("synthetic", "false").lower()
        if flag not in ("true", "false"):
            raise MeasurementsError(
                f"{_where(p, line, 'synthetic')}: must be true or false; got {f['synthetic']!r}"
            )
        cols["synthetic"].append(flag == "true")
        cols["line"].append(line)
    if not cols["line"]:
        raise MeasurementsError(f"{p}:{hline}: header only, no data rows")
    K = np.asarray(cols["K"], float)
    t = np.asarray(cols["contact_time_s"], float)
    distinct = np.unique(t[K < 1.0])
    if distinct.size < MIN_DISTINCT_TIMES:
        lines = cols["line"]
        raise MeasurementsError(
            f"{p}:{lines[0]}-{lines[-1]}: column 'contact_time_s': the fit beta = (T/t_i)^q "
            f"needs impacts at >= {MIN_DISTINCT_TIMES} distinct contact times with K < 1; "
            f"got {distinct.size}"
        )
    src = ",".join(c for c in RESTITUTION_COLUMNS if c in idx)
    return Impacts(
        path=str(p), line=np.asarray(cols["line"], dtype=np.int64),
        **{c: np.asarray(cols[c], float) for c in REQUIRED_COLUMNS},
        K=K, restitution_source=src, synthetic=np.asarray(cols["synthetic"], dtype=bool),
    )


def check_entries(entries: Sequence[Mapping], key: str = "measurements") -> list[dict]:
    """Check the config's measurement entries beyond the schema: each name a safe identifier
    and unique, each file present and well-formed (:func:`read_impacts`).  Raises
    :class:`MeasurementsError` naming the config key; returns the entries as dicts."""
    names: dict[str, int] = {}
    out = []
    for i, e in enumerate(entries):
        where = f"{key}[{i}]"
        name = e.get("name")
        if not (isinstance(name, str) and re.fullmatch(NAME_PATTERN, name)):
            raise MeasurementsError(
                f"{where}.name: must match {NAME_PATTERN} (letters, digits, _); got {name!r}"
            )
        if name in names:
            raise MeasurementsError(
                f"{where}.name: {name!r} is already the name of {key}[{names[name]}]"
            )
        names[name] = i
        path = Path(e["file"])
        if not path.is_file():
            raise MeasurementsError(
                f"{where}.file: no such file: {path} (relative paths are relative to the "
                f"working directory {Path.cwd()})"
            )
        try:
            read_impacts(path)
        except MeasurementsError as err:
            raise MeasurementsError(f"{where} ({name}): {err}") from None
        out.append(dict(e))
    return out


# ---------------------------------------------------------------------------------------------
# inversion


def _s_of_k_scalar(K: float) -> float:
    if K == 1.0:
        return 0.0
    target = math.log(K)

    def f(x: float) -> float:
        return float(np.log(universal.k_of_s(np.array([math.exp(x)]))[0])) - target

    lo, hi = math.log(universal.S_RANGE[0]), math.log(universal.S_RANGE[1])
    while f(lo) < 0:  # K closer to 1 than K(1e-6): go left (the solver serves there)
        hi, lo = lo, lo - 4.0
    while f(hi) > 0:
        if hi > math.log(S_MAX) - 4.0:
            raise ValueError(f"K = {K!r} is below K(s = {S_MAX:g}) of the universal curve")
        lo, hi = hi, hi + 4.0
    return math.exp(brentq(f, lo, hi, xtol=1e-13, rtol=4 * np.finfo(float).eps))


def _s_of_k(K) -> np.ndarray:
    """s with K(1, s) = K on the universal curve (K falls from 1 at s = 0 to 0): Brent's
    method on ln universal.k_of_s in ln s.  Private: the lead may swap in universal.s_of_k."""
    k = np.asarray(K, float)
    if np.any(~np.isfinite(k) | (k <= 0) | (k > 1)):
        raise ValueError("K must lie in (0, 1]")
    return np.vectorize(_s_of_k_scalar, otypes=[float])(k)


def modulus_from_duration(tau_i_1s, t_i, X, nu) -> np.ndarray:
    """G_i from Eq. (14) and the measured t_i: (3(1-nu)/8) [X tau_i(1, s)/t_i]^{5/2}."""
    return (3.0 * (1.0 - np.asarray(nu, float)) / 8.0
            * (np.asarray(X, float) * np.asarray(tau_i_1s, float)
               / np.asarray(t_i, float)) ** 2.5)


@dataclass(frozen=True)
class BetaFit:
    """beta = (T/t_i)^q fitted as ln beta = a + b ln t_i (b = -q, a = q ln T) by least squares.

    ``cov_ab`` is the covariance of (a, b) from the residual variance with ``dof = n - 2``;
    ``cov`` that of (ln T, q) by the delta method (Jacobian of ln T = -a/b, q = -b);
    ``T_stderr = T sqrt(cov[0, 0])``, ``q_stderr = sqrt(cov[1, 1])``.
    """

    T: float
    q: float
    T_stderr: float
    q_stderr: float
    a: float
    b: float
    cov_ab: np.ndarray
    cov: np.ndarray
    residual_sd: float
    n: int
    dof: int

    def beta(self, t) -> np.ndarray:
        return beta_power_law(t, self.T, self.q)

    def ln_beta_stderr(self, t) -> np.ndarray:
        """Standard error of the fitted ln beta at t (of the mean, not of a new impact)."""
        x = np.log(np.asarray(t, float))
        c = self.cov_ab
        return np.sqrt(np.maximum(c[0, 0] + 2 * x * c[0, 1] + x * x * c[1, 1], 0.0))


def fit_beta_law(t, beta) -> BetaFit:
    """Least squares of ln beta on ln t_i (Fig. 4b's power law), with standard errors."""
    x = np.log(np.asarray(t, float))
    y = np.log(np.asarray(beta, float))
    n = x.size
    if np.unique(x).size < MIN_DISTINCT_TIMES:
        raise ValueError(f"need >= {MIN_DISTINCT_TIMES} distinct t_i; got {np.unique(x).size}")
    xm, ym = x.mean(), y.mean()
    sxx = float(np.sum((x - xm) ** 2))
    b = float(np.sum((x - xm) * (y - ym)) / sxx)
    a = float(ym - b * xm)
    dof = n - 2
    rss = float(np.sum((y - a - b * x) ** 2))
    s2 = rss / dof
    cov_ab = s2 * np.array([[1.0 / n + xm * xm / sxx, -xm / sxx], [-xm / sxx, 1.0 / sxx]])
    q = -b
    lnT = -a / b
    J = np.array([[-1.0 / b, a / b**2], [0.0, -1.0]])
    cov = J @ cov_ab @ J.T
    T = math.exp(lnT)
    return BetaFit(T=T, q=q, T_stderr=T * math.sqrt(cov[0, 0]), q_stderr=math.sqrt(cov[1, 1]),
                   a=a, b=b, cov_ab=cov_ab, cov=cov, residual_sd=math.sqrt(s2), n=n, dof=dof)


def _check_q(q: float, q_se: float) -> None:
    if not 0 < q < 1:
        raise MeasurementsError(
            f"the fit gives q = {q:.4g} +- {q_se:.2g}: Eq. (10) needs 0 < q < 1 (beta falling "
            "with t_i, a positive spectrum H); these impacts do not follow the BR-type law"
        )


def _log_law(t, T, q) -> np.ndarray:
    """ln(G_i/C) = ((1-q)/q) ln(1 + (T/t_i)^q)."""
    return (1.0 - q) / q * np.log1p(beta_power_law(t, T, q))


def fit_constant(t, beta, G, fit: BetaFit) -> tuple[float, float]:
    """C of Eq. (10) from G_i(t_i): ln C = mean of r_i = ln G_i - ((1-q)/q) ln(1 + (T/t_i)^q)
    over the impacts of the beta fit, and its standard error.

    Linearised about the fit: var(ln C) = s_r^2/n + g' Cov(a, b) g + 2 s_er g_a / n, with g the
    gradient of mean(r) in (a, b), s_r^2 the variance of r_i and s_er the covariance of r_i
    with the residuals of ln beta (both come from the same K_i and t_i)."""
    t = np.asarray(t, float)
    r = np.log(np.asarray(G, float)) - _log_law(t, fit.T, fit.q)
    eps = np.log(np.asarray(beta, float)) - fit.a - fit.b * np.log(t)
    n = r.size
    lnC = float(r.mean())
    q = fit.q
    bt = beta_power_law(t, fit.T, q)
    w = bt / (1.0 + bt)
    # gradient of mean(r) in (ln T, q), then in (a, b) through ln T = -a/b, q = -b
    g_lq = np.array([-float(np.mean((1.0 - q) * w)),
                     float(np.mean(np.log1p(bt) / q**2 - (1.0 - q) / q * np.log(fit.T / t) * w))])
    J = np.array([[-1.0 / fit.b, fit.a / fit.b**2], [0.0, -1.0]])
    g = J.T @ g_lq
    s_rr = float(np.sum((r - lnC) ** 2)) / (n - 1)
    s_er = float(np.sum(eps * (r - lnC))) / fit.dof
    var = s_rr / n + float(g @ fit.cov_ab @ g) + 2.0 * s_er * g[0] / n
    C = math.exp(lnC)
    return C, C * math.sqrt(max(var, 0.0))


@dataclass(frozen=True)
class Inversion:
    """Per-impact results of :func:`invert_impacts` and the fitted law."""

    s: np.ndarray
    tau_i_1s: np.ndarray
    beta: np.ndarray
    G_i: np.ndarray
    eta_i: np.ndarray
    in_fit: np.ndarray
    fit: BetaFit
    C: float
    C_stderr: float


def invert_impacts(imp: Impacts, nu: float) -> Inversion:
    """beta_i, G_i, eta_i of each impact and the fitted T, q, C (steps 1-4 of the module doc).

    Impacts with K = 1 (beta = 0) are elastic: their G_i (Hertz, tau_i(1, 0)) is reported, but
    they enter neither the log fit of beta nor that of C."""
    s = _s_of_k(imp.K)
    elastic = s == 0.0
    tau = np.where(elastic, HERTZ_TAU_I, universal.tau_i_of_s(np.where(elastic, 1.0, s)))
    beta = s / tau
    G = modulus_from_duration(tau, imp.contact_time_s, imp.mass_speed, nu)
    in_fit = ~elastic
    fit = fit_beta_law(imp.contact_time_s[in_fit], beta[in_fit])
    _check_q(fit.q, fit.q_stderr)
    t = imp.contact_time_s
    C, C_se = fit_constant(t[in_fit], beta[in_fit], G[in_fit], fit)
    return Inversion(s=s, tau_i_1s=tau, beta=beta, G_i=G, eta_i=beta * G * imp.contact_time_s,
                     in_fit=in_fit, fit=fit, C=C, C_stderr=C_se)


def law_mass_speed(t, T, q, C, nu) -> np.ndarray:
    """X = (M^2/(R U0))^{1/5} of Eq. (14) giving duration t on the law (T, q, C) (Fig. 4a)."""
    b = beta_power_law(t, T, q)
    tau = universal.tau_i_of_s(universal.s_of_beta(b))
    return eq14_mass_speed(tau, relaxation_modulus(t, T, q, C), t, nu)


#: defaults of the config's materials.poisson_ratio_rubber and materials.density_steel, which
#: the paper does not give (reasons in workflow/schemas/materials.schema.yaml)
NU_RUBBER = 0.5
RHO_STEEL = 7.8e3


def paper_br_law(data: dict | None = None, nu: float = NU_RUBBER) -> dict[str, float]:
    """The paper's BR spectrum: T, q (Fig. 4b), C = 0.87 G_e with G_e = E/(2(1+nu)) the shear
    minute modulus (E = 1.4e6 Pa tensile, nu = 0.5: G_e = E/3; see viscoimpact.spectrum)."""
    d = data if data is not None else load_materials()
    Ge = float(quantity(d, "materials.BR.tensile_modulus_minute")) / (2.0 * (1.0 + nu))
    return {"T": float(quantity(d, "materials.BR.beta_T")),
            "q": float(quantity(d, "materials.BR.beta_q")),
            "C": float(quantity(d, "materials.BR.C_over_Ge")) * Ge, "nu": nu, "G_e": Ge}


def _v(dim: str, data, long_name: str, units: str, **extra) -> tuple:
    return (dim, np.asarray(data), {"long_name": long_name, "units": units, **extra})


def time_grid(t, n: int, pad: float = 1.5) -> np.ndarray:
    """Log-spaced grid over [min t / pad, max t * pad]."""
    t = np.asarray(t, float)
    return np.geomspace(t.min() / pad, t.max() * pad, int(n))


def spectrum_dataset(imp: Impacts, nu: float, n_grid: int = 200, paper: dict | None = None,
                     name: str | None = None) -> xr.Dataset:
    """The inversion of ``imp`` as a Dataset: per impact (dim ``impact``), the fitted law and the
    paper's BR law on a t_i grid (dim ``t_i``); fitted T, q, C with standard errors as attrs."""
    inv = invert_impacts(imp, nu)
    fit = inv.fit
    T, q, C = fit.T, fit.q, inv.C
    br = paper if paper is not None else paper_br_law()
    t = imp.contact_time_s
    tg = time_grid(t, n_grid)
    half = float(student_t.ppf(0.975, fit.dof)) * fit.ln_beta_stderr(tg)
    bfit_i = fit.beta(t)
    imp_vars = {
        "line": _v("impact", imp.line, "line of the impact in the input file", "1"),
        "ball_diameter": _v("impact", imp.ball_diameter_m, "ball diameter", "m"),
        "ball_density": _v("impact", imp.ball_density_kg_m3, "ball density", "kg m-3"),
        "ball_mass": _v("impact", imp.ball_mass_kg, "ball mass M", "kg"),
        "speed": _v("impact", imp.speed_m_s, "impact speed U0", "m s-1"),
        "contact_time": _v("impact", t, "measured contact time t_i", "s"),
        "K": _v("impact", imp.K, "measured restitution coefficient K (energy ratio)", "1",
                source_column=imp.restitution_source),
        "mass_speed": _v("impact", imp.mass_speed, "X = (M^2/(R U0))^(1/5), Eq. (14)",
                         "kg2/5 s1/5 m-2/5"),
        "synthetic": _v("impact", imp.synthetic.astype(np.int8),
                        "1 if the impact is generated, not measured", "1"),
        "s": _v("impact", inv.s, "similarity parameter s with K(1, s) = K", "1"),
        "tau_i_1s": _v("impact", inv.tau_i_1s, "dimensionless duration tau_i(1, s)", "1"),
        "beta": _v("impact", inv.beta, "beta_i = eta_i/(G_i t_i) from K via K(beta)", "1"),
        "in_fit": _v("impact", inv.in_fit.astype(np.int8),
                     "1 if the impact enters the fit of beta (K < 1)", "1"),
        "G_i": _v("impact", inv.G_i, "effective modulus G_i(t_i) from Eq. (14)", "Pa"),
        "eta_i": _v("impact", inv.eta_i, "effective viscosity eta_i = beta G_i t_i", "Pa s"),
        "beta_fit": _v("impact", bfit_i, "fitted beta = (T/t_i)^q at t_i", "1"),
        "G_fit": _v("impact", relaxation_modulus(t, T, q, C), "fitted G_i, Eq. (10)", "Pa"),
        "H_fit": _v("impact", spectrum(t, T, q, C), "fitted spectrum H(t_i), Eq. (10)", "Pa"),
        "K_fit": _v("impact", universal.k_of_beta(bfit_i), "K(beta) of the fitted beta", "1"),
    }
    grid_vars = {
        "beta_law": _v("t_i", fit.beta(tg), "fitted beta = (T/t_i)^q", "1"),
        "beta_law_lo": _v("t_i", fit.beta(tg) * np.exp(-half),
                          "95 % confidence band of the fitted beta, lower (covariance)", "1"),
        "beta_law_hi": _v("t_i", fit.beta(tg) * np.exp(half),
                          "95 % confidence band of the fitted beta, upper (covariance)", "1"),
        "G_law": _v("t_i", relaxation_modulus(tg, T, q, C), "fitted G_i(t_i), Eq. (10)", "Pa"),
        "eta_law": _v("t_i", effective_viscosity(tg, T, q, C), "fitted eta_i(t_i), Eq. (10)",
                      "Pa s"),
        "H_law": _v("t_i", spectrum(tg, T, q, C), "fitted spectrum H(t_i), Eq. (10)", "Pa"),
        "K_law": _v("t_i", universal.k_of_beta(fit.beta(tg)), "K(beta(t_i)) of the fit", "1"),
        "mass_speed_law": _v("t_i", law_mass_speed(tg, T, q, C, nu),
                             "X = (M^2/(R U0))^(1/5) giving t_i on the fitted law, Eq. (14)",
                             "kg2/5 s1/5 m-2/5"),
    }
    bT, bq, bC, bnu = br["T"], br["q"], br["C"], br["nu"]
    bb = beta_power_law(tg, bT, bq)
    paper_vars = {
        "beta_paper": _v("t_i", bb, "paper's BR beta = (T/t_i)^q, T = 1.517e-3 s, q = 0.362",
                         "1"),
        "G_paper": _v("t_i", relaxation_modulus(tg, bT, bq, bC), "paper's BR G_i, Eq. (10)",
                      "Pa", C_Pa=bC),
        "eta_paper": _v("t_i", effective_viscosity(tg, bT, bq, bC), "paper's BR eta_i, Eq. (10)",
                        "Pa s"),
        "H_paper": _v("t_i", spectrum(tg, bT, bq, bC), "paper's BR H(t_i), Eq. (10)", "Pa"),
        "K_paper": _v("t_i", universal.k_of_beta(bb), "paper's BR K(beta(t_i))", "1"),
        "mass_speed_paper": _v("t_i", law_mass_speed(tg, bT, bq, bC, bnu),
                               "X giving t_i on the paper's BR law, Eq. (14)",
                               "kg2/5 s1/5 m-2/5"),
    }
    synthetic = "all" if imp.synthetic.all() else ("some" if imp.synthetic.any() else "none")
    ds = xr.Dataset(
        {**imp_vars, **grid_vars, **paper_vars},
        coords={
            "impact": ("impact", np.arange(imp.n), {"long_name": "impact index", "units": "1"}),
            "t_i": ("t_i", tg, {"long_name": "contact time t_i (grid)", "units": "s"}),
        },
        attrs={
            "title": "Relaxation characteristics inverted from impact measurements",
            "measurement": name if name is not None else Path(imp.path).stem,
            "paper": PAPER,
            "equations": EQUATIONS,
            "solver": SOLVER_NOTE,
            "fit": (
                "ln beta_i = q ln T - q ln t_i by ordinary least squares over impacts with K < 1; "
                "standard errors from the covariance (residual variance, n - 2 dof), the delta "
                "method for T; ln C = mean(ln G_i - ((1-q)/q) ln(1 + (T/t_i)^q)) over the same "
                "impacts, its error linearised: scatter of the mean, (a, b) covariance and their "
                "cross term (viscoimpact.measurements.fit_constant)"
            ),
            "T_s": fit.T, "T_s_stderr": fit.T_stderr,
            "q": fit.q, "q_stderr": fit.q_stderr,
            "C_Pa": inv.C, "C_Pa_stderr": inv.C_stderr,
            "cov_lnT_q": fit.cov.ravel(),
            "residual_sd_ln_beta": fit.residual_sd,
            "n_impacts": imp.n, "n_fit": int(inv.in_fit.sum()), "dof": fit.dof,
            "poisson_ratio": float(nu),
            "source_file": str(imp.path),
            "synthetic": synthetic,
            "paper_T_s": bT, "paper_q": bq, "paper_C_Pa": bC, "paper_poisson_ratio": bnu,
            "paper_G_e_Pa": float(br.get("G_e", np.nan)),
            "package_version": __version__,
        },
    )
    return ds


# ---------------------------------------------------------------------------------------------
# bootstrap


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
            "resample impacts with replacement (numpy default_rng(seed)), refit ln beta on "
            "ln t_i (impacts with K < 1) and C; degenerate resamples (one distinct t_i) dropped"
        ),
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


# ---------------------------------------------------------------------------------------------
# forward model and synthetic data


def forward_impacts(T: float, q: float, C: float, diameter, density, speed, nu: float,
                    rtol: float = DEFAULT_RTOL) -> tuple[np.ndarray, np.ndarray]:
    """(t_i, K) of steel-ball impacts on a polymer with the law beta = (T/t)^q and G_i(t) =
    C (1 + beta)^{(1-q)/q}: the self-consistent t_i = tau_i(1, s) [3(1-nu)/(8 G_i(t_i))]^{2/5} X
    of Eq. (14), s = s(beta(t_i)), K = K(1, s).  Root in ln s of ln X(s) = ln X, with tau_i
    and K from the solver itself (not the interpolant the inversion uses)."""
    D, rho, U = np.broadcast_arrays(*(np.asarray(a, float) for a in (diameter, density, speed)))
    R = 0.5 * D
    X = mass_speed_variable(sphere_mass(R, rho), R, U)
    t_out = np.empty(D.shape)
    K_out = np.empty(D.shape)

    def state(x: float):
        r = solve_impact(1.0, math.exp(x), rtol=rtol)
        beta = math.exp(x) / float(r.tau_i)
        t = T * beta ** (-1.0 / q)
        return r, t, float(eq14_mass_speed(r.tau_i, relaxation_modulus(t, T, q, C), t, nu))

    for k in np.ndindex(D.shape):
        lnX = math.log(X[k])

        def f(x: float, lnX=lnX) -> float:
            return math.log(state(x)[2]) - lnX

        lo, hi = math.log(1e-9), math.log(1e9)
        while f(lo) < 0 and lo > -69.0:
            lo -= 4.0
        while f(hi) > 0 and hi < 69.0:
            hi += 4.0
        x = brentq(f, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps)
        r, t, _ = state(x)
        t_out[k], K_out[k] = t, float(r.K)
    return t_out, K_out


def _sig(x: float, digits: int) -> str:
    return f"{x:.{digits}g}"


def write_impacts_csv(rows: Sequence[Mapping], path: str | Path, comment: str = "",
                      digits: int = 17, columns: Sequence[str] | None = None) -> Path:
    """Write impacts in the format :func:`read_impacts` reads (``digits`` significant digits;
    17 round-trips a double exactly)."""
    cols = list(columns) if columns is not None else [
        c for c in ALLOWED_COLUMNS if c in rows[0]]
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    with open(p, "w", encoding="utf-8", newline="") as fh:
        for ln in comment.splitlines():
            fh.write(f"# {ln}\n".replace("# \n", "#\n"))
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(cols)
        for r in rows:
            w.writerow([("true" if r[c] else "false") if c == "synthetic"
                        else _sig(float(r[c]), digits) for c in cols])
    return p


#: Fig. 4b ball diameters (cm) and 5 speeds log-spaced over Southern & Thomas' 0.03-1.7 m/s
BR_SYNTHETIC_SPEEDS = (0.03, 0.0825, 0.227, 0.624, 1.7)
BR_SYNTHETIC_NOISE = {"t_rel": 0.02, "K_rel": 0.03, "seed": 1986}


def br_synthetic_rows(data: dict | None = None, noise: Mapping | None = None) -> list[dict]:
    """Synthetic impacts from the paper's BR spectrum (T = 1.517e-3 s, q = 0.362,
    C = 0.87 G_e; nu = 0.5), steel balls (7.8e3 kg/m^3) of the Fig. 4b diameters at
    BR_SYNTHETIC_SPEEDS, by :func:`forward_impacts`, then lognormal noise of relative size
    ``t_rel`` on t_i and ``K_rel`` on K (numpy default_rng(seed)); noise=False for none.
    Values are rounded to 6 significant digits."""
    d = data if data is not None else load_materials()
    br = paper_br_law(d)
    rho = RHO_STEEL
    diam = np.asarray(quantity(d, "experiments.southern_thomas_1972.ball_diameters_fig4b"))
    D, U = (a.ravel() for a in np.meshgrid(diam, np.asarray(BR_SYNTHETIC_SPEEDS),
                                           indexing="ij"))
    t, K = forward_impacts(br["T"], br["q"], br["C"], D, rho, U, br["nu"])
    if noise is not False:
        nz = dict(BR_SYNTHETIC_NOISE, **(noise or {}))
        rng = np.random.default_rng(nz["seed"])
        t = t * np.exp(nz["t_rel"] * rng.standard_normal(t.size))
        K = np.minimum(K * np.exp(nz["K_rel"] * rng.standard_normal(K.size)), 1.0)
    return [{"ball_diameter_m": float(_sig(a, 6)), "ball_density_kg_m3": rho,
             "speed_m_s": float(_sig(u, 6)), "contact_time_s": float(_sig(ti, 6)),
             "K": float(_sig(k, 6)), "synthetic": True}
            for a, u, ti, k in zip(D, U, t, K, strict=True)]


BR_SYNTHETIC_COMMENT = (
    "SYNTHETIC DATA, NOT MEASUREMENTS: impacts generated from the BR relaxation spectrum of\n"
    "Inzh.-Fiz. Zh. 51(6) 909-916 (1986): beta = (T/t_i)^q, T = 1.517e-3 s, q = 0.362,\n"
    "G_i = C (1 + beta)^((1-q)/q), C = 0.87 G_e, G_e = 1.4e6 Pa / 3, nu = 0.5; steel balls\n"
    "(7.8e3 kg/m^3) of the Fig. 4b diameters at 5 speeds 0.03-1.7 m/s; t_i and K from the\n"
    "self-consistent Eq. (14) and the solver of Eqs. (8)-(9), then 2 % (t_i) and 3 % (K)\n"
    "lognormal noise, seed 1986; 6 significant digits.\n"
    "Regenerate: python -c 'import viscoimpact.measurements as m; m.regenerate_br_synthetic_csv()'"
)


def regenerate_br_synthetic_csv(path: str | Path | None = None) -> Path:
    """Rewrite data/examples/br_synthetic.csv from :func:`br_synthetic_rows`."""
    p = Path(path) if path is not None else BR_SYNTHETIC_CSV
    return write_impacts_csv(br_synthetic_rows(), p, BR_SYNTHETIC_COMMENT, digits=6)
