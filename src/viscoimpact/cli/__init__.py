"""The ``viscoimpact`` command: one impact in physical units, or the inversion of own data.

``viscoimpact impact`` solves Eqs. (8)-(9) for a ball (diameter, density or mass) hitting a
polymer of effective modulus G_i and viscosity eta_i (approximation (7)) at one or more speeds,
through :func:`viscoimpact.scales.impact`, and prints e, K, t_i, beta, s and the model that
served K.  ``viscoimpact invert`` runs the "bring your own impact data" inversion of the
workflow (rules measurements_compute, measurements_bootstrap, measurements_plot) on one CSV
without Snakemake, writing the same files.  Library imports happen inside the commands, so
``--help`` and ``--version`` do not load the solver, and ``impact`` does not load xarray or
matplotlib.  Parsing and printing only: one module per subcommand (:mod:`.impact`,
:mod:`.invert`, :mod:`.export`, each a ``COMMAND`` and an ``add_options``), the option types in
:mod:`.options`; the work is the library's (``invert``: :func:`viscoimpact.runs.invert_file`).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .. import __version__
from . import export, impact, invert
from .export import EXPORT_CODES as EXPORT_CODES
from .export import EXPORT_MATERIALS as EXPORT_MATERIALS
from .export import EXPORT_TABLE_SPEEDS as EXPORT_TABLE_SPEEDS
from .export import _export as _export
from .export import _fitted_material as _fitted_material
from .impact import COLUMNS as COLUMNS
from .impact import MATERIAL_COLUMNS as MATERIAL_COLUMNS
from .impact import MATERIAL_FORMATS as MATERIAL_FORMATS
from .impact import _impact as _impact
from .invert import _cli_terms as _cli_terms
from .invert import _invert as _invert
from .options import BOOTSTRAP_RESAMPLES as BOOTSTRAP_RESAMPLES
from .options import GRID_POINTS as GRID_POINTS
from .options import MAX_SPEEDS as MAX_SPEEDS
from .options import MODEL_TOLERANCE as MODEL_TOLERANCE
from .options import PROG
from .options import SEED as SEED


def build_parser() -> argparse.ArgumentParser:
    """The ``viscoimpact`` argument parser (subcommands ``impact``, ``invert``, ``export``,
    ``compile``)."""
    p = argparse.ArgumentParser(
        prog=PROG,
        description=("Impact of a ball on a viscoelastic polymer after 'Collision of polymer "
                     "particle with rigid barrier', Inzh.-Fiz. Zh. 51(6) 909-916 (1986). "
                     "All quantities in SI units."),
    )
    p.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, command, add_options in (("impact", impact.COMMAND, impact.add_options),
                                       ("invert", invert.COMMAND, invert.add_options),
                                       ("export", export.COMMAND, export.add_options),
                                       ("compile", COMPILE, _add_compile)):
        add_options(sub.add_parser(name, **command))
    return p


#: the ``compile`` subcommand's line in ``--help`` and description (add_parser keywords)
COMPILE = {
    "help": "compile every solver once for this machine (make venv runs it)",
    "description": ("Compile the numba kernels of every solver (the impact solver and its "
                    "native object, Kelvin-Voigt, the full hereditary model, the universal "
                    "curve) into the cache, so that later processes start fast and silent "
                    "(viscoimpact.warmup.compile_all)."),
}


def _add_compile(comp: argparse.ArgumentParser) -> None:
    """The ``compile`` options (none)."""
    comp.set_defaults(run=_compile, subparser=comp)


def _compile(_parser: argparse.ArgumentParser, _args: argparse.Namespace) -> int:
    from ..warmup import compile_all

    times = compile_all()
    print(f"compiled in {sum(times.values()):.1f} s")
    return 0


# --- entry point -----------------------------------------------------------------------------


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``viscoimpact`` command line with ``argv`` (default ``sys.argv[1:]``).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name.

    Returns
    -------
    int
        The exit status: 0 on success (and for ``--help``, ``--version``), 2 for a bad option
        or input file (the message, naming the option, goes to stderr; no traceback).
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        return int(args.run(args.subparser, args))
    except SystemExit as exit_:
        code = exit_.code
        return code if isinstance(code, int) else (0 if code is None else 2)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
