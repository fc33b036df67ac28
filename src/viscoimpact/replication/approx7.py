"""How good is approximation (7)?  The full hereditary impact against the two-parameter model.

Approximation (7) replaces the relaxation spectrum by the elastic modulus of the modes slower
than the impact, ``G_i = G_eq + int_{t_i}^inf H dln lambda``, and the viscosity of the faster
ones, ``eta_i = int_0^{t_i} H dlambda``, both taken at the impact time itself, and then solves
Eqs. (8)-(9); t_i must therefore be found self-consistently.  Here this is compared with the
full hereditary problem (:mod:`viscoimpact.hereditary`) for

* the butyl rubber of the paper: the spectrum of Eq. (10), ``H = (1-q) G_i/(1 + (t/T)^q)`` with
  ``G_i = C (1 + (T/t)^q)^{(1-q)/q}``, ``T = 1.517e-3 s``, ``q = 0.362``, ``C = 0.87 G_e``,
  ``G_e = E/3`` (data/materials.yaml), and the equilibrium modulus C.  Eq. (10)'s viscosity
  ``eta_i = C T (1 + (t/T)^q)^{(1-q)/q}`` tends to ``C T`` as ``t -> 0`` while
  ``int_0^t H dlambda -> 0``: the paper's fit implies a Newtonian part ``C T = 616 Pa s`` on top
  of the spectrum.  It is kept (``dashpot=True``, as one fast mode) so that (7) applied to this
  material gives exactly the paper's G_i, eta_i, i.e. its Fig. 4 curves; steel balls of the
  paper's diameters and speeds (Southern & Thomas [11]) on a BR half-space;
* a one-mode solid ``G = G_inf + G_1 exp(-t/lambda)``: (7) is exact for ``lambda << t_i``
  (viscous) and ``lambda >> t_i`` (elastic); the chart shows how it fails in between.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from ..cf import cf_var, cf_vars
from ..hereditary_fast import solve_hereditary_fast
from ..io import progress
from ..ladder import impact_approx7 as _impact_approx7
from ..laws import Eq10Law, Prony
from ..materials import load_materials, quantity
from ..paper import PAPER
from ..scales import mass_speed_variable, sphere_mass

#: The full model is solved by the fast solver (exponential collocation, ~3 ms an impact for
#: the 37-mode BR series at rtol 1e-8, error ~3e-10 in K and t_i against Radau at rtol 1e-11:
#: results/bench/hereditary.nc); the Radau solver (viscoimpact.solve_hereditary_reference,
#: 0.5-3 s an impact) is the independent reference it is tested against
#: (tests/unit/test_hereditary.py).
HEREDITARY_SOLVER = (
    "viscoimpact.solve_hereditary_fast: Eqs. (1)-(6) for a Prony series; Lobatto IIIA "
    "collocation (5 nodes) in tau for u, y (stage 1) and u, y, zeta = y_m - x^2 (stage 2, Ting's "
    "form of Eq. 5), the memories convolved exactly with each exp(-t/lambda_k) (exponential "
    "collocation, no stiffness), numba"
)


def br_material(materials: dict | None = None, nu: float = 0.5,
                rho_steel: float = 7.8e3) -> dict:
    """BR and experiment constants from data/materials.yaml (SI): C, T, q, G_e, the Fig. 4b
    ball diameters and the speed range; ``nu`` and ``rho_steel``, which the paper does not
    give, are the config's materials.poisson_ratio_rubber and materials.density_steel."""
    m = load_materials() if materials is None else materials
    g_e = quantity(m, "materials.BR.tensile_modulus_minute") / 3.0  # shear minute modulus
    return {
        "T": quantity(m, "materials.BR.beta_T"), "q": quantity(m, "materials.BR.beta_q"),
        "G_e": g_e, "C": quantity(m, "materials.BR.C_over_Ge") * g_e,
        "nu": float(nu),
        "rho_steel": float(rho_steel),
        "diameters": quantity(m, "experiments.southern_thomas_1972.ball_diameters_fig4b"),
        "speed_range": quantity(m, "experiments.southern_thomas_1972.speed_range"),
    }


def br_grid(hereditary: dict, materials: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The (diameter, speed) grid of the BR comparison from config['hereditary']: its
    ``diameters`` (m) or, for ``"fig4b"``, the six balls of Fig. 4b; ``n_speeds`` log-spaced
    speeds over the experiments' range (data/materials.yaml)."""
    mat = br_material(materials)
    lo, hi = mat["speed_range"]
    speeds = np.logspace(np.log10(lo), np.log10(hi), int(hereditary["n_speeds"]))
    d = hereditary["diameters"]
    return np.asarray(mat["diameters"] if d == "fig4b" else d, dtype=float), speeds


def one_mode_grid(hereditary: dict) -> tuple[np.ndarray, np.ndarray]:
    """The (G_1/G_inf, lambda/t0) grid of the one-mode comparison from config['hereditary']."""
    lam = np.logspace(np.log10(hereditary["one_mode_lam_min"]),
                      np.log10(hereditary["one_mode_lam_max"]),
                      int(hereditary["one_mode_n_lam"]))
    return np.asarray(hereditary["one_mode_g1"], dtype=float), lam


def br_prony(C: float, T: float, q: float, lam_min: float, lam_max: float, per_decade: int,
             dashpot: bool = True) -> Prony:
    """Prony series of the BR relaxation modulus C [+ C T delta] + int H e^{-t/lam} dln lam
    (:meth:`viscoimpact.laws.Eq10Law.prony`)."""
    return Eq10Law(T, q, C, dashpot).prony(lam_min, lam_max, per_decade)


#: the bracket (s) of the self-consistent t_i of (7) for the paper's balls and speeds on BR
BR_BRACKET = (1e-9, 1e3)
#: approximation (7) (:func:`viscoimpact.ladder.impact_approx7`) over :data:`BR_BRACKET`
impact_approx7 = partial(_impact_approx7, bracket=BR_BRACKET)


def br_dataset(diameters, speeds, lam_min: float = 1e-9, lam_max: float = 1e3,
               per_decade: int = 3, rtol: float = 1e-8, dashpot: bool = True,
               materials: dict | None = None, nu: float = 0.5,
               rho_steel: float = 7.8e3, log=None) -> xr.Dataset:
    """Full hereditary model and approximation (7) for steel balls on BR, over diameter x
    speed: K, t_i of both, their relative differences, beta of (7).  ``rtol``: local tolerance
    of :func:`viscoimpact.solve_hereditary_fast` (config hereditary.rtol).  ``log``: a logger
    for progress lines (:func:`viscoimpact.io.progress`)."""
    mat = br_material(materials, nu=nu, rho_steel=rho_steel)
    C, T, q, nu = mat["C"], mat["T"], mat["q"], mat["nu"]
    law = Eq10Law(T, q, C, dashpot)
    prony = law.prony(lam_min, lam_max, per_decade)
    G_i, eta_i = law.approx7_moduli()
    d = np.asarray(diameters, dtype=float)
    v = np.asarray(speeds, dtype=float)
    shape = (d.size, v.size)
    out = {k: np.empty(shape) for k in ("K_full", "t_full", "K_7", "t_7", "beta_7", "s_7",
                                        "hm_full", "hend_full", "constraint")}
    pairs = [(i, j) for i in range(d.size) for j in range(v.size)]
    for i, j in pairs if log is None else progress(pairs, log, desc="BR impacts"):
        R = d[i] / 2
        M = float(sphere_mass(R, mat["rho_steel"]))
        a7 = impact_approx7(G_i, eta_i, M, R, float(v[j]), nu)
        h = solve_hereditary_fast(prony, M, R, float(v[j]), nu, rtol=rtol)
        out["K_full"][i, j], out["t_full"][i, j] = h.K, h.t_i
        out["hm_full"][i, j], out["hend_full"][i, j] = h.h_m, h.h_end
        out["constraint"][i, j] = h.constraint
        out["K_7"][i, j], out["t_7"][i, j] = a7["K"], a7["t_i"]
        out["beta_7"][i, j], out["s_7"][i, j] = a7["beta"], a7["s"]
    DS = ("diameter", "speed")
    ds = xr.Dataset(
        cf_vars({
            "K_full": (out["K_full"], "restitution coefficient, full hereditary model, Eqs. "
                       "(1)-(6)", "1"),
            "t_full": (out["t_full"], "impact duration, full hereditary model", "s"),
            "K_7": (out["K_7"], "restitution coefficient, approximation (7) + Eqs. (8)-(9) "
                    "(paper's Fig. 4b)", "1"),
            "t_7": (out["t_7"], "impact duration, approximation (7), self-consistent t_i "
                    "(paper's Fig. 4a)", "s"),
            "beta_7": (out["beta_7"], "beta = (T/t_i)^q of approximation (7)", "1"),
            "s_7": (out["s_7"], "s = g2/g1^(3/5) of approximation (7)", "1"),
            "hm_full": (out["hm_full"], "maximal indentation, full model", "m"),
            "hend_full": (out["hend_full"], "indentation at detachment, full model "
                          "(unrecovered surface)", "m"),
            "constraint": (out["constraint"], "max residual of Eq. (5) along stage 2, relative "
                           "to x_m^2", "1"),
        }, DS),
        coords={"diameter": ("diameter", d, {"long_name": "steel ball diameter", "units": "m"}),
                "speed": ("speed", v, {"long_name": "impact speed U0", "units": "m/s"})},
    )
    ds["dK"] = cf_var(DS, out["K_full"] / out["K_7"] - 1, "K_full/K_7 - 1", "1")
    ds["dt"] = cf_var(DS, out["t_full"] / out["t_7"] - 1, "t_full/t_7 - 1", "1")
    M = sphere_mass(d / 2, mat["rho_steel"])
    ds["X"] = cf_var(DS, mass_speed_variable(M[:, None], d[:, None] / 2, v[None, :]),
                     "(M^2/(R U0))^(1/5), the abscissa of Fig. 4a", "kg^(2/5) s^(1/5) m^(-2/5)")
    ds.attrs = {
        "title": "Approximation (7) against the full hereditary impact: steel balls on butyl "
                 "rubber",
        "paper": PAPER,
        "equations": "Eqs. (1)-(6) (full); Eq. (7) with Eq. (10) and Eqs. (8)-(9) (approximate)",
        "solver": HEREDITARY_SOLVER,
        "solver_rtol": float(rtol),
        "tolerance": (
            f"fast solver rtol {rtol:g}: within ~3e-10 (rtol 1e-8) to ~3e-8 (rtol 1e-6) of "
            "Radau at rtol 1e-11 in K, t_i (results/bench/hereditary.nc, "
            "tests/unit/test_hereditary.py); Prony discretisation of H: "
            f"{per_decade} modes per decade in [{lam_min:g}, {lam_max:g}] s, tails lumped "
            "(changes K by ~4e-6 against 6 per decade on [1e-11, 1e5])"
        ),
        "material": f"BR: C = {C:.6g} Pa (0.87 G_e, G_e = E/3), T = {T:g} s, q = {q:g}, "
                    f"nu = {nu:g}; Newtonian part C T {'kept' if dashpot else 'dropped'}; "
                    f"steel density {mat['rho_steel']:g} kg/m^3",
        "prony_modes": int(prony.G.size),
        "newtonian_part": "kept" if dashpot else "dropped",
        "package_version": __version__,
    }
    return ds


def one_mode_dataset(lam_over_t0, g1s, rtol: float = 1e-8, log=None) -> xr.Dataset:
    """One-mode solid G = G_inf (1 + g1 exp(-t/lambda)): full K, tau_i, and the two limits of
    (7), viscous (G_i = G_inf, eta_i = G_inf g1 lambda) and elastic (G_i = G_inf (1 + g1)),
    with (7)'s choice at the full t_i: viscous where lambda < t_i, elastic otherwise.
    ``rtol``: of :func:`viscoimpact.solve_hereditary_fast`.  ``log``: a logger for progress
    lines."""
    from ..model import solve_impact

    M, R, U0, nu, g_inf = 0.0343, 0.0127, 0.3, 0.5, 1.0e6  # any: the problem is dimensionless
    from ..scales import scales
    t0 = float(scales(g_inf, R, U0, nu, M=M).t0)
    lam_r = np.asarray(lam_over_t0, dtype=float)
    g1a = np.asarray(g1s, dtype=float)
    shape = (g1a.size, lam_r.size)
    K = np.empty(shape)
    tau = np.empty(shape)
    pairs = [(i, j) for i in range(g1a.size) for j in range(lam_r.size)]
    for i, j in pairs if log is None else progress(pairs, log, desc="one-mode impacts"):
        h = solve_hereditary_fast(Prony(g_inf, [g1a[i] * g_inf], [lam_r[j] * t0]), M, R, U0,
                                  nu, rtol=rtol)
        K[i, j], tau[i, j] = h.K, h.tau_i
    visc = solve_impact(1.0, g1a[:, None] * lam_r[None, :])
    elas = solve_impact(1.0 + g1a[:, None] + 0 * lam_r[None, :], 0.0)
    use_visc = lam_r[None, :] < tau
    K7 = np.where(use_visc, visc.K, elas.K)
    tau7 = np.where(use_visc, visc.tau_i, elas.tau_i)
    dims = ("g1", "lam")
    ds = xr.Dataset(
        {
            "K_full": (dims, K, {"long_name": "K, full hereditary model", "units": "1"}),
            "tau_full": (dims, tau, {"long_name": "tau_i, full model (t0 of G_inf)",
                                      "units": "1"}),
            "K_viscous": (dims, visc.K, {"long_name": "K of (7), all of G_1 viscous", "units":
                                         "1"}),
            "K_elastic": (dims, elas.K, {"long_name": "K of (7), all of G_1 elastic (= 1)",
                                         "units": "1"}),
            "tau_viscous": (dims, visc.tau_i, {"long_name": "tau_i, (7) viscous", "units": "1"}),
            "tau_elastic": (dims, elas.tau_i, {"long_name": "tau_i, (7) elastic", "units": "1"}),
            "K_7": (dims, K7, {"long_name": "K of (7): viscous if lambda < t_i else elastic",
                               "units": "1"}),
            "dK": (dims, K / K7 - 1, {"long_name": "K_full/K_7 - 1", "units": "1"}),
            "dtau": (dims, tau / tau7 - 1, {"long_name": "tau_full/tau_7 - 1", "units": "1"}),
            "lam_over_ti": (dims, lam_r[None, :] / tau, {"long_name": "lambda / t_i (full)",
                                                         "units": "1"}),
        },
        coords={"g1": ("g1", g1a, {"long_name": "G_1/G_inf", "units": "1"}),
                "lam": ("lam", lam_r, {"long_name": "lambda/t0 (t0 of Eqs. 8-9 with G_inf)",
                                       "units": "1"})},
        attrs={"title": "Approximation (7) for a one-mode solid G_inf + G_1 exp(-t/lambda)",
               "paper": PAPER, "solver": HEREDITARY_SOLVER, "solver_rtol": float(rtol),
               "package_version": __version__},
    )
    return ds


def gather(parts, dim: str) -> xr.Dataset:
    """Join datasets computed on disjoint pieces of a grid (the scattered jobs of
    approx7_compute: one BR diameter or one one-mode G_1 each) along ``dim``, in the order
    given.  The attributes must agree (same solver, settings, material); the result is the
    dataset a single call over the whole grid gives."""
    parts = list(parts)
    if not parts:
        raise ValueError(f"gather: no datasets to join along {dim!r}")
    first = parts[0].attrs
    for i, p in enumerate(parts[1:], start=1):
        if p.attrs != first:
            diff = sorted(k for k in set(first) | set(p.attrs) if first.get(k) != p.attrs.get(k))
            raise ValueError(f"gather: part {i} differs from part 0 in attributes {diff}")
    return xr.concat(parts, dim=dim, combine_attrs="override", data_vars="all",
                     coords="different", compat="equals", join="exact")


ALT_VARIANT = (
    "sensitivity run: the BR grid with the other reading of Eq. (10)'s viscosity at t -> 0 "
    "(Newtonian part C T kept or dropped; attribute newtonian_part) than config "
    "hereditary.dashpot, for the replication row approx7.K.max_over_range.other_dashpot"
)


def _verdict(rel: float, tol: float) -> str:
    return "agrees" if abs(rel) <= tol else "differs"


def approx7_rows(br: xr.Dataset, one: xr.Dataset, tol: float = 0.1,
                 br_alt: xr.Dataset | None = None) -> pd.DataFrame:
    """Rows for the replication table: (7) (the paper's method) against the full model; with
    ``br_alt`` (the BR grid with the other reading of the Newtonian part C T), a row saying
    whether the verdict depends on that reading."""
    rows = []
    d = br["diameter"].values
    v = br["speed"].values
    for i in range(d.size):
        for j in (0, v.size - 1):
            tag = f"d{100 * d[i]:.2f}cm_U{v[j]:.3g}"
            for q, unit, name in (("K", "1", "restitution coefficient K"),
                                  ("t", "s", "impact duration t_i")):
                p = float(br[f"{q}_7"][i, j])
                r = float(br[f"{q}_full"][i, j])
                rows.append({
                    "id": f"approx7.{q}.{tag}",
                    "quantity": f"{name}, steel ball {100 * d[i]:.2f} cm at {v[j]:.3g} m/s on "
                                "BR: paper's approximation (7) vs full hereditary Eqs. (1)-(6)",
                    "paper_value": p, "reproduced_value": r, "unit": unit,
                    "rel_diff": r / p - 1, "verdict": _verdict(r / p - 1, tol),
                    "note": "paper_value: (7) with Eq. (10) G_i, eta_i (its Fig. 4 curves, "
                            "recomputed); reproduced: same spectrum, no approximation",
                })
    dk = br["dK"].values
    rows.append({
        "id": "approx7.K.max_over_range",
        "quantity": "max |K_full/K_7 - 1| over the paper's BR balls (0.64-5.08 cm) and speeds",
        "paper_value": np.nan, "reproduced_value": float(np.nanmax(np.abs(dk))), "unit": "1",
        "rel_diff": float(np.nanmax(np.abs(dk))), "verdict": _verdict(np.nanmax(np.abs(dk)), tol),
        "note": "paper: 'The results of numerical calculations ... presented in [4] confirm the "
                "applicability of assumption (7)'; reproduced_value is the max over the grid",
    })
    if br_alt is not None:
        ratio, ratio_alt = dk + 1, br_alt["dK"].values + 1
        worst = float(np.nanmax(np.abs(br_alt["dK"].values)))
        same = _verdict(worst, tol) == _verdict(np.nanmax(np.abs(dk)), tol)
        rows.append({
            "id": "approx7.K.max_over_range.other_dashpot",
            "quantity": "max |K_full/K_7 - 1| as approx7.K.max_over_range, with the Newtonian "
                        f"part C T of Eq. (10) {br_alt.attrs['newtonian_part']} (the other "
                        "reading of eta_i -> C T as t -> 0)",
            "paper_value": np.nan, "reproduced_value": worst, "unit": "1", "rel_diff": worst,
            "verdict": _verdict(worst, tol),
            "note": f"K_full/K_7 = {np.nanmin(ratio_alt):.3g}-{np.nanmax(ratio_alt):.3g} with "
                    f"C T {br_alt.attrs['newtonian_part']}, {np.nanmin(ratio):.3g}-"
                    f"{np.nanmax(ratio):.3g} with it {br.attrs['newtonian_part']}: the verdict "
                    f"on (7) {'does not depend' if same else 'depends'} on that reading",
        })
    lam_ti = one["lam_over_ti"].values
    ok = np.abs(one["dK"].values) <= tol
    for i, g1 in enumerate(one["g1"].values):
        bad = lam_ti[i][~ok[i]]
        lo = float(bad.min()) if bad.size else np.nan
        hi = float(bad.max()) if bad.size else np.nan
        rows.append({
            "id": f"approx7.one_mode.g1_{g1:g}",
            "quantity": f"one-mode solid G_1/G_inf = {g1:g}: lambda/t_i range where (7) misses K "
                        f"by more than {100 * tol:g} % (grid points)",
            "paper_value": np.nan, "reproduced_value": float(np.nanmax(np.abs(one["dK"][i]))),
            "unit": "1", "rel_diff": float(np.nanmax(np.abs(one["dK"][i]))),
            "verdict": "range" if bad.size else "agrees",
            "note": f"fails for {lo:.3g} <= lambda/t_i <= {hi:.3g}; reproduced_value is the "
                    "max |K_full/K_7 - 1|" if bad.size else "within tolerance everywhere",
        })
    return pd.DataFrame(rows, columns=["id", "quantity", "paper_value", "reproduced_value",
                                       "unit", "rel_diff", "verdict", "note"])
