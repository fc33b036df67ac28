"""Argument checks of the public API and the command line: one validator per concept.

Every public function and every command-line option checks its arguments here, before any
work, with a ``ValueError`` naming the argument in the user's terms (as scipy's
``integrate/_ivp/common.py: validate_tol`` does for its solvers):

* :func:`parse_number`: a number given as text (a command-line option, a config value):
  real, finite, ASCII decimal only.  ``float()`` accepts far more: other scripts' digits
  (``'١'``, full-width ``'１.５'``), digit separators (``'1_0'`` is 10), ``'nan'``,
  ``'inf'``, surrounding white space; none of it is a number a user typed on purpose.
* :func:`real_array`: an array argument holds real numbers only.  ``np.asarray(x,
  dtype=float)`` drops the imaginary part of a complex value (with a warning only), reads a
  datetime64 as a day count, strings and bytes as numbers, booleans as 0/1, and raises a bare
  ``OverflowError`` for an integer beyond the float range (``10**400``); a masked array would
  lose its mask.  All of these are refused.
* :func:`bounded`: real (:func:`real_array`), finite and inside a range.
* :func:`real_scalar`: one real number, finite and inside a range.
* :func:`integer`: an integer count inside a range (``True`` and ``9.0`` are not integers).
* :func:`physical`: a dimensional quantity (length, density, speed, modulus, ...) inside
  :data:`PHYSICAL_RANGES`, the bounds that the command line and the config schemas share.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping

import numpy as np

#: dtype kinds accepted as real numbers: signed and unsigned integers, floats
REAL_KINDS = "iuf"

_KIND_NAMES = {"b": "boolean", "c": "complex", "M": "datetime64", "m": "timedelta64",
               "U": "string", "S": "bytes", "O": "object", "V": "structured"}

#: a number as text: ASCII digits, optional sign, point and exponent (the CSV readers' rule)
DECIMAL = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")

#: the physical range of every dimensional input of the command line and the config (SI).
#: Wide enough for any laboratory or DEM impact, narrow enough that the scales of Eqs. (8)-(9)
#: (t0, h0, G0: powers of these up to the 2/5) and the solver's g1, g2 stay far from overflow
#: and underflow (1e-308 .. 1e308), so that every result is a normal float.  Each entry:
#: (lowest, highest, what it is, unit).
PHYSICAL_RANGES: dict[str, tuple[float, float, str, str]] = {
    # a nanometre tip to a 100 m boulder
    "length": (1e-9, 100.0, "length", "m"),
    # an aerogel to past osmium (22 590 kg/m^3)
    "density": (1e-3, 1e5, "density", "kg/m^3"),
    # a creeping contact to past the fastest light-gas gun
    "speed": (1e-9, 1e5, "speed", "m/s"),
    # a gel to past diamond (~5e11 Pa)
    "modulus": (1e-3, 1e13, "modulus", "Pa"),
    # viscosity: 0 is the elastic limit; above 1e20 Pa s glasses and mantle rock
    "viscosity": (0.0, 1e20, "viscosity", "Pa s"),
    # a mass: a nanoparticle (1e-24 kg) to a boulder of 100 m (4e9 kg at 1e5 kg/m^3... 1e12)
    "mass": (1e-24, 1e12, "mass", "kg"),
    # a time (relaxation time, contact time): a femtosecond to a geological 1e15 s
    "time": (1e-15, 1e15, "time", "s"),
    # gravity: a comet's to a neutron star's is overdoing it; 1e-6 .. 1e4 m/s^2
    "acceleration": (1e-6, 1e4, "acceleration", "m/s^2"),
}


def _short(x, limit: int = 60) -> str:
    text = repr(x)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _label(name: str, what: str | None) -> str:
    return f"{name} ({what})" if what else name


def parse_number(text: str, what: str = "value") -> float:
    """``text`` as a float if it is a real, finite, ASCII decimal number (``1``, ``-0.5``,
    ``1.5e-3``); ``ValueError`` naming ``what`` otherwise.  Refused: other scripts' digits
    (``'١'``, ``'１.５'``), ``_`` separators, white space, ``nan``, ``inf``, hexadecimal, a
    value beyond the float range (``1e999``), and anything but a ``str``."""
    if not isinstance(text, str):
        raise ValueError(f"{what} must be a number written as text; got {_short(text)}")
    if not DECIMAL.fullmatch(text):
        hint = ""
        if any(c.isdigit() and not "0" <= c <= "9" for c in text):
            hint = " (only the ASCII digits 0-9: not other scripts' or full-width digits)"
        elif "_" in text:
            hint = " (no digit separators: write 10000, not 10_000)"
        elif text.strip().lower().lstrip("+-") in ("nan", "inf", "infinity"):
            hint = " (must be finite)"
        raise ValueError(f"{what} must be a decimal number such as 0.5 or 1.5e-3; got "
                         f"{_short(text)}{hint}")
    x = float(text)
    if not math.isfinite(x):
        raise ValueError(f"{what} must be finite (at most about 1.8e308); got {_short(text)}")
    return x


def parse_integer(text: str, what: str = "value") -> int:
    """``text`` as an int if it is ASCII decimal digits with an optional sign; ``ValueError``
    naming ``what`` otherwise (``'1_0'``, ``'١'``, ``'1.0'``, ``'1e3'`` are refused)."""
    if not isinstance(text, str) or not re.fullmatch(r"[+-]?[0-9]+", text):
        raise ValueError(f"{what} must be an integer (ASCII digits); got {_short(text)}")
    return int(text)


def real_array(name: str, x, what: str | None = None) -> np.ndarray:
    """``x`` as a float array if it holds real numbers only (Python or NumPy integers and
    floats); ``ValueError`` naming ``name`` otherwise.  A masked array is refused if any of its
    values is masked (the solvers have no use for a mask; pass ``x.compressed()`` or fill
    them), and taken as its data otherwise.  Finiteness and range: :func:`bounded`."""
    label = _label(name, what)
    lead = f"{label} must be a real number or an array of real numbers; got"
    if isinstance(x, str | bytes | bytearray | memoryview) or x is None:
        raise ValueError(f"{lead} {_short(x)}")
    if isinstance(x, np.ma.MaskedArray):
        if np.ma.is_masked(x):
            n = int(np.ma.count_masked(x))
            raise ValueError(f"{label} has {n} masked value(s): the solvers do not honour a "
                             f"mask; pass {name}.compressed() or fill the masked values")
        x = np.ma.getdata(x)
    try:
        a = np.asarray(x)
    except (TypeError, ValueError, OverflowError) as err:
        raise ValueError(f"{lead} {_short(x)}") from err
    if a.dtype.kind not in REAL_KINDS:
        kind = _KIND_NAMES.get(a.dtype.kind, str(a.dtype))
        hint = ""
        if a.dtype.kind == "O":
            flat = a.ravel()
            big = [v for v in flat[:1000] if isinstance(v, int) and not isinstance(v, bool)]
            if big:
                hint = " (an integer too large for a float? the largest is about 1.8e308)"
        elif a.dtype.kind == "c":
            hint = " (pass the real part explicitly if that is what you mean)"
        raise ValueError(f"{lead} {kind} {_short(x)}{hint}")
    return a.astype(float)


def _where(a: np.ndarray, j: int, style: str) -> str:
    if a.ndim == 0:
        return ""
    if style == "flat":
        return f" (at flat index {j})"
    return f" at index {tuple(map(int, np.unravel_index(j, a.shape)))}"


def bounded(name: str, x, low: float = -math.inf, high: float = math.inf, *,
            low_open: bool = False, high_open: bool = False, what: str | None = None,
            index: str = "nd") -> np.ndarray:
    """``x`` as a float array if it is real (:func:`real_array`), finite and inside the range
    from ``low`` to ``high`` (each end closed unless ``low_open``/``high_open``); otherwise a
    ``ValueError`` naming ``name`` (and ``what``, the quantity in words), the first offending
    value and its index (``index="flat"``: its flat index)."""
    a = real_array(name, x, what)
    ok = np.isfinite(a)
    if low > -math.inf:
        ok &= (a > low) if low_open else (a >= low)
    if high < math.inf:
        ok &= (a < high) if high_open else (a <= high)
    if not np.all(ok):
        j = int(np.flatnonzero(~ok.ravel())[0])
        if high == math.inf:
            rng = f"finite and {'>' if low_open else '>='} {low:g}" if low > -math.inf \
                else "finite"
        else:
            rng = (f"a number in {'(' if low_open else '['}{low:g}, {high:g}"
                   f"{')' if high_open else ']'}")
        raise ValueError(f"{_label(name, what)} must be {rng}; got {float(a.ravel()[j])!r}"
                         f"{_where(a, j, index)}")
    return a


def real_scalar(name: str, x, low: float = -math.inf, high: float = math.inf, *,
                low_open: bool = False, high_open: bool = False,
                what: str | None = None) -> float:
    """One real number (a 0-d or size-1 value) as a float, checked as :func:`bounded`."""
    a = real_array(name, x, what)
    if a.size != 1:
        raise ValueError(f"{_label(name, what)} must be a single number; got an array of "
                         f"shape {a.shape}")
    return float(bounded(name, a.reshape(()), low, high, low_open=low_open,
                         high_open=high_open, what=what))


def integer(name: str, x, low: int | None = None, high: int | None = None) -> int:
    """``x`` as an int if it is a Python or NumPy integer (not a bool, not ``9.0``) inside
    ``[low, high]``; ``ValueError`` naming ``name`` otherwise."""
    if isinstance(x, bool | np.bool_) or not isinstance(x, int | np.integer):
        raise ValueError(f"{name} must be an integer; got {_short(x)}")
    n = int(x)
    if (low is not None and n < low) or (high is not None and n > high):
        lo = "" if low is None else f"{low}"
        hi = "" if high is None else f"{high}"
        raise ValueError(f"{name} must lie in [{lo}, {hi}]; got {n}")
    return n


def physical(name: str, x, kind: str, what: str | None = None,
             ranges: Mapping[str, tuple[float, float, str, str]] = PHYSICAL_RANGES
             ) -> np.ndarray:
    """``x`` as a float array if it lies inside the physical range of ``kind`` (a key of
    :data:`PHYSICAL_RANGES`: ``length``, ``density``, ``speed``, ``modulus``, ...), with a
    message naming ``name``, the quantity, the unit and the range otherwise."""
    lo, hi, word, unit = ranges[kind]
    a = bounded(name, x, what=what)
    bad = (a < lo) | (a > hi)
    if np.any(bad):
        j = int(np.flatnonzero(bad.ravel())[0])
        v = float(a.ravel()[j])
        side = "below" if v < lo else "above"
        raise ValueError(
            f"{_label(name, what)} = {v:g} {unit} is {side} the range taken for a {word}, "
            f"[{lo:g}, {hi:g}] {unit} (viscoimpact.checks.PHYSICAL_RANGES: "
            "beyond it the scales of Eqs. (8)-(9) leave the floating-point range, or the "
            "value is not a physical one)")
    return a


def parse_physical(text: str, kind: str, what: str) -> float:
    """A dimensional quantity given as text: :func:`parse_number`, then :func:`physical`."""
    x = parse_number(text, what)
    return float(physical(what, x, kind))
