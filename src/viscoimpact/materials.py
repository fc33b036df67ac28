"""Material data quoted by the paper (data/materials.yaml) and the E_d(U0) tables (Fig. 3).

``load_materials`` reads and validates ``materials.yaml``; ``quantity`` returns one entry's value
in SI units.  ``read_ed_csv`` reads a table of specific dissipated energies E_d(U0) (Okuda & Choi
[10], Fig. 3) and rejects malformed files naming file, line and column.
``okuda_choi_reconstruction`` samples the published power-law fits (the raw measurements of [10]
are not available); it is what generated the shipped ``data/okuda_choi_1979_Ed.csv``.
The data files are package data (``viscoimpact/data/``, :func:`shipped_data`).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .checks import parse_number
from .files import excerpt, load_yaml_guarded, read_guarded_text, shipped_path


def shipped_data(name: str = "") -> Path:
    """Path of the data file ``name`` shipped inside the package (``viscoimpact/data/``, package
    data read through :mod:`importlib.resources`, so an installed wheel has it too)."""
    root = Path(str(resources.files("viscoimpact").joinpath("data")))
    return shipped_path(root, name) if name else root


#: the package's data folder (materials.yaml, the E_d table, paper_numbers.yaml, examples/)
DATA_DIR = shipped_data()
MATERIALS_YAML = shipped_data("materials.yaml")
OKUDA_CHOI_CSV = shipped_data("okuda_choi_1979_Ed.csv")

#: factor to SI for every unit used in materials.yaml
UNIT_TO_SI: dict[str, float] = {
    "1": 1.0, "Pa": 1.0, "Pa s": 1.0, "s": 1.0, "m/s": 1.0, "kg/m^3": 1.0, "J/kg": 1.0,
    "m": 1.0, "mm": 1e-3, "cm": 1e-2,
}

ED_COLUMNS = ("material", "diameter_mm", "speed_m_s", "Ed_J_kg", "reconstructed")

_QUANTITY_SECTIONS = ("materials", "experiments", "constants")


class MaterialsError(ValueError):
    """Malformed materials.yaml or E_d table."""


def _is_num(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _check_value(where: str, v: Any) -> None:
    if _is_num(v):
        return
    if isinstance(v, list) and v and all(_is_num(x) for x in v):
        return
    if isinstance(v, dict) and v and all(_is_num(x) for x in v.values()):
        return
    raise MaterialsError(
        f"{where}: 'value' must be a finite number, a non-empty list of numbers or a mapping "
        f"of numbers; got {excerpt(repr(v))} (YAML reads 1.2e3 as a string: write 1.2e+3)")


def _check_entry(where: str, e: Any, text_key: str) -> None:
    if not isinstance(e, dict):
        raise MaterialsError(f"{where}: expected a mapping with value/unit/{text_key}; got "
                             f"{excerpt(repr(e))}")
    for k in ("value", "unit", text_key):
        if k not in e:
            raise MaterialsError(f"{where}: missing key '{k}'")
    _check_value(where, e["value"])
    if e["unit"] not in UNIT_TO_SI:
        raise MaterialsError(f"{where}: unknown unit {e['unit']!r}; known: {sorted(UNIT_TO_SI)}")
    if not (isinstance(e[text_key], str) and e[text_key].strip()):
        raise MaterialsError(f"{where}: '{text_key}' must be a non-empty string")
    if "at" in e:
        _check_value(f"{where}.at", e["at"])
        if not isinstance(e["value"], list) or len(e["at"]) != len(e["value"]):
            raise MaterialsError(f"{where}: 'at' must be a list as long as 'value'")


def iter_quantities(data: dict) -> list[tuple[str, dict]]:
    """All (dotted key, entry) pairs of the quoted sections."""
    out = []
    for sec in _QUANTITY_SECTIONS:
        for group, entries in data[sec].items():
            if sec == "constants":
                out.append((f"{sec}.{group}", entries))
                continue
            for name, e in entries.items():
                out.append((f"{sec}.{group}.{name}", e))
    return out


def validate_materials(data: Any, path: str | Path = "<materials>") -> dict:
    """Check the structure of a parsed materials.yaml; raise MaterialsError naming the key."""
    if not isinstance(data, dict):
        raise MaterialsError(f"{path}: top level must be a mapping")
    if "assumed" in data:
        raise MaterialsError(
            f"{path}: section 'assumed' is not read: values the paper does not give are "
            "pipeline settings (config section materials)")
    for sec in _QUANTITY_SECTIONS:
        if not isinstance(data.get(sec), dict) or not data[sec]:
            raise MaterialsError(f"{path}: missing or empty section '{sec}'")
    for sec in ("materials", "experiments"):
        for group, entries in data[sec].items():
            if not isinstance(entries, dict) or not entries:
                raise MaterialsError(f"{path}: {sec}.{group} must be a non-empty mapping")
    for key, e in iter_quantities(data):
        _check_entry(f"{path}: {key}", e, "source")
    return data


def load_materials(path: str | Path | None = None) -> dict:
    """Read and validate materials.yaml (default: the shipped one, :data:`MATERIALS_YAML`)."""
    p = Path(path) if path is not None else MATERIALS_YAML
    data = load_yaml_guarded(p, "materials YAML file", error=MaterialsError)
    return validate_materials(data, p)


def quantity(data: dict, key: str) -> float | np.ndarray | dict[str, float]:
    """Value of entry ``key`` (dotted, e.g. ``"materials.PMMA.density"``) converted to SI."""
    e: Any = data
    for part in key.split("."):
        if not isinstance(e, dict) or part not in e:
            raise KeyError(f"no entry {key!r} in materials data (missing {part!r})")
        e = e[part]
    f = UNIT_TO_SI[e["unit"]]
    v = e["value"]
    if isinstance(v, dict):
        return {k: float(x) for k, x in v.items()}  # fit coefficients: unit refers to E_d
    if isinstance(v, list):
        return np.asarray(v, dtype=float) * f
    return float(v) * f


@dataclass(frozen=True)
class EdTable:
    """Specific dissipated energy E_d(U0) per sphere (Fig. 3); one row per measurement."""

    material: np.ndarray
    diameter_mm: np.ndarray
    speed_m_s: np.ndarray
    Ed_J_kg: np.ndarray
    reconstructed: np.ndarray

    def select(self, material: str, diameter_mm: float | None = None) -> EdTable:
        """Rows of one material (and, if given, one sphere diameter)."""
        m = self.material == material
        if diameter_mm is not None:
            m &= np.isclose(self.diameter_mm, diameter_mm, rtol=0, atol=1e-9)
        return EdTable(*(getattr(self, c)[m] for c in ED_COLUMNS))


def _positive(path: Path, line: int, col: str, text: str) -> float:
    try:
        x = parse_number(text)
    except ValueError:
        raise MaterialsError(f"{path}:{line}: column '{col}': not a number: {excerpt(text)}"
                             ) from None
    if not (math.isfinite(x) and x > 0):
        raise MaterialsError(f"{path}:{line}: column '{col}': must be finite and > 0; got {x!r}")
    return x


def read_ed_csv(path: str | Path | None = None) -> EdTable:
    """Read an E_d table with columns ``material, diameter_mm, speed_m_s, Ed_J_kg,
    reconstructed`` (any order; lines starting with '#' are comments).  Real measurements use
    the same schema with ``reconstructed = false``."""
    p = Path(path) if path is not None else OKUDA_CHOI_CSV
    lines = read_guarded_text(p, "E_d table (CSV)", error=MaterialsError).splitlines(True)
    numbered = [(i, ln) for i, ln in enumerate(lines, start=1)
                if not ln.lstrip().startswith("#")]
    numbered = [(i, ln) for i, ln in numbered if ln.strip()]
    if not numbered:
        raise MaterialsError(f"{p}: empty file (no header)")
    rows = [next(csv.reader([ln])) for _, ln in numbered]
    header = [h.strip() for h in rows[0]]
    hline = numbered[0][0]
    missing = [c for c in ED_COLUMNS if c not in header]
    extra = [c for c in header if c not in ED_COLUMNS]
    if len(missing) == len(ED_COLUMNS):  # not an E_d table at all: quote nothing of it
        raise MaterialsError(f"{p}:{hline}: not an E_d table: its first line has none of the "
                             f"columns {', '.join(ED_COLUMNS)}")
    extra = [excerpt(c) for c in extra[:3]] + (["..."] if len(extra) > 3 else [])
    if missing or extra or len(set(header)) != len(header):
        raise MaterialsError(
            f"{p}:{hline}: header must have columns {', '.join(ED_COLUMNS)} once each; "
            f"missing {missing}, unexpected {extra}")
    idx = {c: header.index(c) for c in ED_COLUMNS}
    cols: dict[str, list] = {c: [] for c in ED_COLUMNS}
    for (line, _), row in zip(numbered[1:], rows[1:], strict=False):
        if len(row) != len(header):
            raise MaterialsError(
                f"{p}:{line}: expected {len(header)} fields, got {len(row)}")
        f = {c: row[idx[c]].strip() for c in ED_COLUMNS}
        if not f["material"]:
            raise MaterialsError(f"{p}:{line}: column 'material': empty")
        cols["material"].append(f["material"])
        for c in ("diameter_mm", "speed_m_s", "Ed_J_kg"):
            cols[c].append(_positive(p, line, c, f[c]))
        flag = f["reconstructed"].lower()
        if flag not in ("true", "false"):
            raise MaterialsError(
                f"{p}:{line}: column 'reconstructed': must be true or false; got {flag!r}")
        cols["reconstructed"].append(flag == "true")
    if len(rows) == 1:
        raise MaterialsError(f"{p}: no data rows")
    return EdTable(
        material=np.asarray(cols["material"], dtype=str),
        diameter_mm=np.asarray(cols["diameter_mm"], dtype=float),
        speed_m_s=np.asarray(cols["speed_m_s"], dtype=float),
        Ed_J_kg=np.asarray(cols["Ed_J_kg"], dtype=float),
        reconstructed=np.asarray(cols["reconstructed"], dtype=bool),
    )


def _sig6(x: float) -> float:
    return float(f"{x:.6g}")


def okuda_choi_reconstruction(data: dict | None = None, n: int = 8) -> list[dict]:
    """Rows sampled from the published fits of [10] (PMMA: E_d = 0.0439 U0^2.35, PS: 0.146
    U0^2.18), ``n`` speeds log-spaced over the printed 35-200 m/s, for every sphere diameter
    (the PS fit is pooled over 9.85 and 8.09 mm, so both get the same values).  Speeds are
    rounded to 6 significant digits first, then E_d is the fit at that speed, rounded to 6."""
    d = data if data is not None else load_materials()
    lo, hi = quantity(d, "experiments.okuda_choi_1979.speed_range")
    speeds = [_sig6(u) for u in np.geomspace(lo, hi, n)]
    rows = []
    for mat in ("PMMA", "PS"):
        fit = quantity(d, f"materials.{mat}.Ed_fit_okuda_choi")
        diam = np.atleast_1d(d["materials"][mat]["sphere_diameter"]["value"])
        for dm in diam:
            for u in speeds:
                rows.append({
                    "material": mat, "diameter_mm": float(dm), "speed_m_s": u,
                    "Ed_J_kg": _sig6(fit["c"] * u ** fit["n"]), "reconstructed": True,
                })
    return rows


def write_commented_csv(path: str | Path, comment: str, header: Sequence[str],
                        rows: Iterable[Sequence]) -> Path:
    """A CSV file (its folder made) of ``comment``'s lines as ``#`` lines, the ``header`` and
    the ``rows``."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    with open(p, "w", encoding="utf-8", newline="") as fh:
        for ln in comment.splitlines():
            fh.write(f"# {ln}\n".replace("# \n", "#\n"))
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
    return p


def write_ed_csv(rows: list[dict], path: str | Path, header_comment: str = "") -> Path:
    """Write E_d rows in the schema read by :func:`read_ed_csv`."""
    return write_commented_csv(path, header_comment, ED_COLUMNS, ([
        r["material"], f"{r['diameter_mm']:g}", f"{r['speed_m_s']:.6g}",
        f"{r['Ed_J_kg']:.6g}", "true" if r["reconstructed"] else "false"] for r in rows))


OKUDA_CHOI_COMMENT = (
    "Okuda & Choi (1979), J. Chem. Eng. Jpn. 12(5) 383-388, as quoted in Inzh.-Fiz. Zh. 51(6)\n"
    "909-916 (1986), Fig. 3. NOT MEASUREMENTS: the raw data are unavailable; every row is\n"
    "sampled from the published fits (PMMA E_d = 0.0439 U0^2.35, PS E_d = 0.146 U0^2.18,\n"
    "pooled over both PS diameters), 8 speeds log-spaced 35..200 m/s, 6 significant digits.\n"
    "Regenerate: python -c 'import viscoimpact.materials as m; m.regenerate_okuda_choi_csv()'"
)


def regenerate_okuda_choi_csv(path: str | Path | None = None) -> Path:
    """Rewrite data/okuda_choi_1979_Ed.csv from materials.yaml (the fits of [10])."""
    return write_ed_csv(okuda_choi_reconstruction(), path or OKUDA_CHOI_CSV, OKUDA_CHOI_COMMENT)
