"""One exporter per code: the variants (law, parameters in the code's names, input snippet,
notes) that :func:`~viscoimpact.replication.contact_laws.export_parameters` returns.  Each
takes the :class:`~viscoimpact.replication.contact_laws.export.Target` and returns a list of
variants; :data:`EXPORTERS` maps a code's name to it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .calibration import _calibrate, _hertz_time_unit
from .core import CHI, model_impact
from .laws import chi_exact, hc_contact_time, hc_restitution
from .target import Target, _linear_clipped, _p, _yade_viscel

_WALL = ("rigid wall: give the wall a Young's modulus >= 1e6 x the particle's (E_eff -> "
         "E/(1-nu^2) to 1e-6)")


def lammps(t: Target) -> list[dict]:
    """LAMMPS fix wall/gran: granular hertz/material, hertz, hooke; gran/hertz/history."""
    nu, e_ref, k_pressure = t.nu, t.e_ref, t.k_pressure
    E_wall_in = 2.0 * (1.0 - nu * nu) * t.E_star
    v = [t.hertz_e_variant(
        "hertz/material + coeff_restitution (fix wall/gran granular)",
        {"E": _p(E_wall_in, "Pa", "Young's modulus entered for the wall contact: fix "
                 "wall/gran uses E_eff = E/(2(1-nu^2)), so E = 2(1-nu^2) E* gives E_eff = "
                 "E*"),
         "e": _p(e_ref, "1", "normal coefficient of restitution (damping coeff_restitution)"),
         "nu": _p(nu, "1", "Poisson ratio")},
        f"fix wall all wall/gran granular hertz/material {E_wall_in:.6g} {e_ref:.6g} {nu:g} "
        "tangential linear_nohistory 0.0 0.0 damping coeff_restitution zplane 0.0 NULL",
        False, ["e is realised exactly at every speed (the force may pull; with "
                "limit_damping it is larger: see the Chrono variant)", t.common_t])]
    v.append(t.hertz_e_variant(
        "hertz + coeff_restitution (pressure-unit k_n)",
        {"kn": _p(k_pressure, "Pa", "k_n of F = k_n R^(1/2) d^(3/2): (4/3) E*"),
         "e": _p(e_ref, "1", "normal coefficient of restitution")},
        f"fix wall all wall/gran granular hertz {k_pressure:.6g} {e_ref:.6g} "
        "tangential linear_nohistory 0.0 0.0 damping coeff_restitution zplane 0.0 NULL",
        False, [t.common_t]))
    v.append(_lammps_kv(t))
    v.append({"name": "hooke + coeff_restitution (linear, constant e)",
              "law": "linear_const_e",
              "parameters": {"kn": _p(t.k_lin, "N/m", "linear stiffness giving t_c = t_i "
                                      "(U_ref)"),
                             "e": _p(e_ref, "1", "normal coefficient of restitution"),
                             "gamma_n_gran_hooke": _p(t.c_lin / t.M, "1/s", "the same dashpot "
                                                      "for pair/fix gran/hooke: c/m_eff")},
              "input": f"fix wall all wall/gran granular hooke {t.k_lin:.6g} {e_ref:.6g} "
                       "tangential linear_nohistory 0.0 0.0 damping coeff_restitution "
                       "zplane 0.0 NULL",
              "realised_at_U_ref": {"e": e_ref, "t_c_s": t.t_ref},
              "notes": ["contact time independent of speed (the model's falls as "
                        "U^-1/5)"]})
    return v


def _lammps_kv(t: Target) -> dict:
    """gran/hertz/history with the Kelvin-Voigt A fitted over ``t.grid``."""
    cal = _calibrate("kelvin_voigt", t.M, t.k, t.e_ref, t.t_ref, t.U_ref,
                     (t.grid, model_impact(t.material, t.M, t.R, t.grid, t.nu)["e"]),
                     t.eta / t.G, False)
    A = cal.params["A"]
    e_kv, t_kv = cal.evaluate(np.array([t.U_ref]))
    gam = 2.0 * t.E_star * A / t.M
    grid = t.grid
    return {"name": "gran/hertz/history (Kelvin-Voigt / Brilliantov)",
            "law": "kelvin_voigt",
            "parameters": {
                "Kn": _p(t.k_pressure, "Pa", "(4/3) E*"),
                "gamma_n": _p(gam, "1/(s m)", "2 E* A / M, A fitted by least squares in e "
                              f"over {grid[0]:.4g}-{grid[-1]:.4g} m/s"),
                "A": _p(A, "s", "Kelvin-Voigt dissipative constant of F = k (d^(3/2) + "
                        "A (3/2) d^(1/2) v)")},
            "input": f"fix wall all wall/gran hertz/history {t.k_pressure:.6g} NULL "
                     f"{gam:.6g} NULL 0.0 0 zplane 0.0 NULL",
            "realised_at_U_ref": {"e": float(e_kv[0]), "t_c_s": float(t_kv[0])},
            "notes": ["e varies with speed as the model's loading stage does; "
                      "pair granular: hertz/material ... damping viscoelastic with "
                      "eta_n0 = gamma_n"]}


def liggghts(t: Target) -> list[dict]:
    """LIGGGHTS pair gran model hertz with its property/global fixes."""
    E, nu, e_ref = t.E, t.nu, t.e_ref
    return [t.hertz_e_variant(
        "model hertz (Tsuji damping)",
        {"youngsModulus": _p(E, "Pa", "particle type; wall type >= 1e6 x this"),
         "poissonsRatio": _p(nu, "1", "particle type (and wall)"),
         "coefficientRestitution": _p(e_ref, "1", "peratomtypepair, particle-wall entry")},
        f"fix m1 all property/global youngsModulus peratomtype {E:.6g} {E * 1e6:.6g}\n"
        f"fix m2 all property/global poissonsRatio peratomtype {nu:g} {nu:g}\n"
        f"fix m3 all property/global coefficientRestitution peratomtypepair 2 "
        f"{e_ref:.6g} {e_ref:.6g} {e_ref:.6g} {e_ref:.6g}\n"
        "pair_style gran model hertz tangential history",
        False, [_WALL, "limitForce off (default): exact e; limitForce on: see "
                "e_for_exact_match of the Chrono/Yade export",
                "LIGGGHTS refuses youngsModulus < 5e6 in SI units "
                "(global_properties.cpp): for the rubbers use units cgs", t.common_t])]


def yade(t: Target) -> list[dict]:
    """Yade ViscElMat (linear) and FrictMat + MindlinPhys (Hertz)."""
    M, e_ref, E, nu = t.M, t.e_ref, t.E, t.nu
    z_c, w_c = _linear_clipped(e_ref, t.t_ref)
    kn_c, cn_c = M * w_c * w_c, 2.0 * z_c * w_c * M
    tc0, en0 = _yade_viscel(kn_c, cn_c, 0.5 * M)
    tc1, en1 = _yade_viscel(kn_c, cn_c, M)
    v = [{"name": "ViscElMat (linear spring-dashpot)", "law": "linear_const_e",
          "parameters": {
              "tc": _p(tc0, "s", "ViscElMat.tc for a massless wall (Yade uses the "
                       "sphere's mass for it: reduced mass M/2)"),
              "en": _p(en0, "1", "ViscElMat.en for a massless wall"),
              "tc_heavy_wall": _p(tc1, "s", "tc if the wall has a mass >> M (reduced "
                                  "mass M)"),
              "en_heavy_wall": _p(en1, "1", "en if the wall has a mass >> M")},
          "input": (f"mat = ViscElMat(tc={tc0:.6g}, en={en0:.6g}, et={en0:.6g}, "
                    "density=...)  # same material on wall and sphere"
                    if np.isfinite(tc0) else
                    f"mat = ViscElMat(tc={tc1:.6g}, en={en1:.6g}, et={en1:.6g}, "
                    "density=...)  # wall of mass >> M"),
          "realised_at_U_ref": {"e": e_ref, "t_c_s": t.t_ref},
          "notes": ["Law2_ScGeom_ViscElPhys_Basic clips the normal force at zero; tc, "
                    "en above include that (Schwager & Poschel), so e_ref and t_i are "
                    "met at every speed / at U_ref",
                    "tc, en NaN (null in JSON): with the reduced mass M/2 of a "
                    "massless wall no ViscElMat input gives this damping (give the "
                    "wall a large mass)"]}]
    v.append(t.hertz_e_variant(
        "FrictMat + Ip2_FrictMat_FrictMat_MindlinPhys(en) (Hertz, Tsuji damping)",
        {"young": _p(E, "Pa", "FrictMat.young of the sphere; the wall's >= 1e6 x"),
         "young_if_R_half": _p(E * np.sqrt(2.0), "Pa", "if the contact's R = Da Db/(Da+Db)"
                               " comes out as R/2 (Wall contacts: radius1 = radius2 = R)"),
         "poisson": _p(nu, "1", "FrictMat.poisson"),
         "en": _p(e_ref, "1", "Ip2_FrictMat_FrictMat_MindlinPhys.en (a MatchMaker)")},
        f"Ip2_FrictMat_FrictMat_MindlinPhys(en=MatchMaker(algo='val', val={e_ref:.6g}))",
        True, ["Law2_ScGeom_MindlinPhys_Mindlin clips the normal force at zero", _WALL]))
    return v


def mercurydpm(t: Target) -> list[dict]:
    """MercuryDPM Hertzian and linear viscoelastic normal species."""
    M, e_ref, E_star = t.M, t.e_ref, t.E_star
    return [t.hertz_e_variant(
        "HertzianViscoelasticNormalSpecies",
        {"elasticModulus": _p(E_star, "Pa", "effective E* (enters as 4/3 E sqrt(R d))"),
         "restitution": _p(e_ref, "1", "second argument of "
                           "setElasticModulusAndRestitutionCoefficient")},
        f"species->setElasticModulusAndRestitutionCoefficient({E_star:.6g}, {e_ref:.6g});",
        False, ["force may pull (no clip): exact e", t.common_t]),
        {"name": "LinearViscoelasticNormalSpecies", "law": "linear_const_e",
         "parameters": {"tc": _p(t.t_ref, "s", "collision time"),
                        "e": _p(e_ref, "1", "restitution coefficient"),
                        "mass": _p(2.0 * M, "kg", "2/(1/m1 + 1/m2) with a wall of "
                                   "infinite mass: 2 M")},
         "input": f"species->setCollisionTimeAndRestitutionCoefficient({t.t_ref:.6g}, "
                  f"{e_ref:.6g}, {2.0 * M:.6g});",
         "realised_at_U_ref": {"e": e_ref, "t_c_s": t.t_ref},
         "notes": ["speed-independent e and t_c"]}]


def chrono(t: Target) -> list[dict]:
    """Chrono SMC Hertz with material properties."""
    E, nu, e_ref = t.E, t.nu, t.e_ref
    return [t.hertz_e_variant(
        "ChSystemSMC Hertz, material properties",
        {"young_modulus": _p(E, "Pa", "ChContactMaterialSMC::SetYoungModulus (sphere); "
                             "wall >= 1e6 x"),
         "poisson_ratio": _p(nu, "1", "SetPoissonRatio"),
         "restitution": _p(e_ref, "1", "SetRestitution on both materials "
                           "(CombineRestitution = min)")},
        f"mat->SetYoungModulus({E:.6g}); mat->SetPoissonRatio({nu:g}); "
        f"mat->SetRestitution({e_ref:.6g});",
        True, ["ChDefaultContactForceTorqueSMC clips forceN < 0, so e_realised > e "
               "entered; enter e_for_exact_match", "the contact's effective radius comes "
               "from the collision system (ChCollisionInfo::"
               "SetDefaultEffectiveCurvatureRadius otherwise): check it is R",
               "ContactForceModel::Flores is not implemented (falls through to Hooke)"])]


def drake(t: Target) -> list[dict]:
    """Drake's compliant point contact (linear spring, Hunt-Crossley dissipation)."""
    cal = _calibrate("drake_point", t.M, t.k, t.e_ref, t.t_ref, t.U_ref, None, 1.0, False)
    return [{"name": "compliant point contact", "law": "drake_point",
             "parameters": {
                 "point_contact_stiffness": _p(cal.params["k_lin"], "N/m", "linear k of "
                                               "fn = k x (1 + d v)"),
                 "hunt_crossley_dissipation": _p(cal.params["d"], "s/m", "d, solved so "
                                                 "that e = e_ref at U_ref exactly")},
             "input": "<drake:proximity_properties><drake:point_contact_stiffness>"
                      f"{cal.params['k_lin']:.6g}</drake:point_contact_stiffness>"
                      f"<drake:hunt_crossley_dissipation>{cal.params['d']:.6g}"
                      "</drake:hunt_crossley_dissipation></drake:proximity_properties>",
             "realised_at_U_ref": {"e": t.e_ref, "t_c_s": t.t_ref},
             "notes": ["Drake's point contact is linear in x, not Hertz: t_c is "
                       "speed independent, e falls with d U",
                       "give the ground the same dissipation and a much larger stiffness"
                       " (k is the series combination)"]}]


def simbody(t: Target) -> list[dict]:
    """Simbody HuntCrossleyForce."""
    e_ref, U_ref, E_star = t.e_ref, t.U_ref, t.E_star
    xe = chi_exact(e_ref)
    xf = CHI["hunt_crossley"](e_ref)
    return [{"name": "HuntCrossleyForce", "law": "hunt_crossley",
             "parameters": {
                 "stiffness": _p(E_star ** (2.0 / 3.0), "Pa^(2/3)", "k with k^(3/2) = E*"
                                 " (fH = 4/3 k d sqrt(R k d))"),
                 "dissipation": _p(xe / (1.5 * U_ref), "s/m", "c = chi_exact/(1.5 U_ref): "
                                   "e = e_ref at U_ref exactly"),
                 "dissipation_hc_formula": _p(xf / (1.5 * U_ref), "s/m",
                                              "c = (1-e)/U_ref (Hunt & Crossley's chi; "
                                              f"realises e = {hc_restitution(xf):.6g})")},
             "input": f"hc.setBodyParameters(sphereSurf, {E_star ** (2 / 3):.6g}, "
                      f"{xe / (1.5 * U_ref):.6g}, mu_s, mu_d, mu_v);  "
                      "// ground: stiffness >> this, same dissipation",
             "realised_at_U_ref": {"e": e_ref,
                                   "t_c_s": float(hc_contact_time(xe) * _hertz_time_unit(
                                       t.M, t.k, np.array([U_ref]))[0])},
             "notes": ["e varies with speed as x0 = chi U/U_ref (compare_laws)"]}]


#: code -> its exporter (the names of :data:`CODES`)
EXPORTERS: dict[str, Callable[[Target], list[dict]]] = {
    "lammps": lammps, "liggghts": liggghts, "yade": yade, "mercurydpm": mercurydpm,
    "chrono": chrono, "drake": drake, "simbody": simbody}
