"""The paper's model beside each law over a speed range, the adequacy table, and the paper's
materials side by side (:mod:`viscoimpact.replication.contact_laws`)."""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np
import pandas as pd
import xarray as xr

from ... import __version__
from ...cf import cf_var as _var
from .calibration import _LINEAR, _calibrate
from .core import (
    DEFAULT_NU,
    LAWS,
    MATERIALS,
    RHO_STEEL,
    _speeds,
    _sphere_case,
    hertz_stiffness,
    model_impact,
    paper_case,
    paper_material,
)

# --------------------------------------------------------------------------------------------
# comparison
# --------------------------------------------------------------------------------------------

def _law_rows(laws, M: float, R: float, k: float, U: np.ndarray, i_ref: int, mod: dict,
              no_tension: bool, stiffness: str) -> tuple:
    """Each law calibrated at U_ref and evaluated over ``U``: (e_law, t_law, (e_input, chi,
    E*_law, k_linear), calibrated parameters by law)."""
    e_ref, t_ref = float(mod["e"][i_ref]), float(mod["t_i"][i_ref])
    G_ref, eta_ref = float(mod["G_i"][i_ref]), float(mod["eta_i"][i_ref])
    U_ref = float(U[i_ref])
    nL = len(laws)
    e_law = np.empty((nL, U.size))
    t_law = np.empty((nL, U.size))
    e_in = np.full(nL, np.nan)
    chi = np.full(nL, np.nan)
    E_law = np.full(nL, np.nan)
    k_lin = np.full(nL, np.nan)
    params = {}
    for i, law in enumerate(laws):
        kl = k
        for _ in range(30):
            cal = _calibrate(law, M, kl, e_ref, t_ref, U_ref, (U, mod["e"]), eta_ref / G_ref,
                             no_tension)
            e_law[i], t_law[i] = cal.evaluate(U)
            r = t_law[i, i_ref] / t_ref
            if stiffness == "modulus" or law in _LINEAR or abs(r - 1.0) < 1e-12:
                break
            kl *= r**2.5  # t_c ~ k^(-2/5) at fixed e (KV: A is refitted, so iterate)
        else:
            raise RuntimeError(f"{law}: k matching t_i at U_ref did not converge")
        if law in _LINEAR:
            k_lin[i] = cal.params["k_lin"]
        else:
            E_law[i] = kl / (4.0 / 3.0 * np.sqrt(R))
        e_in[i] = cal.params.get("e_input", np.nan)
        chi[i] = cal.params.get("chi", np.nan)
        params[law] = {key: float(v) for key, v in cal.params.items()}
    return e_law, t_law, (e_in, chi, E_law, k_lin), params


def _comparison_dataset(mat, mod: dict, U: np.ndarray, i_ref: int, laws: list, e_law, t_law,
                        per_law: tuple, attrs: dict) -> xr.Dataset:
    """:func:`compare_laws`'s Dataset from the model and the laws' rows."""
    e_in, chi, E_law, k_lin = per_law
    rel_e = e_law / mod["e"][None, :] - 1.0
    rel_t = t_law / mod["t_i"][None, :] - 1.0
    sp = ("speed",)
    ls = ("law", "speed")
    ds = xr.Dataset(
        {
            "e_model": _var(sp, mod["e"], "restitution coefficient e = sqrt(K), paper's model "
                            "Eqs. (8)-(9)" + (" with Eq. (10) moduli, self-consistent t_i"
                                              if mat.time_dependent else ""), "1"),
            "t_model": _var(sp, mod["t_i"], "impact duration t_i, paper's model", "s"),
            "K_model": _var(sp, mod["K"], "energy ratio K, paper's model", "1"),
            "beta_model": _var(sp, mod["beta"], "beta = eta_i/(G_i t_i), paper's model", "1"),
            "s_model": _var(sp, mod["s"], "similarity parameter s = g2/g1^(3/5)", "1"),
            "G_i_model": _var(sp, mod["G_i"], "effective modulus G_i at the impact", "Pa"),
            "eta_i_model": _var(sp, mod["eta_i"], "effective viscosity eta_i at the impact",
                                "Pa s"),
            "e_law": _var(ls, e_law, "restitution coefficient of the contact law", "1"),
            "t_law": _var(ls, t_law, "contact time of the contact law (force acting)", "s"),
            "rel_err_e": _var(ls, rel_e, "e_law/e_model - 1", "1"),
            "rel_err_t": _var(ls, rel_t, "t_law/t_model - 1", "1"),
            "e_input": _var(("law",), e_in, "restitution coefficient entered in the law "
                            "(= model e at U_ref; NaN: not an input of the law)", "1"),
            "chi": _var(("law",), chi, "chi(e_ref) of the multibody Hertz law (NaN: other "
                        "laws)", "1"),
            "E_star_law": _var(("law",), E_law, "E* of the Hertz law, k = (4/3) E* sqrt(R) "
                               "(NaN: linear laws)", "Pa"),
            "k_linear_law": _var(("law",), k_lin, "stiffness of the linear laws (NaN: Hertz "
                                 "laws)", "N/m"),
            "e_at_ref": _var(("law",), e_law[:, i_ref], "law's e at U_ref", "1"),
            "rel_err_e_at_ref": _var(("law",), rel_e[:, i_ref], "law's e/e_model - 1 at U_ref",
                                     "1"),
            "rel_err_t_at_ref": _var(("law",), rel_t[:, i_ref], "law's t_c/t_model - 1 at "
                                     "U_ref", "1"),
        },
        coords={"law": ("law", list(laws), {"long_name": "contact law", "units": "1"}),
                "speed": ("speed", U, {"long_name": "impact speed U0", "units": "m/s"})},
        attrs={"title": "Contact laws of DEM and multibody codes against the paper's impact "
                        "model", "material": mat.name, "material_source": mat.source,
               **attrs, "package_version": __version__},
    )
    return ds


def compare_laws(material, M: float, R: float, speeds, U_ref: float, nu: float = DEFAULT_NU,
                 *, no_tension: bool = False, stiffness: str = "modulus",
                 laws: Sequence[str] = LAWS) -> xr.Dataset:
    """The paper's model beside each contact law over ``speeds`` (m/s), the laws calibrated at
    ``U_ref`` (m/s) as users calibrate them (module docstring).

    ``material``: ``"BR"``, ``"NR"``, ``"PMMA"``, ``"PS"`` (:func:`paper_material`) or an
    :class:`ImpactMaterial`; ``M`` (kg), ``R`` (m): the sphere; ``nu``: Poisson ratio;
    ``no_tension``: clip the force at zero (Yade, Chrono, Simbody; LAMMPS ``limit_damping``,
    LIGGGHTS ``limitForce``) instead of letting it pull until ``d = 0`` (the codes' default
    elsewhere).  ``U_ref`` is added to the speed grid.  Calibration: ``e_ref``, ``t_ref`` the
    model's at ``U_ref``; the Hertz stiffness from the model's ``G_i`` there; the constant-e
    laws take ``e_ref`` as their input; the multibody laws ``chi(e_ref)`` with ``v0 = U_ref``;
    Kelvin-Voigt ``A`` by least squares in ``e`` over the grid; Drake's law exact at U_ref.
    ``stiffness``: ``"modulus"`` (the Hertz laws' k from the model's G_i at U_ref, as a user
    enters a modulus) or ``"duration"`` (each Hertz law's k rescaled so that its t_c equals the
    model's t_i at U_ref, which leaves only the speed dependence of t_c to compare; the
    Kelvin-Voigt A is refitted with it).

    Returns a Dataset over ``law`` x ``speed``: ``e_model``, ``t_model`` and the model's
    ``K``, ``beta``, ``s``, ``G_i``, ``eta_i``; ``e_law``, ``t_law``, ``rel_err_e``,
    ``rel_err_t``; per law ``e_input``, ``chi``, ``e_at_ref``, ``rel_err_e_at_ref``.
    """
    mat, nu, M, R, U_ref = _sphere_case(material, nu, M, R, U_ref)
    s = _speeds(speeds)
    if not (s[0] <= U_ref <= s[-1]):
        raise ValueError(f"U_ref must lie within the speed range [{s[0]:g}, {s[-1]:g}] m/s; "
                         f"got {U_ref!r}")
    if stiffness not in ("modulus", "duration"):
        raise ValueError(f"stiffness must be 'modulus' or 'duration'; got {stiffness!r}")
    bad = [w for w in laws if w not in LAWS]
    if bad or not laws:
        raise ValueError(f"laws must be a non-empty subset of {LAWS}; got {list(laws)!r}")
    U = np.union1d(s, [U_ref])
    i_ref = int(np.argmin(np.abs(U - U_ref)))
    mod = model_impact(mat, M, R, U, nu)
    e_ref, t_ref = float(mod["e"][i_ref]), float(mod["t_i"][i_ref])
    G_ref, eta_ref = float(mod["G_i"][i_ref]), float(mod["eta_i"][i_ref])
    k = hertz_stiffness(G_ref, R, nu)
    E_star = 2.0 * G_ref / (1.0 - nu)

    e_law, t_law, per_law, params = _law_rows(laws, M, R, k, U, i_ref, mod, no_tension,
                                              stiffness)
    return _comparison_dataset(mat, mod, U, i_ref, list(laws), e_law, t_law, per_law, {
        "M_kg": M, "R_m": R, "nu": nu, "U_ref_m_s": U_ref, "e_ref": e_ref,
        "t_ref_s": t_ref, "stiffness": stiffness, "G_ref_Pa": G_ref,
        "eta_ref_Pa_s": eta_ref, "E_star_Pa": E_star, "k_hertz_N_m1.5": k,
        "no_tension": int(no_tension), "calibration": json.dumps(params)})


def _range_within(U: np.ndarray, err: np.ndarray, i_ref: int, tol: float) -> tuple:
    ok = np.isfinite(err) & (np.abs(err) <= tol)
    if not ok[i_ref]:
        return np.nan, np.nan, False, False
    lo = i_ref
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    hi = i_ref
    while hi < U.size - 1 and ok[hi + 1]:
        hi += 1
    return float(U[lo]), float(U[hi]), lo == 0, hi == U.size - 1


def adequacy_table(ds: xr.Dataset, tolerances: Sequence[float] = (0.01, 0.1)) -> pd.DataFrame:
    """For each law and tolerance, the contiguous range of grid speeds around ``U_ref`` where
    the law is within the tolerance of the model, in ``e`` and in ``t_c``.

    Columns: ``material``, ``law``, ``quantity`` ("e" or "t_c"), ``tolerance``, ``U_low``,
    ``U_high`` (m/s; NaN if the law misses the tolerance at U_ref itself), ``whole_low``,
    ``whole_high`` (the range reaches that end of the grid), ``max_abs_rel_err`` (over the whole
    grid), ``rel_err_at_ref``.  The bounds are grid speeds (conservative to one grid step).
    """
    tols = [float(t) for t in np.atleast_1d(np.asarray(tolerances, dtype=float))]
    if not tols or any(not (np.isfinite(t) and t > 0) for t in tols):
        raise ValueError(f"tolerances must be positive numbers; got {tolerances!r}")
    for v in ("rel_err_e", "rel_err_t"):
        if v not in ds:
            raise ValueError(f"ds must come from compare_laws (no variable {v!r})")
    U = ds["speed"].values
    i_ref = int(np.argmin(np.abs(U - ds.attrs["U_ref_m_s"])))
    rows = []
    for law in ds["law"].values:
        for q, v in (("e", "rel_err_e"), ("t_c", "rel_err_t")):
            err = ds[v].sel(law=law).values
            for tol in tols:
                lo, hi, wl, wh = _range_within(U, err, i_ref, tol)
                rows.append({"material": ds.attrs["material"], "law": str(law), "quantity": q,
                             "tolerance": tol, "U_low": lo, "U_high": hi, "whole_low": wl,
                             "whole_high": wh, "max_abs_rel_err": float(np.nanmax(np.abs(err))),
                             "rel_err_at_ref": float(err[i_ref])})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------
# export

# --------------------------------------------------------------------------------------------
# the paper's materials side by side (results/models/contact_laws.nc)
# --------------------------------------------------------------------------------------------

#: per-material attributes of :func:`compare_laws` kept as variables over ``material``
_CASE_ATTRS = {
    "U_ref_m_s": ("U_ref", "reference speed at which the laws are calibrated", "m/s"),
    "e_ref": ("e_ref", "model's e at U_ref", "1"),
    "t_ref_s": ("t_ref", "model's t_i at U_ref", "s"),
    "M_kg": ("ball_mass", "ball mass M", "kg"),
    "R_m": ("ball_radius", "ball radius R", "m"),
    "nu": ("poisson_ratio", "Poisson ratio of the polymer", "1"),
    "G_ref_Pa": ("G_ref", "model's G_i at U_ref (the Hertz laws' modulus)", "Pa"),
    "eta_ref_Pa_s": ("eta_ref", "model's eta_i at U_ref", "Pa s"),
}


def paper_comparison(names: Sequence[str] = MATERIALS, n_speeds: int = 25,
                     nu: dict[str, float] | None = None, *, no_tension: bool = False,
                     data: dict | None = None, rho_steel: float = RHO_STEEL) -> xr.Dataset:
    """:func:`compare_laws` for the paper's materials with their balls and speeds
    (:func:`paper_case`: a 2.54 cm steel ball on BR, NR at 0.03-1.7 m/s; the PMMA and PS
    spheres at 35-200 m/s; laws calibrated at the geometric middle of each range), gathered
    over a ``material`` dimension; the speeds of a material are ``speed(material, point)``.

    ``nu``: Poisson ratio by material name (default :data:`DEFAULT_NU` for all);
    ``data``: the contents of data/materials.yaml (default: the shipped file);
    ``rho_steel``: density of the steel balls on BR and NR, kg/m^3 (config
    ``materials.density_steel``).
    """
    names = list(names)
    bad = [n for n in names if n not in MATERIALS]
    if bad or not names or len(set(names)) != len(names):
        raise ValueError(f"names must be distinct materials of {MATERIALS}; got {names!r}")
    if isinstance(n_speeds, bool) or not isinstance(n_speeds, int | np.integer) or n_speeds < 3:
        raise ValueError(f"n_speeds must be an integer >= 3; got {n_speeds!r}")
    nus = {n: DEFAULT_NU for n in names} | dict(nu or {})
    parts = []
    for n in names:
        c = paper_case(n, n_speeds=int(n_speeds), nu=nus[n], rho_steel=rho_steel)
        mat = c["material"] if data is None else paper_material(n, nus[n], data)
        ds = compare_laws(mat, c["M"], c["R"], c["speeds"], c["U_ref"], nus[n],
                          no_tension=no_tension)
        a = ds.attrs
        ds = ds.assign_coords(point=("speed", np.arange(ds.sizes["speed"])))
        ds = ds.swap_dims({"speed": "point"}).reset_coords("speed")
        for key, (var, long_name, units) in _CASE_ATTRS.items():
            ds[var] = ((), float(a[key]), {"long_name": long_name, "units": units})
        ds["material_source"] = ((), a["material_source"])
        ds["calibration"] = ((), a["calibration"])
        ds.attrs = {}
        parts.append(ds)
    out = xr.concat(parts, dim=pd.Index(np.array(names, dtype=object), name="material"),
                    join="outer",
                    combine_attrs="override", coords="minimal", compat="override")
    for var, long_name, units in (
            ("speed", "impact speed U0 (NaN: beyond this material's grid)", "m/s"),
            ("material", "the paper's material (data/materials.yaml)", "1"),
            ("point", "index of the speed on the material's grid", "1"),
            ("material_source", "where the material's moduli come from", "1"),
            ("calibration", "each law's calibrated parameters (JSON, SI)", "1")):
        out[var].attrs = {"long_name": long_name, "units": units}
    out.attrs = {
        "title": "Contact laws of DEM and multibody codes against the paper's impact model, "
                 "the paper's materials",
        "equations": "paper: Eqs. (8)-(9) with approximation (7), BR moduli from Eq. (10) at "
                     "the self-consistent t_i (Eq. 14); laws: viscoimpact.replication."
                     "contact_laws (formulas and sources in its docstring)",
        "solver": "paper's model: viscoimpact.scales.impact (Taylor series, rtol 1e-15); "
                  "laws: closed forms and quadratures, DOP853 rtol 1e-10 for hertz_const_e",
        "calibration": "constant-e laws: e = model's e at U_ref, linear stiffness from t_i("
                       "U_ref); Hertz laws: k = (4/3) E* sqrt(R) from the model's G_i at "
                       "U_ref; multibody laws: chi(e_ref), v0 = U_ref; Kelvin-Voigt A: least "
                       "squares in e over the speed range; Drake: e and t_c exact at U_ref",
        "no_tension": int(no_tension),
        "package_version": __version__,
    }
    return out


def case_dataset(ds: xr.Dataset, material: str) -> xr.Dataset:
    """The :func:`compare_laws`-shaped dataset of one material of :func:`paper_comparison`
    (dimension ``speed`` again, its attributes restored)."""
    sub = ds.sel(material=material)
    sub = sub.isel(point=np.flatnonzero(np.isfinite(sub["speed"].values)))
    attrs = {key: float(sub[var]) for key, (var, _l, _u) in _CASE_ATTRS.items()}
    sub = sub.drop_vars([v for v, _l, _u in _CASE_ATTRS.values()]
                        + ["material_source", "calibration", "material"])
    sub = sub.set_coords("speed").swap_dims({"point": "speed"}).drop_vars("point")
    return sub.assign_attrs(material=material, **attrs)


def paper_adequacy(ds: xr.Dataset, tolerances: Sequence[float] = (0.01, 0.1)) -> pd.DataFrame:
    """:func:`adequacy_table` of every material of :func:`paper_comparison`, one table."""
    return pd.concat([adequacy_table(case_dataset(ds, str(m)), tolerances)
                      for m in ds["material"].values], ignore_index=True)
