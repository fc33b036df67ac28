"""One exporter per code: the variants (law, parameters in the code's names, an input snippet
that pastes, notes) that :func:`~viscoimpact.replication.contact_laws.export_parameters`
returns.  Each takes the :class:`~viscoimpact.replication.contact_laws.target.Target` and
returns a list of variants; :data:`EXPORTERS` maps a code's name to it.

Every snippet states its units and the version it was run in (docs/contact-laws.md: the
release tests run each one in the code, tests/integration/test_engines.py)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .calibration import _calibrate, _hertz_time_unit
from .core import CHI
from .laws import (
    chi_exact,
    hc_contact_time,
    hc_restitution,
    hertz_hc_law,
    hertz_tsuji_law,
    kelvin_voigt_law,
    linear_hc_law,
    linear_law,
)
from .target import (
    Target,
    _linear_clipped,
    _p,
    _tsuji_input_for,
    _yade_viscel,
    force_law_json,
    lammps_tsuji_input,
    tsuji_alpha,
    yade_thornton_en,
)

_WALL = ("rigid wall: give the wall a Young's modulus >= 1e6 x the particle's (E_eff -> "
         "E/(1-nu^2) to 1e-6)")
#: first line of every LAMMPS snippet
_LAMMPS_UNITS = "# LAMMPS, units si (kg, m, s, Pa): every value below is SI\n"
_LAMMPS_ANY = ("runs as pasted in LAMMPS 29 Sep 2021 (Debian) and 22 Jul 2025 (PyPI): "
               "tests/integration/test_engines.py")
_LAMMPS_NEW = ("damping coeff_restitution needs a recent LAMMPS: 22 Jul 2025 runs it, 29 Sep "
               "2021 refuses it ('unrecognized damping model'); with an older LAMMPS use the "
               "variant with damping {alt}")
_TANG = "tangential linear_nohistory 0.0 0.0"


def lammps(t: Target) -> list[dict]:
    """LAMMPS fix wall/gran: granular hertz/material, hertz, hooke (coeff_restitution, tsuji,
    viscoelastic, mass_velocity dampings); gran/hertz/history."""
    nu, e_ref, k_pressure = t.nu, t.e_ref, t.k_pressure
    E_wall_in = 2.0 * (1.0 - nu * nu) * t.E_star
    v = [t.hertz_e_variant(
        "hertz/material + coeff_restitution (fix wall/gran granular)",
        {"E": _p(E_wall_in, "Pa", "Young's modulus entered for the wall contact: fix "
                 "wall/gran uses E_eff = E/(2(1-nu^2)), so E = 2(1-nu^2) E* gives E_eff = "
                 "E*"),
         "e": _p(e_ref, "1", "normal coefficient of restitution (damping coeff_restitution)"),
         "nu": _p(nu, "1", "Poisson ratio")},
        _LAMMPS_UNITS + f"fix wall all wall/gran granular hertz/material {E_wall_in:.6g} "
        f"{e_ref:.6g} {nu:g} {_TANG} damping coeff_restitution zplane 0.0 NULL",
        False, ["e is realised exactly at every speed (the force may pull; with "
                "limit_damping it is larger: see the Chrono variant)", t.common_t,
                _LAMMPS_NEW.format(alt="tsuji"),
                "fix wall/gran hertz/material in LAMMPS 29 Sep 2021 takes E_eff = E for a "
                "wall (measured: t_c 15 % short with this E): there enter E = E*"])]
    v.append(t.hertz_e_variant(
        "hertz + coeff_restitution (pressure-unit k_n)",
        {"kn": _p(k_pressure, "Pa", "k_n of F = k_n R^(1/2) d^(3/2): (4/3) E*"),
         "e": _p(e_ref, "1", "normal coefficient of restitution")},
        _LAMMPS_UNITS + f"fix wall all wall/gran granular hertz {k_pressure:.6g} {e_ref:.6g} "
        f"{_TANG} damping coeff_restitution zplane 0.0 NULL",
        False, [t.common_t, _LAMMPS_NEW.format(alt="tsuji")]))
    v.append(_lammps_kv(t))
    v.append({"name": "hooke + coeff_restitution (linear, constant e)",
              "law": "linear_const_e",
              "parameters": {"kn": _p(t.k_lin, "N/m", "linear stiffness giving t_c = t_i "
                                      "(U_ref)"),
                             "e": _p(e_ref, "1", "normal coefficient of restitution"),
                             "gamma_n_gran_hooke": _p(t.c_lin / t.M, "1/s", "the same dashpot "
                                                      "for pair/fix gran/hooke: c/m_eff")},
              "input": _LAMMPS_UNITS + f"fix wall all wall/gran granular hooke {t.k_lin:.6g} "
                       f"{e_ref:.6g} {_TANG} damping coeff_restitution zplane 0.0 NULL",
              "realised_at_U_ref": {"e": e_ref, "t_c_s": t.t_ref},
              "force_law": force_law_json(linear_law(t.M, t.k_lin, t.c_lin), False),
              "notes": ["contact time independent of speed (the model's falls as "
                        "U^-1/5)", _LAMMPS_NEW.format(alt="mass_velocity")]})
    v += _lammps_any_version(t)
    return v


def _lammps_any_version(t: Target) -> list[dict]:
    """The dampings both LAMMPS versions run: hertz + tsuji, hertz + viscoelastic (the
    Kelvin-Voigt law), hooke + mass_velocity."""
    e_ts = lammps_tsuji_input(tsuji_alpha(t.e_ref))
    kv = _kv_fit(t)
    gam = 2.0 * t.E_star * kv.params["A"] / t.M
    e_kv, t_kv = kv.evaluate(np.array([t.U_ref]))
    out = [{"name": "hertz + tsuji (pair/fix granular, any version)", "law": "hertz_const_e",
            "parameters": {
                "kn": _p(t.k_pressure, "Pa", "k_n of F = k_n R^(1/2) d^(3/2): (4/3) E*"),
                "e_tsuji": _p(e_ts, "1", "the e entered with damping tsuji: LAMMPS's "
                              "polynomial alpha(e) then equals sqrt(5)|ln e_ref|/sqrt(ln^2 "
                              "e_ref + pi^2), the exact constant-e damping")},
            "input": _LAMMPS_UNITS + f"fix wall all wall/gran granular hertz "
                     f"{t.k_pressure:.9g} {e_ts:.9g} {_TANG} damping tsuji zplane 0.0 NULL",
            "realised_at_U_ref": {"e": t.tsuji_free[0], "t_c_s": t.tsuji_free[1]},
            "force_law": force_law_json(hertz_tsuji_law(t.M, t.k, t.e_ref), False),
            "notes": [_LAMMPS_ANY, "e_tsuji is not e: it is the input at which Tsuji's "
                      "fitted polynomial gives the exact damping", t.common_t]},
           {"name": "hertz + viscoelastic (pair/fix granular, Kelvin-Voigt)",
            "law": "kelvin_voigt",
            "parameters": {
                "kn": _p(t.k_pressure, "Pa", "(4/3) E*"),
                "eta_n0": _p(gam, "1/(s m)", "damping viscoelastic: eta_n = eta_n0 a m_eff, "
                             "a = sqrt(R d): eta_n0 = 2 E* A / M (A of the gran/hertz/history "
                             "variant)")},
            "input": _LAMMPS_UNITS + f"fix wall all wall/gran granular hertz "
                     f"{t.k_pressure:.9g} {gam:.9g} {_TANG} damping viscoelastic zplane 0.0 "
                     "NULL",
            "realised_at_U_ref": {"e": float(e_kv[0]), "t_c_s": float(t_kv[0])},
            "_e_grid": kv.evaluate(t.grid)[0],
            "force_law": force_law_json(kelvin_voigt_law(t.M, t.k, kv.params["A"]), False),
            "notes": [_LAMMPS_ANY, "hertz (pressure-unit k_n) rather than hertz/material: "
                      "the two versions differ in the wall's E_eff"]},
           {"name": "hooke + mass_velocity (linear, constant e, any version)",
            "law": "linear_const_e",
            "parameters": {
                "kn": _p(t.k_lin, "N/m", "linear stiffness giving t_c = t_i(U_ref)"),
                "eta_n0": _p(t.c_lin / t.M, "1/s", "damping mass_velocity: eta_n = eta_n0 "
                             "m_eff = c, the dashpot that returns e_ref")},
            "input": _LAMMPS_UNITS + f"fix wall all wall/gran granular hooke {t.k_lin:.9g} "
                     f"{t.c_lin / t.M:.9g} {_TANG} damping mass_velocity zplane 0.0 NULL",
            "realised_at_U_ref": {"e": t.e_ref, "t_c_s": t.t_ref},
            "force_law": force_law_json(linear_law(t.M, t.k_lin, t.c_lin), False),
            "notes": [_LAMMPS_ANY]}]
    return out


def _kv_fit(t: Target):
    """The Kelvin-Voigt A fitted over ``t.grid`` (kept in ``t.cache``: it does not depend on
    the e matched at U_ref)."""
    if "kv" not in t.cache:
        t.cache["kv"] = _calibrate("kelvin_voigt", t.M, t.k, t.e_ref, t.t_ref, t.U_ref,
                                   (t.grid, t.e_grid), t.eta / t.G, False)
    return t.cache["kv"]


def _lammps_kv(t: Target) -> dict:
    """gran/hertz/history with the Kelvin-Voigt A fitted over ``t.grid``."""
    cal = _kv_fit(t)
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
            "input": _LAMMPS_UNITS + f"fix wall all wall/gran hertz/history {t.k_pressure:.6g} "
                     f"NULL {gam:.6g} NULL 0.0 0 zplane 0.0 NULL",
            "realised_at_U_ref": {"e": float(e_kv[0]), "t_c_s": float(t_kv[0])},
            "_e_grid": cal.evaluate(t.grid)[0],
            "force_law": force_law_json(kelvin_voigt_law(t.M, t.k, A), False),
            "notes": ["e varies with speed as the model's loading stage does; "
                      "pair granular: the hertz + viscoelastic variant (eta_n0 = gamma_n)",
                      _LAMMPS_ANY]}


def liggghts(t: Target) -> list[dict]:
    """LIGGGHTS pair gran model hertz with its property/global fixes; units cgs where SI
    youngsModulus would be below the floor LIGGGHTS enforces."""
    E, nu, e_ref = t.E, t.nu, t.e_ref
    cgs = E < 5e6  # global_properties.cpp refuses youngsModulus < 5e6 in units si
    Ein, unit = (10.0 * E, "Ba (units cgs: 1 Pa = 10 Ba)") if cgs else (E, "Pa")
    head = ("units cgs  # LIGGGHTS refuses youngsModulus < 5e6 in units si: lengths cm, "
            "masses g, times s, moduli Ba\n" if cgs else
            "units si  # every value below is SI (kg, m, s, Pa)\n")
    return [t.hertz_e_variant(
        "model hertz (Tsuji damping)",
        {"youngsModulus": _p(Ein, unit, "particle type; wall type >= 1e6 x this"),
         "poissonsRatio": _p(nu, "1", "particle type (and wall)"),
         "coefficientRestitution": _p(e_ref, "1", "peratomtypepair, particle-wall entry")},
        head + f"fix m1 all property/global youngsModulus peratomtype {Ein:.6g} "
        f"{Ein * 1e6:.6g}\n"
        f"fix m2 all property/global poissonsRatio peratomtype {nu:g} {nu:g}\n"
        f"fix m3 all property/global coefficientRestitution peratomtypepair 2 "
        f"{e_ref:.6g} {e_ref:.6g} {e_ref:.6g} {e_ref:.6g}\n"
        "pair_style gran model hertz tangential history",
        False, [_WALL, "limitForce off (default): exact e; limitForce on: see "
                "e_for_exact_match of the Chrono/Yade export",
                "LIGGGHTS refuses youngsModulus < 5e6 in SI units (global_properties.cpp): "
                "below that the snippet is in units cgs" + (" (as here)" if cgs else ""),
                "not run here: LIGGGHTS is neither on PyPI nor in Debian", t.common_t])]


def yade(t: Target) -> list[dict]:
    """Yade ViscElMat (linear, massless or heavy wall) and FrictMat + MindlinPhys (Hertz)."""
    return [_yade_viscel_variant(t), _yade_mindlin_variant(t)]


_YADE_HEAD = ("# Yade 2023.02a (Debian), SI units (kg, m, s, Pa); the wall: "
              "wall = utils.wall(0, axis=2, sense=1, material=wall_mat); "
              "wall.state.mass = wall_mass\n")


def _yade_viscel_variant(t: Target) -> dict:
    M, e_ref = t.M, t.e_ref
    z_c, w_c = _linear_clipped(e_ref, t.t_ref)
    kn_c, cn_c = M * w_c * w_c, 2.0 * z_c * w_c * M
    tc0, en0 = _yade_viscel(kn_c, cn_c, 0.5 * M)
    tc1, en1 = _yade_viscel(kn_c, cn_c, M)
    massless = bool(np.isfinite(tc0))
    tc, en, wall_mass = (tc0, en0, 0.0) if massless else (tc1, en1, 1e9 * M)
    return {"name": "ViscElMat (linear spring-dashpot)", "law": "linear_const_e",
            "parameters": {
                "tc": _p(tc0, "s", "ViscElMat.tc for a massless wall (Yade uses the "
                         "sphere's mass for it: reduced mass M/2)"),
                "en": _p(en0, "1", "ViscElMat.en for a massless wall"),
                "tc_heavy_wall": _p(tc1, "s", "tc if the wall has a mass >> M (reduced "
                                    "mass M)"),
                "en_heavy_wall": _p(en1, "1", "en if the wall has a mass >> M"),
                "density": _p(t.rho, "kg/m^3", "ViscElMat.density: the sphere's M over its "
                              "volume"),
                "wall_mass": _p(wall_mass, "kg", "wall.state.mass: 0 (utils.wall's massless "
                                "default) when tc, en exist for it, else 1e9 M (heavy wall)")},
            "input": (_YADE_HEAD + f"sphere_mat = ViscElMat(tc={tc:.9g}, en={en:.9g}, "
                      f"et={en:.9g}, density={t.rho:.9g}, frictionAngle=0.0)\n"
                      "wall_mat = sphere_mat\n"
                      f"wall_mass = {wall_mass:.9g}  # "
                      + ("massless wall: Yade takes the sphere's mass for it (reduced mass "
                         "M/2)\n" if massless else "a heavy wall (reduced mass M): no "
                         "ViscElMat input gives this damping with a massless one\n")
                      + "ip2 = Ip2_ViscElMat_ViscElMat_ViscElPhys()\n"
                      "law2 = Law2_ScGeom_ViscElPhys_Basic()"),
            "realised_at_U_ref": {"e": e_ref, "t_c_s": t.t_ref},
            "force_law": force_law_json(linear_law(M, kn_c, cn_c), True),
            "notes": ["Law2_ScGeom_ViscElPhys_Basic clips the normal force at zero; tc, "
                      "en above include that (Schwager & Poschel), so e_ref and t_i are "
                      "met at every speed / at U_ref",
                      "tc, en NaN (null in JSON): with the reduced mass M/2 of a "
                      "massless wall no ViscElMat input gives this damping: the snippet "
                      "then gives the wall a mass of 1e9 M (wall_mass)"]}


def _yade_mindlin_variant(t: Target) -> dict:
    E, nu = t.E, t.nu
    Y = E * np.sqrt(2.0)  # utils.wall contacts: refR1 = refR2 = R, so R_eff = R/2
    e_use = _tsuji_input_for(t.e_ref, True)
    betan = np.sqrt(5.0 / 6.0) * tsuji_alpha(e_use) / np.sqrt(5.0)
    en = yade_thornton_en(betan)
    d = t.hertz_e_variant(
        "FrictMat + Ip2_FrictMat_FrictMat_MindlinPhys(betan) (Hertz, Tsuji damping)",
        {"young": _p(Y, "Pa", "FrictMat.young of the sphere against a utils.wall: sqrt(2) E "
                     "(the wall contact's R = Da Db/(Da+Db) is R/2); the wall's 1e9 x"),
         "young_if_R_full": _p(E, "Pa", "FrictMat.young if the contact's R comes out as the "
                               "sphere's R (other wall geometries)"),
         "poisson": _p(nu, "1", "FrictMat.poisson"),
         "density": _p(t.rho, "kg/m^3", "FrictMat.density: the sphere's M over its volume"),
         "betan": _p(betan, "1", "Ip2_FrictMat_FrictMat_MindlinPhys.betan: c_n = 2 betan "
                     "sqrt(m (3/2) k_no d^(1/2)) equals the exact damping of e_ref with the "
                     "force clipped (any Yade with betan)"),
         "en": _p(en, "1", "Ip2_FrictMat_FrictMat_MindlinPhys.en for Yade 2023.02a, which "
                  "turns en into betan by Thornton et al. (2013) Eqs. (B6)-(B7): the en "
                  "that gives the betan above")},
        _YADE_HEAD + f"sphere_mat = FrictMat(young={Y:.9g}, poisson={nu:g}, "
        f"density={t.rho:.9g}, frictionAngle=0.0)\n"
        f"wall_mat = FrictMat(young={Y * 1e9:.9g}, poisson={nu:g}, density={t.rho:.9g}, "
        "frictionAngle=0.0)\nwall_mass = 0.0\n"
        f"ip2 = Ip2_FrictMat_FrictMat_MindlinPhys(betan=MatchMaker(algo='val', "
        f"val={betan:.9g}))  # or en=MatchMaker(algo='val', val={en:.9g})\n"
        "law2 = Law2_ScGeom_MindlinPhys_Mindlin()",
        True, ["Law2_ScGeom_MindlinPhys_Mindlin clips the normal force at zero: betan (or "
               "en) above includes that", "e_for_exact_match is the en of a Yade that "
               "converts en by Tsuji's relation (before Thornton's)", _WALL])
    return d


def mercurydpm(t: Target) -> list[dict]:
    """MercuryDPM Hertzian and linear viscoelastic normal species."""
    M, e_ref, E_star = t.M, t.e_ref, t.E_star
    si = "// SI units (kg, m, s, Pa)\n"
    return [t.hertz_e_variant(
        "HertzianViscoelasticNormalSpecies",
        {"elasticModulus": _p(E_star, "Pa", "effective E* (enters as 4/3 E sqrt(R d))"),
         "restitution": _p(e_ref, "1", "second argument of "
                           "setElasticModulusAndRestitutionCoefficient")},
        si + f"species->setElasticModulusAndRestitutionCoefficient({E_star:.6g}, "
        f"{e_ref:.6g});",
        False, ["force may pull (no clip): exact e", t.common_t,
                "not run here: MercuryDPM is neither on PyPI nor in Debian"]),
        {"name": "LinearViscoelasticNormalSpecies", "law": "linear_const_e",
         "parameters": {"tc": _p(t.t_ref, "s", "collision time"),
                        "e": _p(e_ref, "1", "restitution coefficient"),
                        "mass": _p(2.0 * M, "kg", "2/(1/m1 + 1/m2) with a wall of "
                                   "infinite mass: 2 M")},
         "input": si + f"species->setCollisionTimeAndRestitutionCoefficient({t.t_ref:.6g}, "
                  f"{e_ref:.6g}, {2.0 * M:.6g});",
         "realised_at_U_ref": {"e": e_ref, "t_c_s": t.t_ref},
         "force_law": force_law_json(linear_law(M, t.k_lin, t.c_lin), False),
         "notes": ["speed-independent e and t_c"]}]


def chrono(t: Target) -> list[dict]:
    """Chrono SMC Hertz with material properties (the force is clipped: the snippet enters
    the restitution that realises e_ref)."""
    E, nu = t.E, t.nu
    e_use = _tsuji_input_for(t.e_ref, True)
    d = t.hertz_e_variant(
        "ChSystemSMC Hertz, material properties",
        {"young_modulus": _p(E, "Pa", "ChContactMaterialSMC::SetYoungModulus (sphere); "
                             "wall >= 1e6 x"),
         "poisson_ratio": _p(nu, "1", "SetPoissonRatio"),
         "restitution": _p(t.e_ref, "1", "the model's e; enter e_for_exact_match in "
                           "SetRestitution on both materials (CombineRestitution = min)")},
        "// SI units (kg, m, s, Pa)\n"
        f"mat->SetYoungModulus({E:.6g}); mat->SetPoissonRatio({nu:g}); "
        f"mat->SetRestitution({e_use:.9g});  // e_for_exact_match",
        True, ["ChDefaultContactForceTorqueSMC clips forceN < 0, so e_realised > e "
               "entered: the snippet enters e_for_exact_match", "the contact's effective "
               "radius comes from the collision system (ChCollisionInfo::"
               "SetDefaultEffectiveCurvatureRadius otherwise): check it is R",
               "ContactForceModel::Flores is not implemented (falls through to Hooke)",
               "not run here: PyChrono is neither on PyPI nor in Debian"])
    return [d]


def musen(t: Target) -> list[dict]:
    """MUSEN's Hertz-Mindlin particle-wall model (ModelPWHertzMindlin.cpp: F_n = (2/3) K_n d
    + 2 sqrt(5/6) alpha sqrt(K_n m) v, K_n = 2 E_eq sqrt(R d), alpha = ln e / sqrt(pi^2 + ln^2
    e), SimplifiedScene.cpp; not clipped): the constant-e Hertz law with the wall's E_eq =
    1/((1-nu1^2)/E1 + (1-nu2^2)/E2)."""
    E, nu, e_ref = t.E, t.nu, t.e_ref
    return [t.hertz_e_variant(
        "Hertz-Mindlin (particle-wall), materials database",
        {"young_modulus": _p(E, "Pa", "the particle compound's Young modulus; the wall "
                             "compound's >= 1e6 x"),
         "poisson_ratio": _p(nu, "1", "the compounds' Poisson ratio"),
         "restitution_coefficient": _p(e_ref, "1", "the particle-wall interaction's "
                                       "restitution coefficient")},
        "# MUSEN materials database (GUI or .mdem), SI units (kg, m, s, Pa)\n"
        f"particle compound: Young modulus {E:.6g} Pa, Poisson ratio {nu:g}, density "
        f"{t.rho:.6g} kg/m^3\n"
        f"wall compound: Young modulus {E * 1e6:.6g} Pa, Poisson ratio {nu:g}\n"
        f"interaction particle-wall: restitution coefficient {e_ref:.6g}\n"
        "contact models: particle-wall Hertz-Mindlin",
        False, ["MUSEN's Hertz-Mindlin does not clip the normal force: exact e", _WALL,
                "MUSEN is set up in its GUI or scene files, not from a script: the snippet "
                "lists the database entries", "not run here: MUSEN is neither on PyPI nor in "
                "Debian", t.common_t])]


def drake(t: Target) -> list[dict]:
    """Drake's compliant point contact (linear spring, Hunt-Crossley dissipation)."""
    cal = _calibrate("drake_point", t.M, t.k, t.e_ref, t.t_ref, t.U_ref, None, 1.0, False)
    k, dd = cal.params["k_lin"], cal.params["d"]
    return [{"name": "compliant point contact", "law": "drake_point",
             "parameters": {
                 "point_contact_stiffness": _p(k, "N/m", "linear k of fn = k x (1 + d v)"),
                 "hunt_crossley_dissipation": _p(dd, "s/m", "d, solved so that e = e_ref at "
                                                 "U_ref exactly")},
             "input": "<!-- Drake 1.51.1, SI units (N/m, s/m); MultibodyPlant with "
                      "contact_model point; the sphere: -->\n"
                      "<drake:proximity_properties><drake:point_contact_stiffness>"
                      f"{k:.9g}</drake:point_contact_stiffness>"
                      f"<drake:hunt_crossley_dissipation>{dd:.9g}"
                      "</drake:hunt_crossley_dissipation></drake:proximity_properties>\n"
                      "<!-- the ground: -->\n"
                      "<drake:proximity_properties><drake:point_contact_stiffness>"
                      f"{k * 1e9:.9g}</drake:point_contact_stiffness>"
                      f"<drake:hunt_crossley_dissipation>{dd:.9g}"
                      "</drake:hunt_crossley_dissipation></drake:proximity_properties>",
             "realised_at_U_ref": {"e": t.e_ref, "t_c_s": t.t_ref},
             "force_law": force_law_json(linear_hc_law(t.M, k, dd), False),
             "notes": ["Drake's point contact is linear in x, not Hertz: t_c is "
                       "speed independent, e falls with d U",
                       "the ground: the same dissipation and a 1e9 x stiffness (k is the "
                       "series combination)"]}]


def simbody(t: Target) -> list[dict]:
    """Simbody HuntCrossleyForce: ``setBodyParameters(surface, stiffness, dissipation, ...)``
    with the stiffness the plane-strain modulus E/(1-nu^2) in Pa (HuntCrossleyForce.h:
    k = (4/3) sqrt(R) E, f = k x^(3/2) (1 + 3/2 c xdot))."""
    e_ref, U_ref, E_star = t.e_ref, t.U_ref, t.E_star
    xe = chi_exact(e_ref)
    xf = CHI["hunt_crossley"](e_ref)
    c = xe / (1.5 * U_ref)
    return [{"name": "HuntCrossleyForce", "law": "hunt_crossley",
             "parameters": {
                 "stiffness": _p(E_star, "Pa", "E* = E/(1-nu^2) of the sphere (fH = (4/3) "
                                 "sqrt(R) E x^(3/2)); the ground's 1e12 x"),
                 "dissipation": _p(c, "s/m", "c = chi_exact/(1.5 U_ref): "
                                   "e = e_ref at U_ref exactly"),
                 "dissipation_hc_formula": _p(xf / (1.5 * U_ref), "s/m",
                                              "c = (1-e)/U_ref (Hunt & Crossley's chi; "
                                              f"realises e = {hc_restitution(xf):.6g})")},
             "input": "// Simbody 3.7, SI units (Pa, s/m); friction off for a normal impact\n"
                      f"hc.setBodyParameters(sphereSurf, {E_star:.9g}, {c:.9g}, 0.0, 0.0, "
                      "0.0);\n"
                      f"hc.setBodyParameters(groundSurf, {E_star * 1e12:.9g}, {c:.9g}, 0.0, "
                      "0.0, 0.0);",
             "realised_at_U_ref": {"e": e_ref,
                                   "t_c_s": float(hc_contact_time(xe) * _hertz_time_unit(
                                       t.M, t.k, np.array([U_ref]))[0])},
             "force_law": force_law_json(hertz_hc_law(t.M, t.k, 1.5 * c * t.k), False),
             "notes": ["e varies with speed as x0 = chi U/U_ref (compare_laws)",
                       "earlier exports gave stiffness as E*^(2/3) (Pa^(2/3)); Simbody takes "
                       "E* in Pa (measured: t_c 7.56 x too long with the former)"]}]


#: code -> its exporter (the names of :data:`CODES`)
EXPORTERS: dict[str, Callable[[Target], list[dict]]] = {
    "lammps": lammps, "liggghts": liggghts, "yade": yade, "mercurydpm": mercurydpm,
    "chrono": chrono, "drake": drake, "simbody": simbody, "musen": musen}

