"""``viscoimpact invert``: the inversion of own impact data, as the workflow runs it."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

from .options import (
    BOOTSTRAP_RESAMPLES,
    GRID_POINTS,
    MODEL_TOLERANCE,
    SEED,
    _integer,
    _model_tolerance,
    _out_dir,
    _poisson,
    _positive,
)

#: the ``invert`` subcommand's line in ``--help``, description and example (add_parser keywords)
COMMAND = {
    "help": "invert own ball-drop data for beta(t_i), G_i, eta_i, H (Eq. 10), no Snakemake",
    "description": (
        "Invert a CSV of impacts (columns ball_diameter_m, ball_density_kg_m3, speed_m_s, "
        "contact_time_s and K or e; docs/own-data.md) as the workflow's "
        "measurements rules do, and write into DIR the files of results/measurements/"
        "<name>/: spectrum.nc, bootstrap.nc (unless --bootstrap 0), spectrum.png, "
        "spectrum.pdf and spectrum_numbers.rst."),
    "epilog": ("example: viscoimpact invert viscoimpact:examples/br_synthetic.csv "
               "--poisson 0.5 --out out (viscoimpact:NAME: a data file shipped in the package)"),
}


def add_options(inv: argparse.ArgumentParser) -> None:
    """The ``invert`` options (the options of a measurements entry)."""
    inv.add_argument("csv", metavar="CSV", type=Path,
                     help="impact file (SI units: m, kg/m^3, m/s, s; K or e dimensionless)")
    inv.add_argument("--poisson", required=True, type=_poisson, metavar="NU",
                     help=("Poisson ratio of the impacted polymer, dimensionless, in [0, 0.5] "
                           "(0.5: rubber)"))
    inv.add_argument("--out", required=True, type=_out_dir, metavar="DIR",
                     help="directory for the results (created if missing)")
    inv.add_argument("--name", metavar="NAME",
                     help="name of the measurement in the files and plot (default: CSV stem)")
    inv.add_argument("--grid-points", type=_integer("number of grid points", *GRID_POINTS),
                     default=200, metavar="N",
                     help=("number of log-spaced contact times t_i, s, at which the laws are "
                          "tabulated (default 200)"))
    inv.add_argument("--bootstrap", type=_integer("number of resamples", *BOOTSTRAP_RESAMPLES),
                     default=2000, metavar="N",
                     help="number of pairs-bootstrap resamples of the fit (0: none; default 2000)")
    inv.add_argument("--seed", type=_integer("seed", *SEED), default=1, metavar="SEED",
                     help="seed of the bootstrap's random numbers, an integer (default 1)")
    inv.add_argument("--law", choices=("spectrum", "constant", "prony"), default="spectrum",
                     help=("material law of the restitution-only fit (rows without contact "
                           "times): spectrum = Eq. (10), constant = constant G_i, eta_i; "
                           "prony = no family: a regularised Prony spectrum through the full "
                           "model (every row with a contact time, or --modulus as G_inf)"))
    inv.add_argument("--modulus", type=_positive("modulus", "modulus"), metavar="PA",
                     help=("a known modulus, Pa: G_i (constant) or the relaxed C (spectrum); "
                           "selects the restitution-only fit"))
    inv.add_argument("--modulus-kind", choices=("shear", "young"), default="shear",
                     help="--modulus is a shear (default) or Young's modulus")
    inv.add_argument("--gravity", type=_positive("gravity", "acceleration"), default=9.80665,
                     metavar="G",
                     help="g for drop heights and bounce intervals, m/s^2 (default 9.80665)")
    inv.add_argument("--model", choices=("approx7", "full", "auto"), default="auto",
                     help=("fit through approximation (7), the full hereditary model, or auto "
                           "(default): (7) where the ladder bounds its error within "
                           "--model-tolerance, the full model elsewhere (docs/own-data.md)"))
    inv.add_argument("--model-tolerance", type=_model_tolerance, default=0.01, metavar="TOL",
                     help=("relative error of (7) in K and t_i allowed, dimensionless, in "
                           f"[{MODEL_TOLERANCE[0]:g}, {MODEL_TOLERANCE[1]:g}] (default 0.01)"))
    inv.set_defaults(run=_invert, subparser=inv)


#: the library's messages name a measurement's config keys (the workflow's terms); from the
#: command line the options that set them
_CLI_TERMS = (("modulus_Pa", "--modulus"), ("modulus_kind", "--modulus-kind"),
              ("law: constant", "--law constant"), ("model: full", "--model full"),
              ("model_tolerance", "--model-tolerance"), ("gravity_m_s2", "--gravity"),
              ("bootstrap_resamples", "--bootstrap"), ("grid_points", "--grid-points"))


def _cli_terms(message: object) -> str:
    """``message`` with the config keys it names replaced by this command's options."""
    text = str(message)
    for key, option in _CLI_TERMS:
        text = re.sub(rf"(?<![\w-]){re.escape(key)}(?!\w)", option, text)
    return text


def _say(line: str) -> None:
    """A line of an inversion's report, in this command's terms."""
    print(_cli_terms(line))


def _invert(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    """Parse and print; the steps are :func:`viscoimpact.runs.invert_file`'s, as the
    workflow's measurements rules run them."""
    out: Path = args.out
    if out.exists() and not out.is_dir():
        parser.error(f"argument --out: not a directory: {str(out)!r}")
    if args.name is not None and not args.name.strip():
        parser.error("argument --name: must not be empty")
    from .. import runs
    from ..measurements.read import MeasurementsError

    given = str(args.csv)  # as the config entry's file records it
    if given.startswith("viscoimpact:"):  # a shipped file, as in the workflow's config
        from ..materials import shipped_data

        try:
            args.csv = shipped_data(str(args.csv).removeprefix("viscoimpact:"))
        except ValueError as err:  # a name out of the package's data folder
            parser.error(f"argument CSV: {err}")
    entry = runs.entry(args.name if args.name is not None else args.csv.stem, given,
                       args.poisson, grid_points=args.grid_points,
                       bootstrap_resamples=args.bootstrap, seed=args.seed, law=args.law,
                       modulus_Pa=args.modulus, modulus_kind=args.modulus_kind,
                       gravity_m_s2=args.gravity, model=args.model,
                       model_tolerance=args.model_tolerance)
    try:
        imp = runs.read(args.csv, entry, _say)
    except MeasurementsError as err:
        parser.error(f"argument CSV: {_cli_terms(err)}")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        parser.error(f"argument --out: cannot create {str(out)!r}: {err.strerror}")
    paper = None
    if runs.kind(imp, entry) == "spectrum":
        from ..materials import load_materials
        from ..measurements.invert import NU_RUBBER, paper_br_law

        paper = paper_br_law(load_materials(), nu=NU_RUBBER)
    # an approx7_warning is the library's MeasurementsWarning (on stderr)
    try:
        written = runs.invert_file(args.csv, entry, out, paper, say=_say, imp=imp)
    except MeasurementsError as err:
        parser.error(f"argument CSV: {_cli_terms(err)}")
    for path in written:
        print(f"wrote {path}")
    return 0
