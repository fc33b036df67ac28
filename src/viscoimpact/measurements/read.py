"""Reading and checking a user's impact measurements (CSV), naming file, line and column."""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..materials import DATA_DIR
from ..scales import mass_speed_variable, sphere_mass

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
        hint = (f" (a decimal comma: write {text.replace(',', '.')}; {EXPORT_HINT})"
                if _DECIMAL_COMMA.match(text) else "")
        raise MeasurementsError(
            f"{_where(path, line, col)}: not a number: {text!r}{hint}") from None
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
    if any(";" in h for h in header):
        raise MeasurementsError(
            f"{path}:{line}: the header is separated by ';', not ',' (a spreadsheet export in a "
            f"locale with decimal commas?): {EXPORT_HINT}"
        )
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
            commas = len(row) > len(header) and any(
                a.isdigit() and b.isdigit() for a, b in zip(row, row[1:], strict=False))
            hint = f" (decimal commas? {EXPORT_HINT})" if commas else ""
            raise MeasurementsError(
                f"{p}:{line}: expected {len(header)} fields as in the header (line {hline}), "
                f"got {len(row)}{hint}"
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
    if np.all(K < K_ALL_BELOW):
        lines = cols["line"]
        raise MeasurementsError(
            f"{p}:{lines[0]}-{lines[-1]}: column '{'K' if 'K' in idx else 'e'}': every K is "
            f"below {K_ALL_BELOW} (largest {K.max():.3g}); {PERCENT_HINT}"
        )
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


def check_entries(entries: Sequence[Mapping], key: str = "measurements",
                  resolve: Callable[[str], Path] = Path) -> list[dict]:
    """Check the config's measurement entries beyond the schema: each name a safe identifier
    and unique, each file present and well-formed (:func:`read_impacts`).  ``resolve`` maps a
    ``file`` setting to the path read (the workflow's: ``viscoimpact:NAME`` is a shipped file,
    docs/paths.md).  Raises :class:`MeasurementsError` naming the config key; returns the
    entries as dicts, unchanged."""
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
        path = resolve(e["file"])
        if not path.is_file():
            base = ("" if path.is_absolute() else
                    f"; relative paths are relative to the working directory {Path.cwd()}")
            raise MeasurementsError(
                f"{where}.file: no such file: {e['file']} (looked for {path.resolve()}{base})"
            )
        try:
            read_impacts(path)
        except MeasurementsError as err:
            raise MeasurementsError(f"{where} ({name}): {err}") from None
        out.append(dict(e))
    return out
