"""The ``viscoimpact`` command: one impact in physical units, or the inversion of own data.

``viscoimpact impact`` solves Eqs. (8)-(9) for a ball (diameter, density or mass) hitting a
polymer of effective modulus G_i and viscosity eta_i (approximation (7)) at one or more speeds,
through :func:`viscoimpact.scales.impact`, and prints e, K, t_i, beta, s and the model that
served K.  ``viscoimpact invert`` runs the "bring your own impact data" inversion of the
workflow (rules measurements_compute, measurements_bootstrap, measurements_plot) on one CSV
without Snakemake, writing the same files.  Library imports happen inside the commands, so
``--help`` and ``--version`` do not load the solver, and ``impact`` does not load xarray or
matplotlib.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

from . import __version__

PROG = "viscoimpact"
#: bounds of the options of ``invert``, those of workflow/schemas/measurements.schema.yaml
GRID_POINTS = (10, 10000)
BOOTSTRAP_RESAMPLES = (0, 100000)
SEED = (0, 4294967295)
MODEL_TOLERANCE = (1e-4, 0.3)  # viscoimpact.ladder.TOL_RANGE
#: the materials and codes of ``export`` (viscoimpact.replication.contact_laws MATERIALS,
#: CODES; spelled out so that ``--help`` does not import the library)
EXPORT_MATERIALS = ("BR", "NR", "PMMA", "PS")
EXPORT_CODES = ("lammps", "liggghts", "yade", "mercurydpm", "chrono", "drake", "simbody",
                "musen")
#: number of speeds of export's restitution table
EXPORT_TABLE_SPEEDS = 15
#: most speeds one ``impact`` call solves for (``--n``)
MAX_SPEEDS = 100000


# --- option types: each names its quantity and unit, argparse adds the option's name --------


def _number(text: str) -> float:
    """A real, finite, ASCII decimal number (viscoimpact.checks.parse_number)."""
    from .checks import parse_number

    try:
        return parse_number(text, "the value")
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def _in_range(what: str, text: str, x: float, kind: str | None) -> float:
    if kind is not None:
        from .checks import physical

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
        from .checks import parse_integer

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
    from .files import check_output_dir

    try:
        return check_output_dir(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


# --- the parser ------------------------------------------------------------------------------


def _add_impact(sub) -> None:
    """The ``impact`` subcommand."""
    imp = sub.add_parser(
        "impact",
        help="e, K, t_i, beta, s of a ball hitting a polymer (Eqs. 8-9, 14)",
        description=(
            "Solve the impact of a ball on a polymer with G(t) = eta_i delta(t) + G_i "
            "(approximation (7)) by Eqs. (8)-(9) and print, per speed, the coefficient of "
            "restitution of velocities e = sqrt(K), the energy ratio K, the durations t_i and "
            "t_m, the maximal approach h_m, beta = eta_i/(G_i t_i), the similarity parameter s "
            "= g2/g1^(3/5), the dynamic head rho U0^2/(2 G_i) with its small-strain flag "
            "(<= 0.03, the paper's experiments), and the model that served K."),
        epilog=("example: viscoimpact impact --diameter 0.01 --density 7800 --speed 1 "
                "--modulus 1e6 --viscosity 50 --poisson 0.5"),
    )
    imp.add_argument("--diameter", required=True, type=_positive("ball diameter", "length"),
                     metavar="D", help="ball diameter, m (R = D/2 is the radius of curvature)")
    ball = imp.add_mutually_exclusive_group(required=True)
    ball.add_argument("--density", type=_positive("ball density", "density"), metavar="RHO",
                      help="density of the (homogeneous) ball, kg/m^3")
    ball.add_argument("--mass", type=_positive("ball mass", "mass"), metavar="M",
                      help="mass of the ball, kg (instead of --density)")
    speed = imp.add_mutually_exclusive_group(required=True)
    speed.add_argument("--speed", nargs="+", type=_positive("impact speed", "speed"), metavar="U0",
                       help="impact speed(s), m/s")
    speed.add_argument("--speed-range", nargs=2, type=_positive("impact speed", "speed"),
                       metavar=("UMIN", "UMAX"),
                       help="impact speeds from UMIN to UMAX, m/s, log-spaced (see --n)")
    imp.add_argument("--n", type=_integer("number of speeds", 2, MAX_SPEEDS), metavar="N",
                     help="number of speeds of --speed-range (default 6)")
    imp.add_argument("--modulus", required=True, type=_positive("shear modulus", "modulus"),
                     metavar="G",
                     help="effective shear modulus G_i of the polymer, Pa")
    imp.add_argument("--viscosity", required=True, type=_non_negative("viscosity", "viscosity"),
                     metavar="ETA",
                     help="effective viscosity eta_i of the polymer, Pa s (0: elastic, Hertz)")
    imp.add_argument("--poisson", required=True, type=_poisson, metavar="NU",
                     help="Poisson ratio of the polymer, dimensionless, in [0, 0.5] (0.5: rubber)")
    imp.add_argument("--tolerance", type=_tolerance, metavar="TOL",
                     help=("relative error allowed in K, dimensionless: serve K (and e) by "
                           "the cheapest of Eq. (11), Eq. (12), the interpolant and the solver "
                           "within TOL "
                           "(viscoimpact.universal.k_to_tolerance); default: the solver. "
                           "t_i, beta and s always come from the solver"))
    fmt = imp.add_mutually_exclusive_group()
    fmt.add_argument("--csv", action="store_const", const="csv", dest="format",
                     help="print CSV (header with units in the column names)")
    fmt.add_argument("--json", action="store_const", const="json", dest="format",
                     help="print JSON (inputs and one record per speed, SI units)")
    imp.set_defaults(format="table", run=_impact, subparser=imp)
    _material_options(imp)


def _add_invert(sub) -> None:
    """The ``invert`` subcommand (the options of a measurements entry)."""
    inv = sub.add_parser(
        "invert",
        help="invert own ball-drop data for beta(t_i), G_i, eta_i, H (Eq. 10), no Snakemake",
        description=(
            "Invert a CSV of impacts (columns ball_diameter_m, ball_density_kg_m3, speed_m_s, "
            "contact_time_s and K or e; docs/own-data.md) as the workflow's "
            "measurements rules do, and write into DIR the files of results/measurements/"
            "<name>/: spectrum.nc, bootstrap.nc (unless --bootstrap 0), spectrum.png, "
            "spectrum.pdf and spectrum_numbers.rst."),
        epilog="example: viscoimpact invert viscoimpact:examples/br_synthetic.csv --poisson 0.5 "
               "--out out (viscoimpact:NAME: a data file shipped in the package)",
    )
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

    _add_impact(sub)
    _add_invert(sub)

    exp = sub.add_parser(
        "export",
        help="contact parameters of DEM and multibody codes matching the paper's model",
        description=(
            "Write the contact parameters each code takes (its own parameter names, SI units, "
            "the speed at which they were matched, the realised e and t_c) so that its "
            "contact law reproduces the paper's impact model at --speed-ref for this ball and "
            "material, one <code>.json per code, and restitution_table.csv: the model's e(U0), "
            "t_i(U0), K, beta for codes that accept a table "
            "(viscoimpact.replication.contact_laws.write_exports)."),
        epilog=("example: viscoimpact export --material NR --diameter 0.0254 --density 7800 "
                "--speed-ref 0.2 --code all --out out"),
    )
    mat = exp.add_mutually_exclusive_group(required=True)
    mat.add_argument("--material", choices=EXPORT_MATERIALS,
                     help=("one of the paper's materials (data/materials.yaml): BR with "
                           "Eq. (10)'s moduli, NR, PMMA, PS"))
    mat.add_argument("--modulus", type=_positive("shear modulus", "modulus"), metavar="G",
                     help="effective shear modulus G_i of a user material, Pa (with --viscosity)")
    mat.add_argument("--fitted", type=Path, metavar="NC",
                     help=("a material fitted by 'viscoimpact invert' or the measurements rules:"
                           " its spectrum.nc (T, q, C of Eq. 10 in its attributes)"))
    exp.add_argument("--viscosity", type=_non_negative("viscosity", "viscosity"), metavar="ETA",
                     help="effective viscosity eta_i of the user material, Pa s")
    exp.add_argument("--poisson", type=_poisson, metavar="NU",
                     help=("Poisson ratio of the polymer, dimensionless, in [0, 0.5]; "
                           "required with --modulus or --fitted, "
                           "default 0.5 for the paper's materials"))
    exp.add_argument("--diameter", required=True, type=_positive("ball diameter", "length"),
                     metavar="D",
                     help="ball diameter, m (R = D/2)")
    exp.add_argument("--density", required=True, type=_positive("ball density", "density"),
                     metavar="RHO",
                     help="ball density, kg/m^3 (a steel ball on rubber: 7800)")
    exp.add_argument("--speed-ref", required=True, type=_positive("reference speed", "speed"),
                     metavar="U", help="speed at which the laws are matched to the model, m/s")
    exp.add_argument("--speed-range", nargs=2, type=_positive("impact speed", "speed"),
                     metavar=("UMIN", "UMAX"),
                     help=("the speed range, m/s, 15 log-spaced (default: U/5 to 5 U): each "
                           "variant is also matched by least squares in e over it (beside the "
                           "match at --speed-ref), both with their largest error in e there; "
                           "the speeds of restitution_table.csv and of the Kelvin-Voigt fit"))
    exp.add_argument("--code", required=True, choices=(*EXPORT_CODES, "all"),
                     help="the code to write parameters for, or all")
    exp.add_argument("--out", required=True, type=_out_dir, metavar="DIR",
                     help="directory for the files (created if missing)")
    exp.set_defaults(run=_export, subparser=exp)

    comp = sub.add_parser(
        "compile",
        help="compile every solver once for this machine (make venv runs it)",
        description=("Compile the numba kernels of every solver (the impact solver and its "
                     "native object, Kelvin-Voigt, the full hereditary model, the universal "
                     "curve) into the cache, so that later processes start fast and silent "
                     "(viscoimpact.warmup.compile_all)."),
    )
    comp.set_defaults(run=_compile, subparser=comp)
    return p


def _compile(_parser: argparse.ArgumentParser, _args: argparse.Namespace) -> int:
    from .warmup import compile_all

    times = compile_all()
    print(f"compiled in {sum(times.values()):.1f} s")
    return 0


# --- impact ----------------------------------------------------------------------------------

#: output columns of ``impact``: key (CSV/JSON), table header with units
COLUMNS = (
    ("speed_m_s", "U0 [m/s]"),
    ("e", "e [-]"),
    ("K", "K [-]"),
    ("t_i_s", "t_i [s]"),
    ("t_m_s", "t_m [s]"),
    ("h_m_m", "h_m [m]"),
    ("beta", "beta [-]"),
    ("s", "s [-]"),
    ("dynamic_head", "rhoU0^2/2G [-]"),
    ("small_strain", "small strain"),
    ("model", "model of K"),
    ("K_rel_error_bound", "K rel. error"),
)


def _speeds(parser: argparse.ArgumentParser, args: argparse.Namespace) -> list[float]:
    if args.speed is not None:
        if args.n is not None:
            parser.error("argument --n: only with --speed-range (it counts its speeds)")
        return list(args.speed)
    lo, hi = args.speed_range
    if not lo < hi:
        parser.error(f"argument --speed-range: UMIN must be < UMAX; got {lo!r} {hi!r}")
    import numpy as np

    return np.geomspace(lo, hi, 6 if args.n is None else args.n).tolist()


def _records(args: argparse.Namespace, speeds: Sequence[float]) -> tuple[dict, list]:
    """Inputs and one record per speed of the ``impact`` command (SI units)."""
    import numpy as np

    from .scales import impact
    from .universal import MODELS, SOLVER_ERROR_BOUND, k_to_tolerance

    R = 0.5 * args.diameter
    kw = {"rho": args.density} if args.density is not None else {"M": args.mass}
    U0 = np.asarray(speeds, float)
    d = impact(args.modulus, args.viscosity, R, U0, args.poisson, **kw)
    K, e = d.K, d.e
    model = np.array(["solver"] * U0.size, dtype=object)
    bound = np.full(U0.size, SOLVER_ERROR_BOUND)
    if args.tolerance is not None:
        served = k_to_tolerance(d.beta, args.tolerance)
        K, e = served["K"], np.sqrt(served["K"])
        model = np.array([MODELS[c] for c in served["model"]], dtype=object)
        bound = served["bound"]
    mass = args.mass if args.mass is not None else 4.0 / 3.0 * math.pi * args.density * R**3
    inputs = {
        "diameter_m": args.diameter, "radius_m": R,
        "density_kg_m3": args.density, "mass_kg": mass,
        "modulus_Pa": args.modulus, "viscosity_Pa_s": args.viscosity,
        "poisson_ratio": args.poisson, "tolerance": args.tolerance,
        "solver": "viscoimpact.scales.impact (Eqs. 8-9 at the paper's G0 = G_i + eta_i/t0)",
    }
    rows = []
    for j in range(U0.size):
        rows.append({
            "speed_m_s": float(U0[j]), "e": float(e[j]), "K": float(K[j]),
            "t_i_s": float(d.t_i[j]), "t_m_s": float(d.t_m[j]), "h_m_m": float(d.h_m[j]),
            "beta": float(d.beta[j]), "s": float(d.s[j]),
            "dynamic_head": float(d.dynamic_head[j]), "small_strain": bool(d.small_strain[j]),
            "model": str(model[j]), "K_rel_error_bound": float(bound[j]),
        })
    return inputs, rows


def _table(inputs: dict, rows: list[dict]) -> str:
    ball = (f"density {inputs['density_kg_m3']:g} kg/m^3" if inputs["density_kg_m3"] is not None
            else "mass given")
    head = [
        f"# {PROG} {__version__}: ball of diameter {inputs['diameter_m']:g} m "
        f"(R = {inputs['radius_m']:g} m), {ball}, M = {inputs['mass_kg']:.6g} kg",
        f"# polymer: G_i = {inputs['modulus_Pa']:g} Pa, eta_i = {inputs['viscosity_Pa_s']:g} "
        f"Pa s, nu = {inputs['poisson_ratio']:g}",
    ]

    def cell(v) -> str:
        if isinstance(v, bool):
            return "yes" if v else "NO"
        if isinstance(v, float):
            return f"{v:.6g}"
        return str(v)

    cells = [[cell(r[k]) for k, _ in COLUMNS] for r in rows]
    widths = [max(len(h), *(len(c[i]) for c in cells)) for i, (_, h) in enumerate(COLUMNS)]
    lines = ["  ".join(h.rjust(w) for (_, h), w in zip(COLUMNS, widths, strict=True))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)) for row in cells]
    return "\n".join(head + lines) + "\n"


def _csv(rows: list[dict]) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=[k for k, _ in COLUMNS], lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (repr(v) if isinstance(v, float) else str(v).lower()
                        if isinstance(v, bool) else v) for k, v in r.items()})
    return buf.getvalue()


def _impact(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    if args.material is not None:
        return _impact_material(parser, args)
    for opt, v in (("--modulus", args.modulus), ("--viscosity", args.viscosity)):
        if v is None:
            parser.error(f"the following arguments are required: {opt} (or --material FILE)")
    speeds = _speeds(parser, args)
    from .model import S_MAX
    from .scales import similarity_parameter

    kw = {"rho": args.density} if args.density is not None else {"M": args.mass}
    s = max(float(similarity_parameter(args.modulus, args.viscosity, 0.5 * args.diameter, u,
                                       args.poisson, **kw)) for u in speeds)
    if not s <= S_MAX:
        parser.error(
            f"argument --viscosity: {args.viscosity!r} Pa s is too large for this --modulus, "
            f"--diameter, --speed and ball: s = g2/g1^(3/5) = {s:.3g} exceeds {S_MAX:g} "
            f"(K < 1e-100, Eq. 12)")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        inputs, rows = _records(args, speeds)
    for w in caught:
        print(f"{PROG} impact: warning: {w.message}", file=sys.stderr)
    if args.format == "json":
        print(json.dumps({"version": __version__, "inputs": inputs, "impacts": rows}, indent=2))
    elif args.format == "csv":
        sys.stdout.write(_csv(rows))
    else:
        sys.stdout.write(_table(inputs, rows))
    return 0


# --- impact --material: a real material from a file (issue 22) --------------------------------

#: formats of --material-format (viscoimpact.material_files.FORMATS; spelled out so that
#: --help does not import the library)
MATERIAL_FORMATS = ("master", "relaxation", "prony", "abaqus", "law")
#: output columns of ``impact --material``: key (CSV/JSON), table header with units
MATERIAL_COLUMNS = (
    ("speed_m_s", "U0 [m/s]"),
    ("e", "e [-]"),
    ("K", "K [-]"),
    ("t_i_s", "t_i [s]"),
    ("energy_lost_J", "lost [J]"),
    ("tan_delta", "tan d(w_i) [-]"),
    ("omega_i_rad_s", "w_i [rad/s]"),
    ("level", "rung"),
    ("bound", "rel. bound"),
    ("K_7", "K of (7)"),
)


def _material_options(imp: argparse.ArgumentParser) -> None:
    """--material FILE and its options on ``impact``; --modulus and --viscosity become
    required only without it."""
    g = imp.add_argument_group("a material from a file (instead of --modulus, --viscosity)")
    g.add_argument("--material", type=Path, metavar="FILE",
                   help=("material file: a DMA master curve, a relaxation curve, a Prony "
                         "series (pyvisco CSV), an Abaqus *VISCOELASTIC card or a law YAML "
                         "(docs/your-material.md); K, t_i through the ladder (7) -> "
                         "loss-tangent rule -> full hereditary model within --tolerance"))
    g.add_argument("--material-format", choices=MATERIAL_FORMATS, metavar="FORMAT",
                   help=f"format of --material, one of {', '.join(MATERIAL_FORMATS)} "
                        "(default: from its suffix and names row)")
    g.add_argument("--modulus-unit", choices=("Pa", "kPa", "MPa", "GPa"), default="Pa",
                   help="unit of the moduli of an Abaqus card (default Pa)")
    for action in imp._actions:
        if action.dest in ("modulus", "viscosity"):
            action.required = False


def _impact_material(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    for opt, v in (("--modulus", args.modulus), ("--viscosity", args.viscosity)):
        if v is not None:
            parser.error(f"argument {opt}: not with --material (the file carries the moduli)")
    speeds = _speeds(parser, args)
    from .material_files import MaterialFileError, impacts_of, read_material

    R = 0.5 * args.diameter
    mass = args.mass if args.mass is not None else 4.0 / 3.0 * math.pi * args.density * R**3
    tol = 1e-2 if args.tolerance is None else args.tolerance
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            mat = read_material(args.material, args.material_format, nu=args.poisson,
                                modulus_unit=args.modulus_unit)
        except MaterialFileError as err:
            parser.error(f"argument --material: {err}")
        rows = impacts_of(mat, mass, R, speeds, args.poisson, tol)
    for w in caught:
        print(f"{PROG} impact: warning: {w.message}", file=sys.stderr)
    inputs = {
        "diameter_m": args.diameter, "radius_m": R, "density_kg_m3": args.density,
        "mass_kg": mass, "poisson_ratio": args.poisson, "tolerance": tol,
        "material_file": str(args.material), "material_format": mat.format,
        "modulus": mat.modulus, "time_range_s": mat.time_range, "fit": mat.fit,
        "notes": list(mat.notes),
        "solver": "viscoimpact.ladder.restitution (rungs: approx7, loss_tangent, full)",
    }
    if args.format == "json":
        print(json.dumps({"version": __version__, "inputs": inputs, "impacts": rows}, indent=2))
        return 0
    if args.format == "csv":
        import csv
        import io

        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in r.items()})
        sys.stdout.write(buf.getvalue())
        return 0
    head = [f"# {PROG} {__version__}: ball of diameter {args.diameter:g} m, M = {mass:.6g} kg, "
            f"nu = {args.poisson:g}, tolerance {tol:g}",
            f"# material: {args.material} ({mat.format})"]
    head += [f"#   {n}" for n in mat.notes]
    if mat.time_range is not None:
        head.append(f"#   data cover {mat.time_range[0]:.3g}-{mat.time_range[1]:.3g} s "
                    f"({mat.decades:.3g} decades)")
    cells = [[f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k])
              for k, _ in MATERIAL_COLUMNS] for r in rows]
    widths = [max(len(h), *(len(c[i]) for c in cells))
              for i, (_, h) in enumerate(MATERIAL_COLUMNS)]
    lines = ["  ".join(h.rjust(w) for (_, h), w in zip(MATERIAL_COLUMNS, widths, strict=True))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)) for row in cells]
    sys.stdout.write("\n".join(head + lines) + "\n")
    return 0


# --- invert ----------------------------------------------------------------------------------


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
    from . import runs
    from .measurements.read import MeasurementsError

    given = str(args.csv)  # as the config entry's file records it
    if given.startswith("viscoimpact:"):  # a shipped file, as in the workflow's config
        from .materials import shipped_data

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
        from .materials import load_materials
        from .measurements.invert import NU_RUBBER, paper_br_law

        paper = paper_br_law(load_materials(), nu=NU_RUBBER)
    # an approx7_warning is the library's MeasurementsWarning (on stderr)
    try:
        written = runs.invert_file(args.csv, entry, out, paper, say=_say, imp=imp)
    except MeasurementsError as err:
        parser.error(f"argument CSV: {_cli_terms(err)}")
    for path in written:
        print(f"wrote {path}")
    return 0


# --- export ----------------------------------------------------------------------------------


def _fitted_material(parser: argparse.ArgumentParser, path: Path):
    """The (T, q, C) law of Eq. (10) of a spectrum.nc as a contact_laws.ImpactMaterial."""
    from functools import partial

    from .replication.contact_laws import ImpactMaterial
    from .spectrum import effective_viscosity, relaxation_modulus

    if not path.is_file():
        parser.error(f"argument --fitted: no such file: {str(path)!r}")
    import xarray as xr

    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            a = dict(ds.attrs)
    except (OSError, ValueError) as err:
        parser.error(f"argument --fitted: not a NetCDF file: {str(path)!r} ({err})")
    missing = [k for k in ("T_s", "q", "C_Pa") if k not in a]
    if missing:
        parser.error(f"argument --fitted: {str(path)!r} has no attribute(s) {missing} (not a "
                     "spectrum.nc of viscoimpact invert)")
    T, q, C = (float(a[k]) for k in ("T_s", "q", "C_Pa"))
    if not (0.0 < q < 1.0 and math.isfinite(T) and T > 0 and math.isfinite(C) and C >= 0):
        parser.error(f"argument --fitted: {str(path)!r}: T_s = {T!r}, q = {q!r}, C_Pa = {C!r} "
                     "are not a law of Eq. (10) (T > 0, 0 < q < 1, C >= 0)")
    return ImpactMaterial(
        str(a.get("measurement", path.stem)), partial(relaxation_modulus, T=T, q=q, C=C),
        partial(effective_viscosity, T=T, q=q, C=C), None,
        f"fitted (Eq. 10): T = {T:.6g} s, q = {q:.6g}, C = {C:.6g} Pa from {path}")


def _export(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    if args.modulus is not None or args.fitted is not None:
        if args.modulus is not None and args.viscosity is None:
            parser.error("argument --viscosity: required with --modulus (a user material)")
        if args.poisson is None:
            parser.error("argument --poisson: required with --modulus or --fitted (a user "
                         "material)")
        if args.fitted is not None and args.viscosity is not None:
            parser.error("argument --viscosity: only with --modulus (--fitted carries its own)")
    elif args.viscosity is not None:
        parser.error("argument --viscosity: only with --modulus (the paper's materials carry "
                     "their own)")
    speeds = None
    if args.speed_range is not None:
        lo, hi = args.speed_range
        if not lo < hi:
            parser.error(f"argument --speed-range: UMIN must be < UMAX; got {lo!r} {hi!r}")
        if not lo <= args.speed_ref <= hi:
            parser.error(f"argument --speed-ref: {args.speed_ref!r} m/s lies outside "
                         f"--speed-range {lo!r}-{hi!r} m/s")
    out: Path = args.out
    if out.exists() and not out.is_dir():
        parser.error(f"argument --out: not a directory: {str(out)!r}")
    import numpy as np

    from .replication import contact_laws as cl

    nu = args.poisson if args.poisson is not None else cl.DEFAULT_NU
    if args.material is not None:
        material = cl.paper_material(args.material, nu)
    elif args.fitted is not None:
        material = _fitted_material(parser, args.fitted)
    else:
        material = cl.ImpactMaterial(
            "user", args.modulus, args.viscosity, None,
            f"user: G_i = {args.modulus:g} Pa, eta_i = {args.viscosity:g} Pa s (constant)")
    if args.speed_range is not None:
        speeds = np.union1d(np.geomspace(*args.speed_range, EXPORT_TABLE_SPEEDS),
                            [args.speed_ref])
    R = 0.5 * args.diameter
    M = 4.0 / 3.0 * math.pi * args.density * R**3
    codes = EXPORT_CODES if args.code == "all" else (args.code,)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        parser.error(f"argument --out: cannot create {str(out)!r}: {err.strerror}")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        paths = cl.write_exports(out, material, M, R, args.speed_ref, codes=codes,
                                 speeds=speeds, nu=nu)
    for w in caught:
        print(f"{PROG} export: warning: {w.message}", file=sys.stderr)
    first = json.loads(paths[codes[0]].read_text(encoding="utf-8"))["target"]
    print(f"{material.name}: ball D = {args.diameter:g} m, M = {M:.6g} kg; the model at "
          f"U_ref = {args.speed_ref:g} m/s: e = {first['e']:.6g}, t_i = {first['t_i_s']:.6g} s")
    for code in codes:
        _print_speed_range(json.loads(paths[code].read_text(encoding="utf-8")))
    for path in paths.values():
        print(f"wrote {path}")
    return 0


def _print_speed_range(export: dict) -> None:
    """One line per variant: its largest error in e over the speed range, matched at
    --speed-ref and by least squares over the range."""
    for v in export["variants"]:
        sr = v["speed_range"]
        one, ls = sr["match_at_U_ref"], sr["least_squares"]
        print(f"  {export['code']}: {v['name']}: largest |e/e_model - 1| over "
              f"{sr['U_min_m_s']:.4g}-{sr['U_max_m_s']:.4g} m/s: "
              f"{100 * one['max_abs_rel_err_e']:.3g} % (matched at --speed-ref), "
              f"{100 * ls['max_abs_rel_err_e']:.3g} % (least squares over the range)")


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
