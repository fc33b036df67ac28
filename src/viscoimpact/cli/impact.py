"""``viscoimpact impact``: one impact in physical units, from moduli or a material file."""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from .. import __version__
from .options import (
    MAX_SPEEDS,
    PROG,
    _integer,
    _non_negative,
    _poisson,
    _positive,
    _tolerance,
    add_diameter,
)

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


#: the ``impact`` subcommand's line in ``--help``, description and example (add_parser keywords)
COMMAND = {
    "help": "e, K, t_i, beta, s of a ball hitting a polymer (Eqs. 8-9, 14)",
    "description": (
        "Solve the impact of a ball on a polymer with G(t) = eta_i delta(t) + G_i "
        "(approximation (7)) by Eqs. (8)-(9) and print, per speed, the coefficient of "
        "restitution of velocities e = sqrt(K), the energy ratio K, the durations t_i and "
        "t_m, the maximal approach h_m, beta = eta_i/(G_i t_i), the similarity parameter s "
        "= g2/g1^(3/5), the dynamic head rho U0^2/(2 G_i) with its small-strain flag "
        "(<= 0.03, the paper's experiments), and the model that served K."),
    "epilog": ("example: viscoimpact impact --diameter 0.01 --density 7800 --speed 1 "
               "--modulus 1e6 --viscosity 50 --poisson 0.5"),
}


def add_options(imp: argparse.ArgumentParser) -> None:
    """The ``impact`` options."""
    add_diameter(imp, "ball diameter, m (R = D/2 is the radius of curvature)")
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

    from ..scales import impact
    from ..universal import MODELS, SOLVER_ERROR_BOUND, k_to_tolerance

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
    from ..model import S_MAX
    from ..scales import similarity_parameter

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
    from ..material_files import MaterialFileError, impacts_of, read_material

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
