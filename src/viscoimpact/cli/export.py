"""``viscoimpact export``: contact parameters of DEM and multibody codes."""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from pathlib import Path

from .options import PROG, _non_negative, _out_dir, _poisson, _positive, add_diameter

#: the materials and codes of ``export`` (viscoimpact.replication.contact_laws MATERIALS,
#: CODES; spelled out so that ``--help`` does not import the library)
EXPORT_MATERIALS = ("BR", "NR", "PMMA", "PS")
EXPORT_CODES = ("lammps", "liggghts", "yade", "mercurydpm", "chrono", "drake", "simbody",
                "musen")
#: number of speeds of export's restitution table
EXPORT_TABLE_SPEEDS = 15


#: the ``export`` subcommand's line in ``--help``, description and example (add_parser keywords)
COMMAND = {
    "help": "contact parameters of DEM and multibody codes matching the paper's model",
    "description": (
        "Write the contact parameters each code takes (its own parameter names, SI units, "
        "the speed at which they were matched, the realised e and t_c) so that its "
        "contact law reproduces the paper's impact model at --speed-ref for this ball and "
        "material, one <code>.json per code, and restitution_table.csv: the model's e(U0), "
        "t_i(U0), K, beta for codes that accept a table "
        "(viscoimpact.replication.contact_laws.write_exports)."),
    "epilog": ("example: viscoimpact export --material NR --diameter 0.0254 --density 7800 "
               "--speed-ref 0.2 --code all --out out"),
}


def add_options(exp: argparse.ArgumentParser) -> None:
    """The ``export`` options."""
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
    add_diameter(exp, "ball diameter, m (R = D/2)")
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


def _fitted_material(parser: argparse.ArgumentParser, path: Path):
    """The (T, q, C) law of Eq. (10) of a spectrum.nc as a contact_laws.ImpactMaterial."""
    from functools import partial

    from ..replication.contact_laws import ImpactMaterial
    from ..spectrum import effective_viscosity, relaxation_modulus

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

    from ..replication import contact_laws as cl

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
