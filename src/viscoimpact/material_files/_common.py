"""Shared by the readers: formats, units, errors, :class:`MaterialData`, the two-row-header
CSV table and the checks of its columns (file, line and column named)."""

from __future__ import annotations

import csv
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..hereditary import Prony
from ..ladder import Eq10Law
from ..loss_tangent import C_OMEGA

FORMATS = ("master", "relaxation", "prony", "abaqus", "law")
#: modulus units understood, factor to Pa
MODULUS_UNITS = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9}
#: a polymer's modulus lies within these bounds (Pa); outside, the unit label is doubted
PLAUSIBLE_PA = (1e4, 1e11)
#: relaxation times per decade of the Prony fit of a curve.  pyvisco's default, 1, leaves a
#: 16 % rms residual (31 % in G(t)) on the master curve of a 3-mode series whose times fall
#: between the grid's; 5 brings it to 5e-4 (1e-3 in G(t)).  NNLS keeps only the modes it needs
#: (66 of 131 on pyvisco's 26-decade example, K within 0.8 % of the 1-per-decade fit's)
PER_DECADE = 5
#: a mode of a constant (G_i, eta_i) law: the dashpot eta_i as one mode this fast (s)
DASHPOT_LAMBDA = 1e-9


class MaterialFileError(ValueError):
    """A material file that cannot be read: the message names file, line and column."""


class MaterialFileWarning(UserWarning):
    """Doubtful material input, or an impact outside the data's time scales."""


@dataclass(frozen=True)
class MaterialData:
    """A material read from a file.

    ``law``: the shear relaxation modulus (Prony, Pa and s; or Eq10Law); ``source``: the file;
    ``format``: one of :data:`FORMATS`; ``modulus``: ``"E"`` (tensile, converted with ``nu``) or
    ``"G"``; ``nu``: the Poisson ratio (None if the file needed none and none was given);
    ``time_range``: (t_min, t_max) s the data cover (1/omega_max, 1/omega_min for a master
    curve), None for a law or series; ``fit``: the Prony fit of a curve (``residual``: rms
    relative residual, ``max_residual``, ``modes``, ``per_decade``), None otherwise;
    ``curve``: the data as shear moduli in Pa (``omega`` rad/s, ``G_stor``, ``G_loss``, or
    ``t`` s, ``G_relax``); ``notes``: what the reader assumed."""

    law: Prony | Eq10Law
    source: str
    format: str
    modulus: str
    nu: float | None
    time_range: tuple[float, float] | None = None
    fit: dict | None = None
    curve: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @property
    def decades(self) -> float | None:
        """Decades of time (or frequency) the data cover."""
        if self.time_range is None:
            return None
        return float(np.log10(self.time_range[1] / self.time_range[0]))

    def time_scale_warning(self, t_i: float) -> str | None:
        """A sentence, with numbers, if the impact of duration ``t_i`` (s) probes times outside
        the data (its frequency C_OMEGA/t_i outside a master curve's, or t_i outside a
        relaxation curve's times); None inside or for a law."""
        if self.time_range is None:
            return None
        lo, hi = self.time_range
        if self.format == "master":
            w = C_OMEGA / t_i
            wlo, whi = 1.0 / hi, 1.0 / lo
            if wlo <= w <= whi:
                return None
            off = math.log10(wlo / w) if w < wlo else math.log10(w / whi)
            return (f"{self.source}: the impact (t_i = {t_i:.3g} s, omega_i = "
                    f"{C_OMEGA:.4g}/t_i = {w:.3g} rad/s) lies {off:.2g} decades outside the "
                    f"master curve's frequencies ({wlo:.3g}-{whi:.3g} rad/s): the Prony fit "
                    "extrapolates there")
        if lo <= t_i <= hi:
            return None
        off = math.log10(lo / t_i) if t_i < lo else math.log10(t_i / hi)
        return (f"{self.source}: the impact (t_i = {t_i:.3g} s) lies {off:.2g} decades outside "
                f"the relaxation curve's times ({lo:.3g}-{hi:.3g} s): the Prony fit "
                "extrapolates there")


# --- reading CSV with a names row and a units row ---------------------------------------------


def _err(path, msg, line=None, column=None) -> MaterialFileError:
    where = str(path)
    if line is not None:
        where += f", line {line}"
    if column is not None:
        where += f", column {column}"
    return MaterialFileError(f"{where}: {msg}")


def read_text(path: Path) -> str:
    """The file's text through the package's guarded reader (a regular file of at most
    viscoimpact.files.MAX_BYTES, UTF-8; nothing of its content echoed), BOM dropped."""
    from ..files import read_guarded_text

    return read_guarded_text(path, "material file", error=MaterialFileError).removeprefix(
        "\ufeff")


def _read_table(path: Path) -> tuple[list[str], list[str], dict[str, np.ndarray], list[int]]:
    """Names, units, columns (float arrays) and the file line of each data row."""
    text = read_text(path)
    rows = [(n + 1, r) for n, r in enumerate(csv.reader(text.splitlines()))]
    rows = [(n, [c.strip() for c in r]) for n, r in rows if any(c.strip() for c in r)]
    rows = [(n, r) for n, r in rows if not r[0].startswith("#")]  # comment lines
    if len(rows) < 3:
        raise _err(path, "needs a row of names, a row of units and at least one row of numbers")
    names, units = rows[0][1], rows[1][1]
    if len(set(names)) != len(names):
        dup = next(x for x in names if names.count(x) > 1)
        raise _err(path, f"column name {dup!r} appears twice", line=rows[0][0])
    if all(_is_number(u) for u in units if u):
        raise _err(path, "the second row must give the units of the columns (pyvisco's "
                   "two-row header: names, then units such as Hz, s, MPa); it holds numbers",
                   line=rows[1][0])
    if len(units) != len(names):
        raise _err(path, f"the units row has {len(units)} entries for {len(names)} column "
                   "names", line=rows[1][0])
    data, lines = [], []
    for n, r in rows[2:]:
        if len(r) != len(names):
            raise _err(path, f"{len(r)} fields, the header has {len(names)}", line=n)
        vals = []
        for j, c in enumerate(r):
            try:
                vals.append(float(c))
            except ValueError:
                raise _err(path, "not a number", line=n,
                           column=f"{j + 1} ({names[j]})") from None
        data.append(vals)
        lines.append(n)
    a = np.array(data, dtype=float)
    return names, units, {nm: a[:, j] for j, nm in enumerate(names)}, lines


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _col_label(names, name):
    return f"{names.index(name) + 1} ({name})"


def _check_axis(path, names, cols, lines, name, what):
    """Positive, finite, strictly increasing."""
    x = cols[name]
    col = _col_label(names, name)
    bad = np.flatnonzero(~np.isfinite(x) | (x <= 0))
    if bad.size:
        k = int(bad[0])
        raise _err(path, f"{what} must be finite and > 0; got {float(x[k])!r}", lines[k], col)
    d = np.diff(x)
    if np.any(d == 0):
        k = int(np.flatnonzero(d == 0)[0]) + 1
        raise _err(path, f"{what} {float(x[k])!r} duplicated (also on line {lines[k - 1]})",
                   lines[k], col)
    if np.any(d < 0):
        k = int(np.flatnonzero(d < 0)[0]) + 1
        raise _err(path, f"{what} must increase down the column; {float(x[k])!r} follows "
                   f"{float(x[k - 1])!r}", lines[k], col)
    return x


def _modulus_unit(path, names, units, name, line=2) -> float:
    u = units[names.index(name)]
    if u not in MODULUS_UNITS:
        raise _err(path, f"unit {u[:12]!r} of {name} not understood; one of "
                   f"{', '.join(MODULUS_UNITS)}", line, _col_label(names, name))
    return MODULUS_UNITS[u]


def _check_unit(path, names, units, name, unit) -> None:
    """The units row gives ``unit`` for column ``name``."""
    u = units[names.index(name)]
    if u != unit:
        raise _err(path, f"unit {u[:12]!r} of {name} not understood; {name} is in {unit}", 2,
                   _col_label(names, name))


def _shear_note(kind: str, nu: float | None) -> str:
    return f", shear G = E/(2(1+nu)) with nu = {nu:g}" if kind == "E" else ""


def _check_modulus(path, names, units, cols, lines, name, positive=False):
    """Column ``name`` in Pa: its unit understood (:data:`MODULUS_UNITS`), finite and >= 0
    (> 0 if ``positive``), plausible for a polymer (a warning otherwise)."""
    unit_factor = _modulus_unit(path, names, units, name)
    unit = units[names.index(name)]
    x = cols[name]
    col = _col_label(names, name)
    bad = np.flatnonzero(~np.isfinite(x) | ((x <= 0) if positive else (x < 0)))
    if bad.size:
        k = int(bad[0])
        need = "> 0" if positive else ">= 0"
        raise _err(path, f"{name} must be finite and {need}; got {float(x[k])!r}", lines[k], col)
    _plausible(path, name, col, x, unit_factor, unit)
    return x * unit_factor


def _plausible(path, name, col, x, factor, unit):
    pos = x[x > 0]
    if not pos.size:
        return
    lo, hi = float(pos.min()) * factor, float(pos.max()) * factor
    if hi < PLAUSIBLE_PA[0] or lo > PLAUSIBLE_PA[1]:
        side = (f"below {PLAUSIBLE_PA[0]:g} Pa, soft for a polymer: MPa labelled Pa?"
                if hi < PLAUSIBLE_PA[0] else
                f"above {PLAUSIBLE_PA[1]:g} Pa, stiffer than steel: Pa labelled MPa?")
        warnings.warn(MaterialFileWarning(
            f"{path}, column {col}: {name} is labelled {unit} but its values "
            f"({float(pos.min()):.3g}-{float(pos.max()):.3g} {unit}) are {side}"), stacklevel=4)


def _kind(path, names, stem_options) -> tuple[str, str]:
    """('E' or 'G', the column name) of the first of ``stem_options`` present."""
    for m in ("E", "G"):
        for s in stem_options:
            if f"{m}_{s}" in names:
                return m, f"{m}_{s}"
    want = " or ".join(f"E_{s}/G_{s}" for s in stem_options)
    raise _err(path, f"no column {want} in the names row", line=1)


def _to_shear(kind: str, nu: float | None, path) -> float:
    if kind == "G":
        return 1.0
    if nu is None:
        raise _err(path, "tensile moduli (E_...): the Poisson ratio nu is needed to convert "
                   "them to shear, G = E/(2 (1 + nu))")
    return 1.0 / (2.0 * (1.0 + nu))


def _check_nu(nu):
    if nu is None:
        return None
    ok = isinstance(nu, int | float | np.floating) and not isinstance(nu, bool)
    if not (ok and math.isfinite(nu) and 0.0 <= nu <= 0.5):
        raise MaterialFileError(f"nu (Poisson ratio) must lie in [0, 0.5]; got {nu!r}")
    return float(nu)
