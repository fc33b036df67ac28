"""Reading and checking a user's impact measurements (CSV), naming file, line and column."""

from __future__ import annotations

import csv
import hashlib
import io
import math
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..checks import DECIMAL
from ..materials import DATA_DIR
from ..scales import mass_speed_variable, sphere_mass
from ..universal import K_ELASTIC_GAP, K_MIN

#: columns every file needs, in SI units
REQUIRED_COLUMNS = ("ball_diameter_m", "ball_density_kg_m3")


#: the impact speed and restitution, in one of three forms (a file uses one):
#: measured speed with K or e; drop and rebound heights; successive bounce intervals of one
#: throw (U_n = g dt_n / 2, e_n = dt_{n+1}/dt_n)
SPEED_COLUMNS = ("speed_m_s",)
HEIGHT_COLUMNS = ("drop_height_m", "rebound_height_m")
BOUNCE_COLUMNS = ("bounce_interval_s",)


#: at least one of these with speed_m_s: K the energy restitution, e the velocity ratio
RESTITUTION_COLUMNS = ("K", "e")


#: optional: the contact time (s; a cell may be empty), true/false for generated impacts
OPTIONAL_COLUMNS = ("contact_time_s", "synthetic")


ALLOWED_COLUMNS = ("ball_diameter_m", "ball_density_kg_m3", "speed_m_s", "contact_time_s",
                   *RESTITUTION_COLUMNS, "synthetic", *HEIGHT_COLUMNS, *BOUNCE_COLUMNS)


#: standard gravity (m/s^2), the default of a measurement entry's gravity_m_s2
STANDARD_GRAVITY = 9.80665


#: the fit beta = (T/t_i)^q needs this many distinct contact times among impacts with K < 1
MIN_DISTINCT_TIMES = 3


#: safe identifier for a measurement's name (it becomes a directory and a wildcard value)
NAME_PATTERN = r"[A-Za-z][A-Za-z0-9_]*"


EXAMPLES_DIR = DATA_DIR / "examples"


BR_SYNTHETIC_CSV = EXAMPLES_DIR / "br_synthetic.csv"


#: physical range of each column (SI), checked at parse time: wide enough for any ball-drop
#: experiment (a micrometre bead to a 10 m boulder, foam to osmium, creep to ballistic speeds,
#: picoseconds to hours of contact), narrow enough that every derived quantity (mass, X of
#: Eq. 14, G_i, eta_i, C) stays a finite, nonzero double
PHYSICAL_RANGE = {
    "ball_diameter_m": (1e-6, 10.0),
    "ball_density_kg_m3": (10.0, 1e5),
    "speed_m_s": (1e-6, 1e4),
    "contact_time_s": (1e-12, 1e4),
    # raw forms: drop heights of a lab (1 um .. 1 km; U0 = sqrt(2 g h0)), flight times of
    # a bounce series (U = g dt/2 within the speed range above)
    "drop_height_m": (1e-6, 1e3),
    "rebound_height_m": (1e-9, 1e3),
    "bounce_interval_s": (1e-7, 1e3),
}


#: size limits of an impact file, checked before it is parsed (a CSV of this size parses in
#: about 2 s; a file beyond either limit is refused, naming the limit)
MAX_BYTES = 16 * 2**20
MAX_ROWS = 100_000


#: the longest excerpt of a file's content that an error message quotes
EXCERPT = 40


#: a number as the file format accepts it: ASCII digits, optional sign, point and exponent
#: (no digit-group separators such as 78_00, no other scripts' digits, no full-width forms)
_NUMBER = DECIMAL  # viscoimpact.checks: the one number syntax of the API, CLI and files
_NON_FINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity",
               "-infinity"}


#: the hint of every message about a European spreadsheet export
EXPORT_HINT = ("export the sheet as CSV with ',' between fields and '.' as the decimal mark "
               "(or replace ';' by ',' and decimal commas 0,35 by 0.35)")

#: below this in every row, K is more likely mis-scaled than measured
K_ALL_BELOW = 0.01

#: the hint of every message where percentages are a likely cause
PERCENT_HINT = ("percentages are one cause: K and e are fractions in (0, 1] (0.35, not 35 %, "
                "nor 35 % divided by 100 twice)")

_DECIMAL_COMMA = re.compile(r"^[-+]?[0-9]+,[0-9]+$")


class MeasurementsError(ValueError):
    """A malformed impact file or measurements config entry."""


class MeasurementsWarning(UserWarning):
    """A suspicious but readable impact file (exact duplicate rows)."""


def excerpt(text: str, limit: int = EXCERPT) -> str:
    """``repr`` of ``text`` cut to about ``limit`` characters: what an error may quote of a
    file (a file's content, say /proc/self/environ, must not be echoed into logs)."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} chars)"


@dataclass(frozen=True)
class Impacts:
    """Impacts read from a CSV, one entry per data row; all SI."""

    path: str
    line: np.ndarray
    ball_diameter_m: np.ndarray
    ball_density_kg_m3: np.ndarray
    speed_m_s: np.ndarray
    #: NaN where the row gives none
    contact_time_s: np.ndarray
    K: np.ndarray
    #: which column K came from: "K", "e" (K = e^2), "K,e" (both, checked consistent),
    #: "drop_height_m,rebound_height_m" (K = h1/h0) or "bounce_interval_s"
    restitution_source: str
    synthetic: np.ndarray
    #: SHA-256 (hex) of the bytes that were parsed (the provenance of the results)
    sha256: str = ""
    #: (line, line of the earlier identical row) for each exact duplicate row
    duplicates: tuple = ()
    #: where the speed came from: "speed_m_s", "drop_height_m" or "bounce_interval_s"
    speed_source: str = "speed_m_s"
    #: gravity used for heights and bounce intervals (m/s^2)
    gravity_m_s2: float = STANDARD_GRAVITY

    @property
    def has_time(self) -> np.ndarray:
        """True for the impacts with a contact time."""
        return np.isfinite(self.contact_time_s)

    @property
    def all_times(self) -> bool:
        return bool(np.all(self.has_time))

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
    if text.lower() in _NON_FINITE:
        raise MeasurementsError(f"{_where(path, line, col)}: must be finite; got {excerpt(text)}")
    if not _NUMBER.fullmatch(text):
        hint = (f" (a decimal comma: write {text.replace(',', '.')}; {EXPORT_HINT})"
                if _DECIMAL_COMMA.match(text) else
                " (write ASCII digits with an optional sign, decimal point and exponent, as "
                "0.016 or 1.6e-2)")
        raise MeasurementsError(
            f"{_where(path, line, col)}: not a number: {excerpt(text)}{hint}")
    x = float(text)
    if not math.isfinite(x):
        raise MeasurementsError(f"{_where(path, line, col)}: must be finite; got {excerpt(text)}")
    return x


def _positive(path: Path, line: int, col: str, text: str) -> float:
    x = _number(path, line, col, text)
    if not x > 0:
        raise MeasurementsError(f"{_where(path, line, col)}: must be > 0; got {excerpt(text)}")
    lo, hi = PHYSICAL_RANGE[col]
    if not lo <= x <= hi:
        raise MeasurementsError(
            f"{_where(path, line, col)}: must lie in [{lo:g}, {hi:g}] (the physical range "
            f"the inversion accepts, SI units); got {excerpt(text)}")
    return x


def _ratio(path: Path, line: int, col: str, text: str) -> float:
    x = _number(path, line, col, text)
    if not 0 < x <= 1:
        what = "the energy ratio K" if col == "K" else "the velocity ratio e"
        hint = f" (a percentage? write {x / 100:g})" if 1 < x <= 100 else ""
        raise MeasurementsError(
            f"{_where(path, line, col)}: {what} must lie in (0, 1]; got {excerpt(text)}{hint}")
    return x


def read_bytes(path: str | Path) -> bytes:
    """The bytes of an impact file, after checking that it is a regular file (not a
    directory, FIFO, device or kernel pseudo-file such as /proc/self/environ) within
    MAX_BYTES; MeasurementsError naming the file otherwise."""
    from ..files import read_guarded

    return read_guarded(path, "CSV file", MAX_BYTES, MeasurementsError)


def _value_key(cell: str) -> float | str:
    """A cell as the duplicate check compares it: a number by its value, text as written."""
    text = cell.strip()
    return float(text) if _NUMBER.fullmatch(text) else text


def _rows(path: Path, data: bytes) -> list[tuple[int, list[str]]]:
    """(first physical line, fields) of every row that is not blank or a '#' comment."""
    try:
        text = data.decode("utf-8-sig")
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
            if len(out) > MAX_ROWS:  # the header and MAX_ROWS data rows
                raise MeasurementsError(
                    f"{path}:{start}: more than {MAX_ROWS} data rows, the limit "
                    "(viscoimpact.measurements.read.MAX_ROWS) for an impact file")
            out.append((start, [f.strip() for f in row]))
    except csv.Error as err:
        raise MeasurementsError(
            f"{path}:{reader.line_num}: not valid CSV: {excerpt(str(err), 80)}") from None
    return out


def _header(path: Path, line: int, header: list[str]) -> dict[str, int]:
    if any(";" in h for h in header):
        raise MeasurementsError(
            f"{path}:{line}: the header is separated by ';', not ',' (a spreadsheet export in a "
            f"locale with decimal commas?): {EXPORT_HINT}")
    seen: dict[str, int] = {}
    for j, h in enumerate(header):
        if not h:
            raise MeasurementsError(f"{path}:{line}: header field {j + 1} is empty")
        if h in seen:
            raise MeasurementsError(
                f"{path}:{line}: column {excerpt(h)} appears twice in the header "
                f"(fields {seen[h] + 1} and {j + 1})")
        seen[h] = j
    unknown = [h for h in header if h not in ALLOWED_COLUMNS]
    if unknown:
        raise MeasurementsError(
            f"{path}:{line}: column {excerpt(unknown[0])}: unknown column; allowed: "
            f"{', '.join(ALLOWED_COLUMNS)} (SI units)")
    missing = [c for c in REQUIRED_COLUMNS if c not in seen]
    if missing:
        raise MeasurementsError(
            f"{path}:{line}: column '{missing[0]}': missing from the header; required: "
            f"{', '.join(REQUIRED_COLUMNS)}, and speed_m_s with K or e, or drop_height_m with "
            "rebound_height_m, or bounce_interval_s")
    forms = [f for f, cols in (("speed", SPEED_COLUMNS), ("heights", HEIGHT_COLUMNS),
                               ("bounce", BOUNCE_COLUMNS)) if any(c in seen for c in cols)]
    if not forms:
        raise MeasurementsError(
            f"{path}:{line}: column 'speed_m_s': missing from the header; give speed_m_s with "
            "K or e, or drop_height_m and rebound_height_m, or bounce_interval_s")
    if len(forms) > 1:
        cols = {"speed": "speed_m_s", "heights": "drop_height_m", "bounce": "bounce_interval_s"}
        raise MeasurementsError(
            f"{path}:{line}: column '{cols[forms[1]]}': a file gives the impacts in one form; "
            f"this header has both {cols[forms[0]]} and {cols[forms[1]]}")
    form = forms[0]
    if form == "speed" and not any(c in seen for c in RESTITUTION_COLUMNS):
        raise MeasurementsError(
            f"{path}:{line}: column 'K': missing from the header; give K (energy restitution) "
            "or e (velocity ratio, K = e^2)")
    if form != "speed":
        extra = [c for c in RESTITUTION_COLUMNS if c in seen]
        if extra:
            raise MeasurementsError(
                f"{path}:{line}: column '{extra[0]}': not with "
                f"{'drop/rebound heights' if form == 'heights' else 'bounce intervals'}, "
                "which give the restitution themselves")
    if form == "heights":
        for c in HEIGHT_COLUMNS:
            if c not in seen:
                raise MeasurementsError(
                    f"{path}:{line}: column '{c}': missing from the header; drop and rebound "
                    "heights go together")
    if form == "bounce" and "contact_time_s" in seen:
        raise MeasurementsError(
            f"{path}:{line}: column 'contact_time_s': not with bounce intervals (one row per "
            "flight, not per impact)")
    seen["__form__"] = form  # type: ignore[assignment]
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
                f"{e * e:.6g} (K = e^2 to within the printed digits, +-{tol:.2g})")
    k = K if K is not None else e * e
    col = "K" if K is not None else "e"
    text = f[col]
    # the range the inversion s(K) resolves (viscoimpact.universal.K_MIN, K_ELASTIC_GAP)
    if k < K_MIN:
        raise MeasurementsError(
            f"{_where(path, line, col)}: K must be >= {K_MIN:g} (the universal curve's range "
            f"the inversion accepts); got {excerpt(text)}")
    if 1.0 - K_ELASTIC_GAP < k < 1.0:
        raise MeasurementsError(
            f"{_where(path, line, col)}: K is within {K_ELASTIC_GAP:g} of 1, closer than the "
            f"solver resolves: write 1 for an elastic impact; got {excerpt(text)}")
    return k


def _optional_time(path: Path, line: int, f: dict[str, str]) -> float:
    text = f.get("contact_time_s", "")
    return math.nan if not text else _positive(path, line, "contact_time_s", text)


def _bounces(p: Path, lines: list[int], dt: np.ndarray, D: np.ndarray, rho: np.ndarray,
             g: float) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """Impact speeds U = g dt_n/2 and K = (dt_{n+1}/dt_n)^2 of one throw's flights."""
    if dt.size < 2:
        raise MeasurementsError(
            f"{p}:{lines[0]}: column 'bounce_interval_s': one interval gives no impact; a throw"
            " needs >= 2 successive bounce intervals (impact n+1 lies between flights n and "
            "n+1)")
    for c, v in (("ball_diameter_m", D), ("ball_density_kg_m3", rho)):
        bad = np.flatnonzero(v != v[0])
        if bad.size:
            raise MeasurementsError(
                f"{_where(p, lines[bad[0]], c)}: the bounce intervals of a file are one throw "
                f"of one ball; got {v[bad[0]]:g} after {v[0]:g} on line {lines[0]}")
    for n in range(dt.size - 1):
        if dt[n + 1] > dt[n]:
            raise MeasurementsError(
                f"{_where(p, lines[n + 1], 'bounce_interval_s')}: the interval grows "
                f"({dt[n + 1]:g} s after {dt[n]:g} s on line {lines[n]}): e = dt_(n+1)/dt_n "
                "> 1 (not successive bounces of one throw?)")
    return 0.5 * g * dt[:-1], (dt[1:] / dt[:-1]) ** 2, lines[1:]


def read_impacts(path: str | Path, gravity: float = STANDARD_GRAVITY) -> Impacts:
    """Read and check an impact CSV (columns in any order, '#' comment lines allowed).

    The impacts come in one of three forms: ``speed_m_s`` with ``K`` or ``e``; drop and rebound
    heights ``drop_height_m``, ``rebound_height_m`` (U0 = sqrt(2 g h0), K = e^2 = h1/h0, no air
    drag); or the successive ``bounce_interval_s`` of one throw (free flights between impacts:
    impact n+1 at U = g dt_n/2 with e = dt_{n+1}/dt_n, no drag).  ``contact_time_s`` is
    optional, and a cell of it may be empty (that impact has no measured duration).
    ``gravity``: g in m/s^2.

    Raises :class:`MeasurementsError` naming the file, the line and the column on: a missing,
    unknown, empty or duplicated header column; two forms in one header; a row with the wrong
    number of fields; an empty, non-numeric or non-finite cell; a non-positive diameter,
    density, speed, height, interval or time; K or e outside (0, 1]; K and e both given but
    K != e^2 beyond their printed digits; a rebound height above the drop height; a growing
    bounce interval, a single interval, or a change of ball within a throw; an empty or
    header-only file; a file whose rows all have contact times but fewer than
    MIN_DISTINCT_TIMES distinct ones with K < 1.
    """
    p = Path(path)
    return parse_impacts(p, read_bytes(p), gravity)


def _parse_row(p: Path, line: int, f: Mapping[str, str], form: str, g: float,
               cols: dict[str, list]) -> None:
    """The values of one data row (cells ``f`` by column) appended to ``cols``; errors name
    the file, line and column."""
    for c in REQUIRED_COLUMNS:
        cols[c].append(_positive(p, line, c, f[c]))
    if form == "speed":
        cols["speed_m_s"].append(_positive(p, line, "speed_m_s", f["speed_m_s"]))
        cols["K"].append(_restitution(p, line, f))
    elif form == "heights":
        h0 = _positive(p, line, "drop_height_m", f["drop_height_m"])
        h1 = _positive(p, line, "rebound_height_m", f["rebound_height_m"])
        if h1 > h0:
            raise MeasurementsError(
                f"{_where(p, line, 'rebound_height_m')}: the rebound height "
                f"{f['rebound_height_m']} m exceeds the drop height "
                f"{f['drop_height_m']} m (e = sqrt(h1/h0) > 1)")
        cols["speed_m_s"].append(math.sqrt(2.0 * g * h0))
        cols["K"].append(h1 / h0)
    else:
        cols["dt"].append(_positive(p, line, "bounce_interval_s", f["bounce_interval_s"]))
    cols["contact_time_s"].append(_optional_time(p, line, f))
    flag = f.get("synthetic", "false").lower()
    if flag not in ("true", "false"):
        raise MeasurementsError(
            f"{_where(p, line, 'synthetic')}: must be true or false; got "
            f"{excerpt(f['synthetic'])}")
    cols["synthetic"].append(flag == "true")


def parse_impacts(path: str | Path, data: bytes,
                  gravity: float = STANDARD_GRAVITY) -> Impacts:
    """:func:`read_impacts` on the bytes ``data`` of the file ``path`` (named in errors)."""
    p = Path(path)
    g = float(gravity)
    if not (math.isfinite(g) and g > 0):
        raise MeasurementsError(f"gravity must be a positive number (m/s^2); got {gravity!r}")
    rows = _rows(p, data)
    if not rows:
        raise MeasurementsError(f"{p}: empty file (no header)")
    hline, header = rows[0]
    idx = _header(p, hline, header)
    form = idx.pop("__form__")
    cols: dict[str, list] = {c: [] for c in (*REQUIRED_COLUMNS, "speed_m_s", "contact_time_s",
                                             "K", "synthetic", "line", "dt")}
    first: dict[tuple, int] = {}
    dups: list[tuple[int, int]] = []
    for line, row in rows[1:]:
        if len(row) != len(header):
            commas = len(row) > len(header) and any(
                a.isdigit() and b.isdigit() for a, b in zip(row, row[1:], strict=False))
            hint = f" (decimal commas? {EXPORT_HINT})" if commas else ""
            raise MeasurementsError(
                f"{p}:{line}: expected {len(header)} fields as in the header (line {hline}), "
                f"got {len(row)}{hint}")
        f = {c: row[j] for c, j in idx.items()}
        key = tuple(_value_key(c) for c in row)  # 6.4e-3 and 0.0064 are one value
        if key in first:
            dups.append((line, first[key]))
        else:
            first[key] = line
        _parse_row(p, line, f, form, g, cols)
        cols["line"].append(line)
    if not cols["line"]:
        raise MeasurementsError(f"{p}:{hline}: header only, no data rows")
    lines = cols["line"]
    if form == "bounce":
        U, K, lines = _bounces(p, lines, np.asarray(cols["dt"]), np.asarray(
            cols["ball_diameter_m"]), np.asarray(cols["ball_density_kg_m3"]), g)
        n = U.size
        cols["speed_m_s"], cols["K"] = list(U), list(K)
        for c in (*REQUIRED_COLUMNS, "contact_time_s"):
            cols[c] = cols[c][1:]
        # an impact is synthetic if either flight around it is
        syn = np.asarray(cols["synthetic"])
        cols["synthetic"] = list(syn[:-1] | syn[1:])
        assert len(cols["K"]) == n
    K = np.asarray(cols["K"], float)
    if np.all(K < K_ALL_BELOW):
        lines = cols["line"]
        raise MeasurementsError(
            f"{p}:{lines[0]}-{lines[-1]}: column '{'K' if 'K' in idx else 'e'}': every K is "
            f"below {K_ALL_BELOW} (largest {K.max():.3g}); {PERCENT_HINT}")
    t = np.asarray(cols["contact_time_s"], float)
    if np.all(np.isfinite(t)):
        distinct = np.unique(t[K < 1.0])
        if distinct.size < MIN_DISTINCT_TIMES:
            raise MeasurementsError(
                f"{p}:{lines[0]}-{lines[-1]}: column 'contact_time_s': the fit beta = "
                f"(T/t_i)^q needs impacts at >= {MIN_DISTINCT_TIMES} distinct contact times "
                f"with K < 1; got {distinct.size} (leave the cells empty where no time was "
                "measured: the restitution-only fit, docs/own-data.md)")
    src = {"speed": ",".join(c for c in RESTITUTION_COLUMNS if c in idx),
           "heights": ",".join(HEIGHT_COLUMNS), "bounce": "bounce_interval_s"}[form]
    if dups:
        warnings.warn(duplicates_message(p, dups, len(cols["line"])), MeasurementsWarning,
                      stacklevel=2)
    return Impacts(
        path=str(p), line=np.asarray(lines, dtype=np.int64),
        **{c: np.asarray(cols[c], float) for c in REQUIRED_COLUMNS},
        speed_m_s=np.asarray(cols["speed_m_s"], float), contact_time_s=t,
        K=K, restitution_source=src, synthetic=np.asarray(cols["synthetic"], dtype=bool),
        sha256=hashlib.sha256(data).hexdigest(), duplicates=tuple(dups),
        speed_source={"speed": "speed_m_s", "heights": "drop_height_m",
                      "bounce": "bounce_interval_s"}[form],
        gravity_m_s2=g,
    )


def duplicates_message(path: Path, dups: Sequence[tuple[int, int]], n: int) -> str:
    """The warning about exact duplicate rows: they count as independent impacts and shrink
    every standard error (by sqrt(copies) if each row is repeated alike)."""
    shown = ", ".join(f"{a} (= line {b})" for a, b in dups[:5])
    more = f" and {len(dups) - 5} more" if len(dups) > 5 else ""
    return (f"{path}: {len(dups)} of {n} data rows repeat an earlier row exactly: lines "
            f"{shown}{more}; each counts as a separate impact and shrinks the standard errors: "
            "remove them if they were copied twice")
