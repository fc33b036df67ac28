"""What every figure shares: the style, reproducible saving, and small label helpers.

Matplotlib runs on the non-interactive Agg backend.  The files carry no time stamp or version
string: PNG metadata drops ``Software``, PDF metadata drops ``CreationDate`` and ``Producer``,
and the SVG hash salt is fixed, so a rerun on the same machine gives identical bytes.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import matplotlib

matplotlib.use("Agg")

import matplotlib.figure  # noqa: E402
import matplotlib.ticker  # noqa: E402

from ..io import atomic_path  # noqa: E402

T = TypeVar("T")

#: Metadata written into every figure; ``None`` removes a key matplotlib would fill in.
PNG_METADATA = {"Software": None}
PDF_METADATA = {"Creator": "viscoimpact", "Producer": None, "CreationDate": None}

#: Style shared by all figures (applied with ``rc_context``, the global state is untouched).
STYLE = {
    "svg.hashsalt": "viscoimpact",
    "pdf.fonttype": 42,
    "font.size": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "savefig.dpi": 200,
}

#: Upper end of the linear beta axis of Fig. 2(a): K falls from 100 % to about 10 % there.
FIG2_LINEAR_BETA_MAX = 1.0


def save_figure(fig: matplotlib.figure.Figure, stem: str | os.PathLike) -> list[Path]:
    """Write ``stem.png`` and ``stem.pdf`` atomically with fixed metadata; return both paths."""
    stem = Path(stem)
    paths = []
    for ext, meta in (("png", PNG_METADATA), ("pdf", PDF_METADATA)):
        dest = stem.with_name(stem.name + "." + ext)
        with atomic_path(dest, suffix="." + ext) as tmp:
            fig.savefig(tmp, format=ext, metadata=dict(meta))
        paths.append(dest)
    return paths


def draw_and_save(draw: Callable[[T], matplotlib.figure.Figure], data: T,
                  stem: str | os.PathLike) -> list[Path]:
    """``draw(data)`` in :data:`STYLE`, written by :func:`save_figure` and closed; return the
    paths of ``stem.png`` and ``stem.pdf``."""
    import matplotlib.pyplot as plt

    with matplotlib.rc_context(STYLE):
        fig = draw(data)
        try:
            return save_figure(fig, stem)
        finally:
            plt.close(fig)


#: the x range of Fig. 3 (a), (b): the speeds of the data, widened by these factors below
#: and above (35-200 m/s -> 25-300 m/s)
FIG3_DATA_MARGIN = (1.4, 1.5)


_C = {"PMMA": "tab:blue", "PS": "tab:orange", "full": "tab:red", "NR": "tab:blue",
      "BR": "tab:red"}


def _sci(x: float, digits: int = 3) -> str:
    """x as m x 10^k in mathtext."""
    m, e = f"{x:.{digits - 1}e}".split("e")
    return rf"{m}\times10^{{{int(e)}}}"


def _pm(x: float, se: float, digits: int) -> str:
    """x with its standard error: 2 digits of the error beyond its first, or 1 sig. digit."""
    if se >= 10.0 ** -digits:
        return rf"{x:.{digits}f} $\pm$ {se:.{digits}f}"
    return rf"{x:.{digits}f} (s.e. {se:.0e})"


def _fit_label(c, c_se, n=None, n_se=None) -> str:
    if n is None:
        return rf"fit $c\,U_0^{{2.2}}$: $c$ = {_pm(c, c_se, 4)}"
    return rf"fit $c\,U_0^n$: $c$ = {c:.4f}, $n$ = {_pm(n, n_se, 3)}"


def log_axes(ax, xlabel: str, ylabel: str, title: str) -> None:
    """Log-log axes with their labels and a title at the left."""
    ax.set(xscale="log", yscale="log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, loc="left")


def _plain_log_ticks(ax, ticks, axis: str = "x") -> None:
    a = ax.xaxis if axis == "x" else ax.yaxis
    a.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
    a.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    a.set_minor_formatter(matplotlib.ticker.NullFormatter())
