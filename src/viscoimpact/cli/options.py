"""The option types of the ``viscoimpact`` command and the bounds they check.

Each type names its quantity and unit; argparse adds the option's name.  No library import at
module level, so that ``--help`` and ``--version`` do not load the solver.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

PROG = "viscoimpact"
#: bounds of the options of ``invert``, those of workflow/schemas/measurements.schema.yaml
GRID_POINTS = (10, 10000)
BOOTSTRAP_RESAMPLES = (0, 100000)
SEED = (0, 4294967295)
MODEL_TOLERANCE = (1e-4, 0.3)  # viscoimpact.ladder.TOL_RANGE
#: most speeds one ``impact`` call solves for (``--n``)
MAX_SPEEDS = 100000


def _number(text: str) -> float:
    """A real, finite, ASCII decimal number (viscoimpact.checks.parse_number)."""
    from ..checks import parse_number

    try:
        return parse_number(text, "the value")
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def _in_range(what: str, text: str, x: float, kind: str | None) -> float:
    if kind is not None:
        from ..checks import physical

        try:
            physical(what, x, kind)
        except ValueError as err:
            raise argparse.ArgumentTypeError(f"{err}; got {text!r}") from None
    return x


def _positive(what: str, kind: str | None = None) -> Callable[[str], float]:
    """A number > 0; inside ``checks.PHYSICAL_RANGES[kind]`` if ``kind`` is given."""
    def parse(text: str) -> float:
        x = _number(text)
        if not x > 0:
            raise argparse.ArgumentTypeError(f"{what} must be > 0; got {text!r}")
        return _in_range(what, text, x, kind)

    parse.__name__ = what  # argparse's "invalid <name> value" if it ever reports it
    return parse


def _non_negative(what: str, kind: str | None = None) -> Callable[[str], float]:
    def parse(text: str) -> float:
        x = _number(text)
        if not x >= 0:
            raise argparse.ArgumentTypeError(f"{what} must be >= 0; got {text!r}")
        return _in_range(what, text, x, kind)

    parse.__name__ = what
    return parse


def _poisson(text: str) -> float:
    x = _number(text)
    if not 0.0 <= x <= 0.5:
        raise argparse.ArgumentTypeError(f"Poisson ratio must lie in [0, 0.5]; got {text!r}")
    return x


def _tolerance(text: str) -> float:
    x = _number(text)
    if not 0.0 < x < 1.0:
        raise argparse.ArgumentTypeError(f"relative tolerance must lie in (0, 1); got {text!r}")
    return x


def _model_tolerance(text: str) -> float:
    x = _number(text)
    lo, hi = MODEL_TOLERANCE
    if not lo <= x <= hi:
        raise argparse.ArgumentTypeError(f"model tolerance must lie in [{lo:g}, {hi:g}]; got "
                                         f"{text!r}")
    return x


def _integer(what: str, lo: int, hi: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        from ..checks import parse_integer

        try:
            n = parse_integer(text, what)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what} must be an integer; got {text!r}") from None
        if not lo <= n <= hi:
            raise argparse.ArgumentTypeError(f"{what} must lie in [{lo}, {hi}]; got {text!r}")
        return n

    parse.__name__ = what
    return parse


def _out_dir(text: str) -> Path:
    """An output folder: not empty, not ``/``, not a system folder (files.check_output_dir)."""
    from ..files import check_output_dir

    try:
        return check_output_dir(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def add_diameter(p: argparse.ArgumentParser, help: str) -> None:
    """``--diameter D``, the ball's diameter in m (``impact``, ``export``)."""
    p.add_argument("--diameter", required=True, type=_positive("ball diameter", "length"),
                   metavar="D", help=help)
