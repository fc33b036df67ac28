"""Checks of the public API's array arguments: real numbers only, named in the error.

``np.asarray(x, dtype=float)`` accepts too much: it drops the imaginary part of a complex
array (with a warning only), reads datetime64 values as day counts, strings as numbers and
booleans as 0/1, and raises a bare ``OverflowError`` for an integer beyond the float range
(``10**400``).  :func:`real_array` refuses all of these with a ``ValueError`` naming the
argument, before any work is done.
"""

from __future__ import annotations

import numpy as np

#: dtype kinds accepted as real numbers: signed and unsigned integers, floats
REAL_KINDS = "iuf"

_KIND_NAMES = {"b": "boolean", "c": "complex", "M": "datetime64", "m": "timedelta64",
               "U": "string", "S": "bytes", "O": "object", "V": "structured"}


def _short(x, limit: int = 60) -> str:
    text = repr(x)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def real_array(name: str, x) -> np.ndarray:
    """``x`` as a float array if it holds real numbers only (Python or NumPy integers and
    floats); ``ValueError`` naming ``name`` otherwise.  Finiteness and range are left to the
    caller."""
    if isinstance(x, str | bytes) or x is None:
        raise ValueError(f"{name} must be a real number or an array of real numbers; "
                         f"got {_short(x)}")
    try:
        a = np.asarray(x)
    except (TypeError, ValueError, OverflowError) as err:
        raise ValueError(f"{name} must be a real number or an array of real numbers; "
                         f"got {_short(x)}") from err
    if a.dtype.kind not in REAL_KINDS:
        what = _KIND_NAMES.get(a.dtype.kind, str(a.dtype))
        hint = ""
        if a.dtype.kind == "O":
            flat = a.ravel()
            big = [v for v in flat[:1000] if isinstance(v, int) and not isinstance(v, bool)]
            if big:
                hint = " (an integer too large for a float? the largest is about 1.8e308)"
        elif a.dtype.kind == "c":
            hint = " (pass the real part explicitly if that is what you mean)"
        raise ValueError(f"{name} must be a real number or an array of real numbers; got "
                         f"{what} {_short(x)}{hint}")
    return a.astype(float)
