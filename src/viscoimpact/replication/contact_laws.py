"""Which contact law should a DEM or multibody user pick?  The paper's impact against the laws
of the codes, calibrated the way users calibrate them, and parameter export.

The impact is that of the paper: a sphere of mass ``M`` and radius ``R`` on a rigid flat (the
polymer sphere on a metal target, Okuda & Choi; or a rigid steel ball on a polymer half-space,
Southern & Thomas: the quasistatic problem is the same, see the paper after Eq. 7).  Its Hertz
stiffness is that of the paper's force scale, ``F = 8 G sqrt(R) h^{3/2} / (3 (1 - nu))``
(Eq. 3 with a^2 = R h; ``F0 / h0^{3/2}`` of :mod:`viscoimpact.scales`), i.e.::

    F = k d^{3/2},   k = (4/3) E* sqrt(R),   E* = E / (1 - nu^2) = 2 G / (1 - nu),

with ``G = G_i(t_i)`` of the paper's model at the reference speed ``U_ref`` (for PMMA, PS, NR
G_i is constant; for BR it is Eq. (10)'s G_i at the reference impact duration).

The laws (``d`` the overlap, ``v = dd/dt`` > 0 on approach; force per particle mass below as
``F``):

``linear_const_e``
    Hooke spring and dashpot, ``F = k_lin d + c v`` with ``c = 2 zeta sqrt(M k_lin)`` and
    ``zeta = -ln e / sqrt(pi^2 + ln^2 e)``: the damped oscillator returns exactly ``e`` at every
    speed when the force may pull (``e = exp(-zeta pi / sqrt(1 - zeta^2))``), and a speed
    independent ``e`` (not equal to the input) when it is clipped at zero (Schwager & Poschel,
    Phys. Rev. E 75, 051304, 2007; Yade ``get_en_from_cn``).  ``k_lin`` is chosen so that the
    contact time ``pi / (omega0 sqrt(1 - zeta^2))`` equals the model's ``t_i(U_ref)`` (Yade
    ``ViscElMat(tc, en)``, MercuryDPM ``setCollisionTimeAndRestitutionCoefficient``).  Codes:
    LAMMPS ``hooke kn e ... damping coeff_restitution`` (gran_sub_mod_damping.cpp:
    ``damp = -2 ln e / sqrt(pi^2 + ln^2 e)``, prefactor ``damp sqrt(m_eff k_n)``), Yade
    ViscoelasticPM.cpp, MercuryDPM LinearViscoelasticNormalSpecies.cc.
``hertz_const_e``
    Hertz spring with the damping of Tsuji et al. (1992) as in LAMMPS ``hertz/material E e nu
    damping coeff_restitution`` (src/GRANULAR/gran_sub_mod_damping.cpp), LIGGGHTS ``model
    hertz`` (src/normal_model_hertz.h), Yade ``Ip2_FrictMat_FrictMat_MindlinPhys(en=...)``
    (pkg/dem/HertzMindlin.cpp), Chrono SMC ``Hertz`` (src/chrono/physics/ChContactSMC.h),
    MercuryDPM ``HertzianViscoelasticNormalSpecies`` (setElasticModulusAndRestitutionCoefficient;
    HertzianViscoelasticInteraction.cc)::

        F = k d^{3/2} + sqrt(5) |b| sqrt(M k) d^{1/4} v,   b = ln e / sqrt(ln^2 e + pi^2)

    (all five codes write the same coefficient: ``2 sqrt(5/6) |b| sqrt(S_n m)``,
    ``S_n = 2 E* sqrt(R d) = (3/2) k d^{1/2}``).  The force scales uniformly with speed, so
    ``e`` is speed independent.  Integrating it we find it equal, to 1e-10, to that of the
    linear spring-dashpot with the same damping ratio: the input ``e`` itself when the force
    may pull, Schwager & Poschel's larger value when it is clipped (Chrono, Yade, LIGGGHTS
    ``limitForce on``, LAMMPS ``limit_damping``); Antypov & Elliott (EPL 94, 50004, 2011,
    cited by MercuryDPM and Yade) map this damped Hertzian spring onto the linear one
    (:func:`hertz_const_e_restitution`).
``hunt_crossley``, ``lankarani_nikravesh``, ``flores``, ``gonthier``
    The multibody laws ``F = k d^{3/2} (1 + chi v / v0)`` with ``chi(e)`` of Hunt & Crossley
    (1975) ``3 (1 - e) / 2``, Lankarani & Nikravesh (1990) ``3 (1 - e^2) / 4``, Flores et al.
    (Mech. Mach. Theory 46, 2011) ``8 (1 - e) / (5 e)``, Gonthier et al. (Multibody Syst. Dyn.
    11, 2004) ``(1 - e^2) / e``; ``v0 = U_ref`` is the speed at which ``e`` was set.  Written
    ``F = k d^{3/2} + c d^{3/2} v`` with the fixed ``c = chi k / v0``, the law at another speed
    ``U`` dissipates with the same ``c``: its ``e`` depends on ``x0 = c U / k = chi U / v0``
    only.  ``v dv / dd = -(k/M) d^{3/2} (1 + a v)`` separates (``a = c/k``), so ``e`` is the
    root of ``f(-e x0) = f(x0)``, ``f(x) = x - ln(1 + x)``, and the contact time a quadrature
    (:func:`hc_restitution`, :func:`hc_contact_time`); the force never pulls (``1 + a v > 0``
    on the whole path).  The chi formulas are approximations of that root: the HC and LN ones
    are exact only as ``e -> 1`` (errors O((1 - e)^2)); Flores's and Gonthier's are built to
    hold at lower ``e`` too (:func:`chi_exact` gives the exact inverse).  Simbody's
    ``HuntCrossleyForce`` is this law with ``stiffness^{3/2} = E*`` and
    ``dissipation = chi / (1.5 v0)`` (Simbody/src/HuntCrossleyForce.cpp).
``kelvin_voigt``
    The viscoelastic Hertz law of Kuwabara & Kono and Brilliantov et al. (Phys. Rev. E 53,
    5382, 1996), ``F = k (d^{3/2} + A (3/2) d^{1/2} v)``, the paper's loading stage (Eq. 8 with
    ``A = eta_i / G_i``) kept through unloading; ``A`` is fitted over the speed range by least
    squares in ``e``; ``e(U)``, ``t_c(U)`` from :func:`viscoimpact.kelvin_voigt.
    solve_kelvin_voigt` at ``s = A (k/M)^{2/5} U^{1/5}``.  LAMMPS ``gran/hertz/history`` with
    ``Kn = (4/3) E*``, ``gamma_n = 2 E* A / M`` (doc/src/pair_gran.rst: ``F = sqrt(d R)(Kn d -
    m_eff gamma_n v)``), or ``pair granular`` ``damping viscoelastic`` (same ``eta_n0``).
``drake_point``
    Drake's compliant point contact, ``f_n = k x (1 + d v)`` with a *linear* spring
    (multibody/plant/multibody_plant.cc: ``fn_AC = k * x * (1.0 + d * vn)``; proximity
    properties ``point_contact_stiffness``, ``hunt_crossley_dissipation``,
    geometry/proximity_properties.cc).  The same separation gives ``e(x0 = d U)``; here ``d`` and
    ``k`` are solved so that ``e`` and ``t_c`` are exact at ``U_ref``.

The contact time ``t_c`` of a law is the time during which its force acts (to ``d = 0`` or, if
the force is clipped, to the force's zero); the model's is the paper's ``t_i`` (detachment,
``y_e = 0``).

Numerics: :func:`integrate_law` integrates any law written as ``F = sum_k c_k d^{i_k/4}
v^{j_k}`` in ``p = d^{1/4}`` and ``dt = 4 p^3 dsigma``, which turns every law above into a
polynomial system regular at both ends (as :mod:`viscoimpact.model` does with ``sqrt(y)``), by
scipy's DOP853 (rtol 1e-10) with the end events ``p = 0`` and, for clipped laws, ``F = 0``.
It is used for the ``hertz_const_e`` law and, in the tests, to check the closed forms and
quadratures independently.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
from scipy.integrate import IntegrationWarning, quad, solve_ivp
from scipy.optimize import brentq, minimize_scalar

from .. import __version__
from .. import materials as mt

#: The laws compared, in the order of the dataset's ``law`` coordinate.
LAWS = ("linear_const_e", "hertz_const_e", "hunt_crossley", "lankarani_nikravesh", "flores",
        "gonthier", "kelvin_voigt", "drake_point")

#: chi(e) of the multibody Hertz laws F = k d^{3/2} (1 + chi v/v0).
CHI: dict[str, Callable[[float], float]] = {
    "hunt_crossley": lambda e: 1.5 * (1.0 - e),
    "lankarani_nikravesh": lambda e: 0.75 * (1.0 - e * e),
    "flores": lambda e: 8.0 * (1.0 - e) / (5.0 * e),
    "gonthier": lambda e: (1.0 - e * e) / e,
}
CHI_SOURCES = {
    "hunt_crossley": "Hunt & Crossley, J. Appl. Mech. 42, 440 (1975): chi = 3(1-e)/2",
    "lankarani_nikravesh": "Lankarani & Nikravesh, J. Mech. Des. 112, 369 (1990): "
                           "chi = 3(1-e^2)/4",
    "flores": "Flores, Machado, Silva & Martins, Multibody Syst. Dyn. 25, 357 (2011): "
              "chi = 8(1-e)/(5e)",
    "gonthier": "Gonthier, McPhee, Lange & Piedboeuf, Multibody Syst. Dyn. 11, 209 (2004): "
                "chi = (1-e^2)/e",
}

#: The paper's materials with parameters in data/materials.yaml.
MATERIALS = ("BR", "NR", "PMMA", "PS")
#: Poisson ratio when none is given: config/config.yaml materials.poisson_ratio_glassy and
#: poisson_ratio_rubber (both 1/2; the paper gives none).
DEFAULT_NU = 0.5
#: Steel density of the balls of Southern & Thomas (config materials.density_steel).
RHO_STEEL = 7.8e3

#: Codes :func:`export_parameters` writes for.
CODES = ("lammps", "liggghts", "yade", "mercurydpm", "chrono", "drake", "simbody")
#: Where each code's parameter names and formulas were read (the project's code search).
CODE_SOURCES = {
    "lammps": [
        "lammps/lammps doc/src/pair_granular.rst (hertz/material E eta_n0|e nu; hooke, hertz)",
        "lammps/lammps doc/src/granular_damping_models.rst (coeff_restitution, tsuji, "
        "viscoelastic)",
        "lammps/lammps src/GRANULAR/gran_sub_mod_damping.cpp (GranSubModDampingCoeffRestitution"
        "::init: damp = -sqrt(3/2) 2 sqrt(5/6) ln e / sqrt(pi^2 + ln^2 e))",
        "lammps/lammps src/GRANULAR/gran_sub_mod_damping_kernel.h (prefactor damp "
        "sqrt(m_eff F_n/delta))",
        "lammps/lammps doc/src/fix_wall_gran.rst (wall: E_eff = E/(2(1-nu^2)), m_eff = particle "
        "mass, R_eff = particle radius)",
        "lammps/lammps doc/src/pair_gran.rst (gran/hertz/history: F = sqrt(delta R_eff) (Kn "
        "delta - m_eff gamma_n v_n); Kn pressure, gamma_n 1/(time distance))",
    ],
    "liggghts": [
        "CFDEMproject/LIGGGHTS-PUBLIC src/normal_model_hertz.h (kn = 4/3 Yeff sqrt(R d), gamman "
        "= -2 sqrt(5/6) betaeff sqrt(Sn meff), Sn = 2 Yeff sqrt(R d); limitForce)",
        "CFDEMproject/LIGGGHTS-PUBLIC src/global_properties.cpp (youngsModulus, poissonsRatio "
        "peratomtype; coefficientRestitution peratomtypepair; Yeff = 1/((1-nu1^2)/Y1 + "
        "(1-nu2^2)/Y2); betaeff = ln e/sqrt(ln^2 e + pi^2); SI check youngsModulus >= 5e6, "
        "0.05 < coefficientRestitution <= 1)",
        "CFDEMproject/LIGGGHTS-PUBLIC doc/fix_property.html (fix property/global syntax)",
    ],
    "yade": [
        "cosurgi/trunk pkg/dem/ViscoelasticPM.cpp (ViscElMat tc, en, et: kn = massR (pi^2 + "
        "ln^2 en)/tc^2, cn = -2 massR ln(en)/tc; a massless body takes the other's mass; "
        "normal force clipped at zero; get_en_from_cn)",
        "cosurgi/trunk pkg/dem/HertzMindlin.cpp (Ip2_FrictMat_FrictMat_MindlinPhys en: alpha = "
        "-2 sqrt(5/6) ln e/sqrt(ln^2 e + pi^2) sqrt(2 E sqrt(R)), cn = alpha sqrt(mbar) "
        "uN^{1/4}; E = Ea Eb/((1-Va^2)Eb + (1-Vb^2)Ea); R = Da Db/(Da + Db))",
        "cosurgi/trunk pkg/dem/Ig2_Facet_Sphere_ScGeom.cpp (Ig2_Wall_Sphere_ScGeom: radius1 = "
        "radius2 = sphere radius)",
    ],
    "mercurydpm": [
        "MercuryDPM Kernel/Species/NormalForceSpecies/HertzianViscoelasticNormalSpecies.cc "
        "(setElasticModulusAndRestitutionCoefficient: dissipation = sqrt(5 ln^2 e/(ln^2 e + "
        "pi^2)))",
        "MercuryDPM Kernel/Interactions/NormalForceInteractions/HertzianViscoelasticInteraction"
        ".cc (stiffness = 4/3 E sqrt(R_eff d); force = stiffness d - dissipation sqrt(m_eff "
        "stiffness) v_n)",
        "MercuryDPM Kernel/Species/NormalForceSpecies/LinearViscoelasticNormalSpecies.cc "
        "(setCollisionTimeAndRestitutionCoefficient(tc, e, mass): mass = 2/(1/m1 + 1/m2))",
        "(read in the kuwt/MercuryDPM_fork copy)",
    ],
    "chrono": [
        "projectchrono/chrono src/chrono/physics/ChContactSMC.h (Hertz, use_mat_props: Sn = 2 "
        "E_eff sqrt(R d), kn = 2/3 Sn, gn = -2 sqrt(5/6) beta sqrt(Sn m_eff); forceN < 0 -> 0; "
        "Flores model 'currently not implemented', falls through to Hooke)",
        "projectchrono/chrono src/chrono/physics/ChContactMaterialSMC.cpp (E_eff = 1/((1-nu1^2)"
        "/E1 + (1-nu2^2)/E2); young_modulus, poisson_ratio, restitution)",
        "projectchrono/chrono ChContactMaterialSMC.h (SetYoungModulus, SetPoissonRatio, "
        "SetRestitution, SetKn, SetGn); ChContactMaterialCompositionStrategy::"
        "CombineRestitution = min",
    ],
    "drake": [
        "RobotLocomotion/drake multibody/plant/multibody_plant.cc (fn_AC = k * x * (1.0 + d * "
        "vn), k, d from CombinePointContactParameters)",
        "RobotLocomotion/drake geometry/proximity_properties.cc (material group: "
        "point_contact_stiffness, hunt_crossley_dissipation)",
    ],
    "simbody": [
        "simbody/simbody Simbody/src/HuntCrossleyForce.cpp (setBodyParameters(surf, stiffness, "
        "dissipation, ...): k = k1 k2/(k1 + k2), c = (c1 k2 + c2 k1)/(k1 + k2), fH = 4/3 k d "
        "sqrt(R k d), f = fH (1 + 1.5 c v), f clipped at zero)",
    ],
}

_RTOL = 1e-10
#: 1 - x0 e below which a Hunt-Crossley contact counts as stuck (hc_contact_time -> inf)
_STICK = 1e-12


# --------------------------------------------------------------------------------------------
# input checks
# --------------------------------------------------------------------------------------------

def _positive(name: str, x) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive finite number; got {x!r}") from None
    if not (np.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a positive finite number; got {x!r}")
    return v


def _restitution(name: str, e) -> float:
    try:
        v = float(e)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number in (0, 1); got {e!r}") from None
    if not (0.0 < v < 1.0):
        raise ValueError(f"{name} must be a number in (0, 1); got {e!r}")
    return v


def _poisson(nu) -> float:
    try:
        v = float(nu)
    except (TypeError, ValueError):
        raise ValueError(f"nu must be a number in [0, 0.5]; got {nu!r}") from None
    if not (0.0 <= v <= 0.5):
        raise ValueError(f"nu must be a number in [0, 0.5]; got {nu!r}")
    return v


def _speeds(speeds) -> np.ndarray:
    try:
        s = np.asarray(speeds, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"speeds must be a 1-d array of positive speeds; got {speeds!r}") from None
    if s.ndim != 1 or s.size < 2:
        raise ValueError(f"speeds must be a 1-d array of at least 2 speeds; got shape {s.shape}")
    if not np.all(np.isfinite(s) & (s > 0)):
        raise ValueError(f"speeds must be positive and finite; got {speeds!r}")
    if np.any(np.diff(s) <= 0):
        raise ValueError("speeds must be strictly increasing")
    return s


# --------------------------------------------------------------------------------------------
# materials
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ImpactMaterial:
    """A polymer for the paper's model: ``G_i``, ``eta_i`` constants (Pa, Pa s) or callables of
    the impact duration (Eq. 10 for BR); ``rho`` (kg/m^3) for a sphere of the polymer itself,
    ``None`` for a rigid ball on a polymer half-space."""

    name: str
    G_i: float | Callable[[float], float]
    eta_i: float | Callable[[float], float]
    rho: float | None = None
    source: str = ""

    @property
    def time_dependent(self) -> bool:
        return callable(self.G_i)

    def moduli(self, t: float) -> tuple[float, float]:
        """(G_i, eta_i) at the impact duration ``t`` (s)."""
        g = self.G_i(t) if callable(self.G_i) else self.G_i
        h = self.eta_i(t) if callable(self.eta_i) else self.eta_i
        return float(g), float(h)


def paper_material(name: str, nu: float = DEFAULT_NU, data: dict | None = None) -> ImpactMaterial:
    """The paper's BR, NR, PMMA or PS from data/materials.yaml (SI).

    * PMMA, PS: the static shear modulus, the density and the ``eta_i`` the paper infers from
      Eq. (13) (1.1e3, 1e3 Pa s);
    * NR: the denser network of Fig. 4b, ``G = E/(2(1+nu))`` of E = 2.9e6 Pa, ``eta_i/G_i`` the
      middle of the printed (4.3-4.9)e-5 s (Eq. 11 fit);
    * BR: Eq. (10), ``G_i = C (1 + (T/t)^q)^{(1-q)/q}``, ``eta_i = C T (1 + (t/T)^q)^{(1-q)/q}``,
      T = 1.517e-3 s, q = 0.362, C = 0.87 G_e, G_e = E/(2(1+nu)) of E = 1.4e6 Pa (the reading
      of :mod:`viscoimpact.spectrum` and :mod:`viscoimpact.replication.approx7`, which reproduces
      Fig. 4).
    """
    from functools import partial

    from ..spectrum import effective_viscosity, relaxation_modulus
    from .fig4 import br_parameters, nr_dense_modulus

    nu = _poisson(nu)
    d = mt.load_materials() if data is None else data
    if name == "PMMA" or name == "PS":
        return ImpactMaterial(
            name, mt.quantity(d, f"materials.{name}.shear_modulus_static"),
            mt.quantity(d, f"materials.{name}.eta_i_reported"),
            mt.quantity(d, f"materials.{name}.density"),
            "static shear modulus, density and eta_i of the paper (Okuda & Choi spheres)")
    if name == "NR":
        G = nr_dense_modulus(d, nu)
        lam = float(np.mean(mt.quantity(d, "materials.NR.eta_over_G")))
        return ImpactMaterial(name, G, lam * G, None,
                              "G = E/(2(1+nu)), E = 2.9e6 Pa; eta_i/G_i = 4.6e-5 s (Eq. 11 fit)")
    if name == "BR":
        p = br_parameters(d, nu)
        return ImpactMaterial(
            name, partial(relaxation_modulus, T=p["T"], q=p["q"], C=p["C"]),
            partial(effective_viscosity, T=p["T"], q=p["q"], C=p["C"]), None,
            f"Eq. (10): T = {p['T']:g} s, q = {p['q']:g}, C = 0.87 G_e = {p['C']:.6g} Pa")
    raise ValueError(f"material must be one of {MATERIALS} or an ImpactMaterial; got {name!r}")


def paper_case(name: str, diameter: float | None = None, n_speeds: int = 25,
               nu: float = DEFAULT_NU) -> dict:
    """Realistic impacts of the paper's experiments: ``material``, ``M`` (kg), ``R`` (m),
    ``speeds`` (m/s, log-spaced over the experiments' range) and ``U_ref`` (their geometric
    middle).

    BR, NR: a steel ball (``diameter`` default 2.54 cm, the middle of Fig. 4's 0.64-5.08 cm) on
    the rubber at 0.03-1.7 m/s (Southern & Thomas); PMMA, PS: spheres of the polymer, 9.8 and
    9.85 mm, at 35-200 m/s (Okuda & Choi).
    """
    d = mt.load_materials()
    mat = paper_material(name, nu, d)
    if name in ("BR", "NR"):
        st = "experiments.southern_thomas_1972"
        D = 0.0254 if diameter is None else _positive("diameter", diameter)
        lo, hi = mt.quantity(d, f"{st}.speed_range")
        R = D / 2
        M = 4.0 / 3.0 * np.pi * RHO_STEEL * R**3
    else:
        D = (float(np.max(mt.quantity(d, f"materials.{name}.sphere_diameter")))
             if diameter is None else _positive("diameter", diameter))
        lo, hi = mt.quantity(d, "experiments.okuda_choi_1979.speed_range")
        R = D / 2
        M = 4.0 / 3.0 * np.pi * float(mat.rho) * R**3
    return {"material": mat, "M": float(M), "R": float(R), "nu": float(nu),
            "speeds": np.geomspace(lo, hi, int(n_speeds)), "U_ref": float(np.sqrt(lo * hi))}


def _as_material(material, nu: float) -> ImpactMaterial:
    if isinstance(material, ImpactMaterial):
        return material
    if isinstance(material, str):
        return paper_material(material, nu)
    raise ValueError(f"material must be one of {MATERIALS} or an ImpactMaterial; got "
                     f"{material!r}")


# --------------------------------------------------------------------------------------------
# the paper's model
# --------------------------------------------------------------------------------------------

def model_impact(material: ImpactMaterial, M: float, R: float, speeds, nu: float) -> dict:
    """The paper's model, Eqs. (8)-(9), at each speed (SI): ``e = sqrt(K)``, ``t_i``, ``K``,
    ``beta``, ``s`` and the ``G_i``, ``eta_i`` used.  Constant moduli: one call of
    :func:`viscoimpact.scales.impact`; BR: approximation (7) solved self-consistently in t_i
    (:func:`viscoimpact.replication.approx7.impact_approx7`)."""
    from ..scales import impact

    U = np.atleast_1d(np.asarray(speeds, dtype=float))
    if not material.time_dependent:
        G, eta = material.moduli(0.0)
        r = impact(G, eta, R, U, nu, M=M)
        out = {"K": np.asarray(r.K, float) * np.ones_like(U),
               "t_i": np.asarray(r.t_i, float) * np.ones_like(U),
               "beta": np.asarray(r.beta, float) * np.ones_like(U),
               "s": np.asarray(r.s, float) * np.ones_like(U),
               "G_i": np.full_like(U, G), "eta_i": np.full_like(U, eta)}
    else:
        from .approx7 import impact_approx7

        rows = [impact_approx7(material.G_i, material.eta_i, M, R, float(u), nu) for u in U]
        out = {k: np.array([r[k] for r in rows]) for k in ("K", "t_i", "beta", "s", "G_i",
                                                          "eta_i")}
    out["e"] = np.sqrt(out["K"])
    return out


def hertz_stiffness(G: float, R: float, nu: float) -> float:
    """k = (4/3) E* sqrt(R) = 8 G sqrt(R) / (3 (1 - nu)) (N/m^{3/2}), E* = 2 G/(1 - nu): the
    paper's F0/h0^{3/2} (sphere on a rigid flat, or rigid sphere on a half-space)."""
    return 8.0 * G * np.sqrt(R) / (3.0 * (1.0 - nu))


# --------------------------------------------------------------------------------------------
# a generic integrator for F = sum c d^{i/4} v^j
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ForceLaw:
    """A normal force law ``F = sum_k coef_k d^{i_k/4} v^{j_k}`` (N) on a mass ``M`` (kg); the
    first term is the elastic one (``j = 0``), ``d`` the overlap (m), ``v`` its rate (m/s)."""

    M: float
    terms: tuple[tuple[float, int, int], ...]
    name: str = ""


def linear_law(M: float, k: float, c: float) -> ForceLaw:
    """F = k d + c v (N): Hooke spring and dashpot."""
    return ForceLaw(M, ((k, 4, 0), (c, 0, 1)), "linear")


def hertz_tsuji_law(M: float, k: float, e: float) -> ForceLaw:
    """F = k d^{3/2} + sqrt(5) |b| sqrt(M k) d^{1/4} v, b = ln e / sqrt(ln^2 e + pi^2): the
    Hertz law with the constant-e damping of LAMMPS coeff_restitution, LIGGGHTS, Yade, Chrono,
    MercuryDPM (module docstring)."""
    lb = np.log(e)
    g = np.sqrt(5.0) * abs(lb) / np.sqrt(lb * lb + np.pi**2) * np.sqrt(M * k)
    return ForceLaw(M, ((k, 6, 0), (g, 1, 1)), "hertz_tsuji")


def hertz_hc_law(M: float, k: float, c: float) -> ForceLaw:
    """F = k d^{3/2} + c d^{3/2} v: the Hunt-Crossley family, c = chi k / v0."""
    return ForceLaw(M, ((k, 6, 0), (c, 6, 1)), "hertz_hc")


def kelvin_voigt_law(M: float, k: float, A: float) -> ForceLaw:
    """F = k (d^{3/2} + A (3/2) d^{1/2} v): Brilliantov et al. (1996)."""
    return ForceLaw(M, ((k, 6, 0), (1.5 * k * A, 2, 1)), "kelvin_voigt")


def linear_hc_law(M: float, k: float, d: float) -> ForceLaw:
    """F = k x (1 + d v): Drake's point contact (linear spring, Hunt-Crossley dissipation)."""
    return ForceLaw(M, ((k, 4, 0), (k * d, 4, 1)), "linear_hc")


def integrate_law(law: ForceLaw, U: float, no_tension: bool = False,
                  rtol: float = _RTOL) -> tuple[float, float]:
    """Restitution coefficient and contact time (s) of ``law`` for an impact at ``U`` (m/s).

    The motion ``M d'' = -F(d, d')``, ``d(0) = 0``, ``d'(0) = U`` is integrated in
    ``p = d^{1/4}`` with ``dt = 4 p^3 dsigma`` (``dp/dsigma = v``, ``dv/dsigma = -4 p^3 F/M``,
    polynomial for every term ``d^{i/4} v^j``) after scaling by ``U`` and the length at which
    the elastic term balances ``M U^2``; scipy DOP853, relative tolerance ``rtol``.  The
    contact ends at ``d = 0`` or, with ``no_tension``, where the force vanishes (the particle
    then leaves freely).  Returns ``(e, t_c)``.
    """
    U = _positive("U", U)
    M = _positive("law.M", law.M)
    if not law.terms or law.terms[0][2] != 0:
        raise ValueError("law.terms must start with the elastic term (j = 0)")
    cs, i_s, _ = law.terms[0]
    cs = _positive("elastic coefficient", cs) / M
    L = (U * U / cs) ** (1.0 / (i_s / 4.0 + 1.0))
    T = L / U
    hat = [(c / M * L ** (i / 4.0 + 1.0) * U ** (j - 2), i, j) for c, i, j in law.terms]
    i0 = min(i for _, i, _ in hat)

    def force(p, u):
        return sum(c * p**i * u**j for c, i, j in hat)

    def rhs(_s, y):
        p, u, _t = y
        w = 4.0 * p**3
        return [u, -w * force(p, u), w]

    def ev_p(_s, y):
        return y[0]

    def ev_f(_s, y):
        p, u = y[0], y[1]
        return sum(c * p ** (i - i0) * u**j for c, i, j in hat)

    ev_p.terminal = True
    ev_p.direction = -1
    ev_f.terminal = True
    ev_f.direction = -1
    events = [ev_p, ev_f] if no_tension else [ev_p]
    sol = solve_ivp(rhs, (0.0, 1e6), [0.0, 1.0, 0.0], method="DOP853", rtol=rtol,
                    atol=rtol * 1e-3, events=events)
    if sol.status != 1:
        raise RuntimeError(f"integrate_law: no end of contact found for {law.name} at U={U!r} "
                           f"({sol.message})")
    _p, u, t = sol.y[:, -1]
    return float(-u), float(t * T)


# --------------------------------------------------------------------------------------------
# closed forms: linear spring-dashpot and the Hunt-Crossley family
# --------------------------------------------------------------------------------------------

def hertz_const_e_restitution(e_input: float, no_tension: bool = False) -> float:
    """Realised e of the Hertz constant-e law (:func:`hertz_tsuji_law`) entered with
    ``e_input``: that of the linear oscillator with the same damping ratio
    ``zeta(e_input)``, i.e. ``e_input`` itself when the force may pull and Schwager & Poschel's
    clipped value (:func:`linear_response`) when it may not.  Antypov & Elliott (EPL 94, 50004,
    2011) map the damped Hertzian spring of this law onto the linear one; the tests confirm the
    equality to 1e-10 by integrating both laws, with and without clipping."""
    z = damping_ratio(e_input)
    return linear_response(z, 1.0, no_tension)[0]


def damping_ratio(e: float) -> float:
    """zeta = -ln e / sqrt(pi^2 + ln^2 e), the damping ratio of a linear oscillator that
    returns ``e`` when its force may pull (LAMMPS hooke coeff_restitution, Yade ViscElMat)."""
    lb = np.log(_restitution("e", e))
    return -lb / np.sqrt(np.pi**2 + lb * lb)


def linear_response(zeta: float, omega0: float, no_tension: bool = False) -> tuple[float, float]:
    """(e, t_c) of ``d'' + 2 zeta omega0 d' + omega0^2 d = 0`` started at d = 0 (underdamped,
    0 <= zeta < 1).  Contact to ``d = 0``: ``omega t_c = pi``, ``e = exp(-zeta omega0 t_c)``;
    ``no_tension`` (force ``omega0^2 d + 2 zeta omega0 d'`` clipped): the contact ends where the
    force vanishes, ``omega t_c = pi - atan2(2 b omega, omega^2 - b^2)``, ``b = zeta omega0``,
    ``e = exp(-b t_c)`` (Schwager & Poschel 2007; Yade get_en_from_cn)."""
    if not (0.0 <= zeta < 1.0):
        raise ValueError(f"zeta must be in [0, 1) (underdamped); got {zeta!r}")
    omega0 = _positive("omega0", omega0)
    b = zeta * omega0
    w = omega0 * np.sqrt(1.0 - zeta * zeta)
    phase = np.pi - (np.arctan2(2.0 * b * w, w * w - b * b) if no_tension else 0.0)
    tc = phase / w
    return float(np.exp(-b * tc)), float(tc)


def _f(x: float) -> float:
    return x - np.log1p(x)


def _psi(y: float) -> float:
    """(y - ln(1+y))/y^2, by its series for small y."""
    if abs(y) < 1e-3:
        return 0.5 - y / 3 + y * y / 4 - y**3 / 5 + y**4 / 6 - y**5 / 7
    return (y - np.log1p(y)) / (y * y)


def _hc_end(x0: float) -> tuple[float, float]:
    """(e, z) of the Hunt-Crossley family at ``x0``, with ``z = 1 - e x0`` (> 0) computed
    without cancellation; see :func:`hc_restitution`."""
    x0 = float(x0)
    if not (np.isfinite(x0) and x0 >= 0):
        raise ValueError(f"x0 must be finite and >= 0; got {x0!r}")
    if x0 == 0.0:
        return 1.0, 1.0
    if x0 < 0.05:
        n = np.arange(2, 60)
        sign = (-1.0) ** n

        def h(e):
            return float(np.sum(x0 ** (n - 2) * (e**n - sign) / n))

        e = brentq(h, 0.0, 1.0, xtol=1e-16, rtol=1e-15)
        return e, 1.0 - e * x0
    # with z = 1 + x_e = 1 - e x0 > 0: z - 1 - ln z = f(x0), solved for ln z (z underflows
    # towards the sticking limit e -> 1/x0 of large x0)
    F = _f(x0)

    def g(lz):
        return np.expm1(lz) - lz - F

    lz = brentq(g, -(F + 2.0), 0.0, xtol=1e-300, rtol=1e-15)
    return float(-np.expm1(lz) / x0), float(np.exp(lz))


def hc_restitution(x0: float) -> float:
    """e of ``F = k d^n (1 + a v)`` for ``x0 = a U`` (any spring exponent n): the root in
    (0, min(1, 1/x0)) of ``f(-e x0) = f(x0)``, ``f(x) = x - ln(1 + x)``, from the first integral
    ``int v dv/(1 + a v) = -(k/M) int d^n dd`` between ``d = 0`` at impact and at separation.
    Small ``x0``: the series ``sum_n x0^{n-2} (e^n - (-1)^n)/n`` of f's difference; otherwise
    solved for ``ln(1 - e x0)``, accurate up to the sticking limit ``e -> 1/x0``."""
    return _hc_end(x0)[0]


def chi_exact(e: float) -> float:
    """The exact ``x0 = chi`` at which ``hc_restitution(x0) = e``: the root in (0, 1/e) of
    ``ln(1 + x) - ln(1 - e x) = (1 + e) x`` (tends to Hunt & Crossley's 3(1-e)/2 as e -> 1)."""
    e = _restitution("e", e)

    def g(x):
        return np.log1p(x) - np.log1p(-e * x) - (1.0 + e) * x

    lo = 1e-6 * (1.0 - e)
    while g(lo) >= 0:  # tiny x: g ~ x^2 (e^2 - 1)/2 < 0
        lo *= 0.1

    # in ln z, z = 1 - e x (z underflows as e -> 0, where x -> 1/e)
    def h(lz):
        x = -np.expm1(lz) / e
        return np.log1p(x) - (1.0 + e) * x - lz

    lz = brentq(h, -(1.0 + e) / e - 2.0, np.log1p(-e * lo), xtol=1e-300, rtol=1e-15)
    return float(-np.expm1(lz) / e)


def hc_contact_time(x0: float, n: float = 1.5) -> float:
    """Dimensionless contact time of ``F = k d^n (1 + a v)``, ``x0 = a U``, in the unit
    ``T = L/U``, ``L = (M U^2/k)^{1/(n+1)}``: with ``w = v/U``,
    ``t = int_{-e}^{1} dw / (d(w)^n (1 + x0 w))``, ``d^{n+1} = (n+1) (F(1) - F(w))``,
    ``F(w) = int_0^w s ds/(1 + x0 s)``; the endpoint singularities ``|w - w_end|^{-n/(n+1)}``
    are left to the weight of scipy's QAWS (``quad(..., weight='alg')``).  ``x0 = 0``: Hertz,
    ``(4/5)^{3/5} B(2/5, 1/2)`` for n = 3/2, ``pi`` for n = 1.  Near the sticking limit
    (``1 - x0 e < 1e-12``: the speed nears ``-1/a``, where the force vanishes while the
    overlap has not) the time grows without bound and ``inf`` is returned."""
    e, c = _hc_end(x0)
    if c < _STICK:
        return np.inf
    a = n / (n + 1.0)

    def ratio(w):
        # (F(1) - F(w)) / ((1 - w)(w + e)), from whichever end is nearer (no cancellation)
        if w + e < 1.0 - w:
            y = x0 * (w + e) / c
            return (e - _psi(y) * (w + e) / c) / (c * (1.0 - w))
        q = 1.0 + x0 * w
        y = x0 * (1.0 - w) / q
        return (w + _psi(y) * (1.0 - w) / q) / (q * (w + e))

    def g(w):
        return ((n + 1.0) * ratio(w)) ** (-a) / (1.0 + x0 * w)

    # each end's singularity goes to the QAWS weight of its own piece; 1/(1 + x0 w) peaks at
    # the lower end when c = 1 - x0 e is small (near sticking), which bisection resolves
    m = 0.5 * (1.0 - e)
    opts = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 400}
    with warnings.catch_warnings():
        # QAWS flags roundoff only near sticking (x0 ~ 20: still 3e-9 against integrate_law)
        warnings.simplefilter("ignore", IntegrationWarning)
        lo, _ = quad(lambda w: g(w) * (1.0 - w) ** -a, -e, m, weight="alg", wvar=(-a, 0.0),
                     **opts)
        hi, _ = quad(lambda w: g(w) * (w + e) ** -a, m, 1.0, weight="alg", wvar=(0.0, -a),
                     **opts)
    return float(lo + hi)


# --------------------------------------------------------------------------------------------
# the laws, calibrated as users calibrate them
# --------------------------------------------------------------------------------------------

@dataclass
class Calibration:
    """A law's parameters for one material and ball, fixed at ``U_ref``: ``k`` (the Hertz
    k, N/m^{3/2}, or the linear k, N/m), ``params`` (law specific, SI) and the realised
    ``e``/``t_c`` functions of the speed."""

    law: str
    params: dict = field(default_factory=dict)
    evaluate: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None


_LINEAR = ("linear_const_e", "drake_point")


def _hertz_time_unit(M: float, k: float, U: np.ndarray) -> np.ndarray:
    return (M / k) ** 0.4 * U**-0.2


def _calibrate(law: str, M: float, k: float, e_ref: float, t_ref: float, U_ref: float,
               kv_target: tuple[np.ndarray, np.ndarray] | None, A0: float,
               no_tension: bool) -> Calibration:
    if law == "linear_const_e":
        z = damping_ratio(e_ref)
        w0 = np.pi / (t_ref * np.sqrt(1.0 - z * z))
        e_l, tau = linear_response(z, w0, no_tension)

        def ev(U):
            return np.full(U.shape, e_l), np.full(U.shape, tau)

        return Calibration(law, {"e_input": e_ref, "zeta": z, "k_lin": M * w0 * w0,
                                 "c_lin": 2.0 * z * w0 * M}, ev)
    if law == "hertz_const_e":
        _e, tc1 = integrate_law(hertz_tsuji_law(M, k, e_ref), 1.0, no_tension)
        e_h = hertz_const_e_restitution(e_ref, no_tension)
        unit1 = _hertz_time_unit(M, k, np.array([1.0]))[0]
        tau = tc1 / unit1

        def ev(U):
            return np.full(U.shape, e_h), tau * _hertz_time_unit(M, k, U)

        return Calibration(law, {"e_input": e_ref}, ev)
    if law in CHI:
        chi = CHI[law](e_ref)

        def ev(U):
            x0 = chi * U / U_ref
            e = np.array([hc_restitution(x) for x in x0])
            t = np.array([hc_contact_time(x, 1.5) for x in x0]) * _hertz_time_unit(M, k, U)
            return e, t

        return Calibration(law, {"e_input": e_ref, "chi": chi, "chi_exact": chi_exact(e_ref),
                                 "c": chi * k / U_ref}, ev)
    if law == "kelvin_voigt":
        from ..kelvin_voigt import solve_kelvin_voigt

        end = "force" if no_tension else "contact"
        U_fit, e_fit = kv_target

        def kv(U, A):
            s = A * (k / M) ** 0.4 * U**0.2
            r = solve_kelvin_voigt(np.ones_like(s), s, end=end)
            return np.asarray(r.eps, float), np.asarray(r.tau_c, float) * _hertz_time_unit(
                M, k, U)

        def cost(la):
            return float(np.sum((kv(U_fit, np.exp(la))[0] - e_fit) ** 2))

        lo, hi = np.log(A0) - 6.0, np.log(A0) + 6.0
        res = minimize_scalar(cost, bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10, "maxiter": 500})
        A = float(np.exp(res.x))
        if not (lo + 1e-3 < res.x < hi - 1e-3):
            raise RuntimeError(f"kelvin_voigt: the least-squares A={A!r} sits on the search "
                               f"bound around A0={A0!r}")
        return Calibration(law, {"A": A, "A0_eta_over_G": A0,
                                 "rms_e_residual": float(np.sqrt(res.fun / U_fit.size))},
                           lambda U: kv(U, A))
    if law == "drake_point":
        x0 = chi_exact(e_ref)
        tau = hc_contact_time(x0, 1.0)
        k_lin = M * (tau / t_ref) ** 2
        dd = x0 / U_ref

        def ev(U):
            x = dd * U
            e = np.array([hc_restitution(v) for v in x])
            t = np.array([hc_contact_time(v, 1.0) for v in x]) * np.sqrt(M / k_lin)
            return e, t

        return Calibration(law, {"k_lin": k_lin, "d": dd}, ev)
    raise ValueError(f"law must be one of {LAWS}; got {law!r}")


# --------------------------------------------------------------------------------------------
# comparison
# --------------------------------------------------------------------------------------------

def _var(dims, data, long_name: str, units: str) -> tuple:
    return (dims, np.asarray(data), {"long_name": long_name, "units": units})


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
    nu = _poisson(nu)
    mat = _as_material(material, nu)
    M = _positive("M", M)
    R = _positive("R", R)
    U_ref = _positive("U_ref", U_ref)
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
               "M_kg": M, "R_m": R, "nu": nu, "U_ref_m_s": U_ref, "e_ref": e_ref,
               "t_ref_s": t_ref, "stiffness": stiffness, "G_ref_Pa": G_ref, "eta_ref_Pa_s": eta_ref,
               "E_star_Pa": E_star, "k_hertz_N_m1.5": k, "no_tension": int(no_tension),
               "calibration": json.dumps(params), "package_version": __version__},
    )
    return ds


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

def _p(value: float, unit: str, meaning: str) -> dict:
    return {"value": float(value), "unit": unit, "meaning": meaning}


def _tsuji_input_for(e_target: float, no_tension: bool) -> float:
    """The e to enter in the Hertz constant-e law so that it *realises* ``e_target``."""
    if not no_tension:
        return e_target  # exact when the force may pull (module docstring)
    z, _w = _linear_clipped(e_target, 1.0)
    return float(np.exp(-z * np.pi / np.sqrt(1.0 - z * z)))


def _linear_clipped(e_target: float, t_target: float) -> tuple[float, float]:
    """(zeta, omega0) of the clipped linear law that realises (e_target, t_target)."""
    def g(z):
        return linear_response(z, 1.0, True)[0] - e_target

    z = brentq(g, 0.0, 1.0 - 1e-12, xtol=1e-15)
    tau = linear_response(z, 1.0, True)[1]
    return z, tau / t_target


def _yade_viscel(kn: float, cn: float, massR: float) -> tuple[float, float]:
    """(tc, en) to give Yade's ViscElMat so that with its reduced mass ``massR`` it computes
    ``kn = massR (pi^2 + ln^2 en)/tc^2``, ``cn = -2 massR ln(en)/tc`` equal to the wanted
    ``kn``, ``cn`` (ViscoelasticPM.cpp); NaN if none does (``kn/massR <= (cn/2 massR)^2``)."""
    b = cn / (2.0 * massR)
    w2 = kn / massR - b * b
    if w2 <= 0:
        return np.nan, np.nan  # no (tc, en) gives this kn, cn with this reduced mass
    tc = np.pi / np.sqrt(w2)
    return float(tc), float(np.exp(-b * tc))


def export_parameters(material, M: float, R: float, U_ref: float, code: str, *,
                      nu: float = DEFAULT_NU, speeds=None) -> dict:
    """Contact parameters for ``code`` (one of :data:`CODES`) that reproduce the paper's model
    at ``U_ref`` for this sphere on a rigid flat, with units, the matching speed, the realised
    ``e``/``t_c`` at ``U_ref`` and where each name comes from (:data:`CODE_SOURCES`).

    ``speeds`` (default ``U_ref`` x [0.2, 5], 15 points) is the range over which the
    Kelvin-Voigt ``A`` is fitted (LAMMPS only).  Returns ``{"code", "material", "M_kg", "R_m",
    "nu", "matched_at_speed", "target", "variants": [...], "sources"}``; each variant names the
    law, its parameters ``{name: {value, unit, meaning}}``, an input snippet and notes.
    """
    if code not in CODES:
        raise ValueError(f"code must be one of {CODES}; got {code!r}")
    nu = _poisson(nu)
    mat = _as_material(material, nu)
    M = _positive("M", M)
    R = _positive("R", R)
    U_ref = _positive("U_ref", U_ref)
    grid = (np.geomspace(0.2 * U_ref, 5.0 * U_ref, 15) if speeds is None else _speeds(speeds))
    mod = model_impact(mat, M, R, np.array([U_ref]), nu)
    e_ref, t_ref = float(mod["e"][0]), float(mod["t_i"][0])
    G = float(mod["G_i"][0])
    E_star = 2.0 * G / (1.0 - nu)
    E = 2.0 * G * (1.0 + nu)
    k = hertz_stiffness(G, R, nu)
    k_pressure = 4.0 / 3.0 * E_star
    z = damping_ratio(e_ref)
    w0 = np.pi / (t_ref * np.sqrt(1.0 - z * z))
    k_lin, c_lin = M * w0 * w0, 2.0 * z * w0 * M
    tsuji_free = integrate_law(hertz_tsuji_law(M, k, e_ref), U_ref, False)
    tsuji_clip = integrate_law(hertz_tsuji_law(M, k, e_ref), U_ref, True)
    wall = ("rigid wall: give the wall a Young's modulus >= 1e6 x the particle's (E_eff -> "
            "E/(1-nu^2) to 1e-6)")
    common_t = f"t_c = {tsuji_free[1]:.6g} s against the model's t_i = {t_ref:.6g} s at U_ref"
    v: list[dict] = []

    def hertz_e_variant(name, params, snippet, no_tension, notes):
        e_real = tsuji_clip[0] if no_tension else tsuji_free[0]
        t_real = tsuji_clip[1] if no_tension else tsuji_free[1]
        d = {"name": name, "law": "hertz_const_e", "parameters": params, "input": snippet,
             "realised_at_U_ref": {"e": e_real, "t_c_s": t_real}, "notes": list(notes)}
        e_use = e_ref
        if no_tension:
            e_use = _tsuji_input_for(e_ref, True)
            d["parameters"]["e_for_exact_match"] = _p(
                e_use, "1", "restitution input that makes the clipped law realise e_ref "
                            f"= {e_ref:.6g} (the code clips the force at zero)")
        # e does not depend on the modulus, t_c ~ k^(-2/5): the modulus that also gives t_i
        t_use = integrate_law(hertz_tsuji_law(M, k, e_use), U_ref, no_tension)[1]
        key = next(iter(params))
        d["parameters"][f"{key}_for_t_c_match"] = _p(
            params[key]["value"] * (t_use / t_ref) ** 2.5, params[key]["unit"],
            f"{key} that gives t_c = t_i(U_ref) = {t_ref:.6g} s as well (with the e input "
            f"{e_use:.6g})")
        return d

    if code == "lammps":
        E_wall_in = 2.0 * (1.0 - nu * nu) * E_star
        v.append(hertz_e_variant(
            "hertz/material + coeff_restitution (fix wall/gran granular)",
            {"E": _p(E_wall_in, "Pa", "Young's modulus entered for the wall contact: fix "
                     "wall/gran uses E_eff = E/(2(1-nu^2)), so E = 2(1-nu^2) E* gives E_eff = "
                     "E*"),
             "e": _p(e_ref, "1", "normal coefficient of restitution (damping coeff_restitution)"),
             "nu": _p(nu, "1", "Poisson ratio")},
            f"fix wall all wall/gran granular hertz/material {E_wall_in:.6g} {e_ref:.6g} {nu:g} "
            "tangential linear_nohistory 0.0 0.0 damping coeff_restitution zplane 0.0 NULL",
            False, ["e is realised exactly at every speed (the force may pull; with "
                    "limit_damping it is larger: see the Chrono variant)", common_t]))
        v.append(hertz_e_variant(
            "hertz + coeff_restitution (pressure-unit k_n)",
            {"kn": _p(k_pressure, "Pa", "k_n of F = k_n R^(1/2) d^(3/2): (4/3) E*"),
             "e": _p(e_ref, "1", "normal coefficient of restitution")},
            f"fix wall all wall/gran granular hertz {k_pressure:.6g} {e_ref:.6g} "
            "tangential linear_nohistory 0.0 0.0 damping coeff_restitution zplane 0.0 NULL",
            False, [common_t]))
        cal = _calibrate("kelvin_voigt", M, k, e_ref, t_ref, U_ref,
                         (grid, model_impact(mat, M, R, grid, nu)["e"]), float(
                             mod["eta_i"][0]) / G, False)
        A = cal.params["A"]
        e_kv, t_kv = cal.evaluate(np.array([U_ref]))
        gam = 2.0 * E_star * A / M
        v.append({"name": "gran/hertz/history (Kelvin-Voigt / Brilliantov)",
                  "law": "kelvin_voigt",
                  "parameters": {
                      "Kn": _p(k_pressure, "Pa", "(4/3) E*"),
                      "gamma_n": _p(gam, "1/(s m)", "2 E* A / M, A fitted by least squares in e "
                                    f"over {grid[0]:.4g}-{grid[-1]:.4g} m/s"),
                      "A": _p(A, "s", "Kelvin-Voigt dissipative constant of F = k (d^(3/2) + "
                              "A (3/2) d^(1/2) v)")},
                  "input": f"fix wall all wall/gran hertz/history {k_pressure:.6g} NULL "
                           f"{gam:.6g} NULL 0.0 0 zplane 0.0 NULL",
                  "realised_at_U_ref": {"e": float(e_kv[0]), "t_c_s": float(t_kv[0])},
                  "notes": ["e varies with speed as the model's loading stage does; "
                            "pair granular: hertz/material ... damping viscoelastic with "
                            "eta_n0 = gamma_n"]})
        v.append({"name": "hooke + coeff_restitution (linear, constant e)",
                  "law": "linear_const_e",
                  "parameters": {"kn": _p(k_lin, "N/m", "linear stiffness giving t_c = t_i "
                                          "(U_ref)"),
                                 "e": _p(e_ref, "1", "normal coefficient of restitution"),
                                 "gamma_n_gran_hooke": _p(c_lin / M, "1/s", "the same dashpot "
                                                          "for pair/fix gran/hooke: c/m_eff")},
                  "input": f"fix wall all wall/gran granular hooke {k_lin:.6g} {e_ref:.6g} "
                           "tangential linear_nohistory 0.0 0.0 damping coeff_restitution "
                           "zplane 0.0 NULL",
                  "realised_at_U_ref": {"e": e_ref, "t_c_s": t_ref},
                  "notes": ["contact time independent of speed (the model's falls as "
                            "U^-1/5)"]})
    elif code == "liggghts":
        v.append(hertz_e_variant(
            "model hertz (Tsuji damping)",
            {"youngsModulus": _p(E, "Pa", "particle type; wall type >= 1e6 x this"),
             "poissonsRatio": _p(nu, "1", "particle type (and wall)"),
             "coefficientRestitution": _p(e_ref, "1", "peratomtypepair, particle-wall entry")},
            f"fix m1 all property/global youngsModulus peratomtype {E:.6g} {E * 1e6:.6g}\n"
            f"fix m2 all property/global poissonsRatio peratomtype {nu:g} {nu:g}\n"
            f"fix m3 all property/global coefficientRestitution peratomtypepair 2 "
            f"{e_ref:.6g} {e_ref:.6g} {e_ref:.6g} {e_ref:.6g}\n"
            "pair_style gran model hertz tangential history",
            False, [wall, "limitForce off (default): exact e; limitForce on: see "
                    "e_for_exact_match of the Chrono/Yade export",
                    "LIGGGHTS refuses youngsModulus < 5e6 in SI units "
                    "(global_properties.cpp): for the rubbers use units cgs", common_t]))
    elif code == "yade":
        z_c, w_c = _linear_clipped(e_ref, t_ref)
        kn_c, cn_c = M * w_c * w_c, 2.0 * z_c * w_c * M
        tc0, en0 = _yade_viscel(kn_c, cn_c, 0.5 * M)
        tc1, en1 = _yade_viscel(kn_c, cn_c, M)
        v.append({"name": "ViscElMat (linear spring-dashpot)", "law": "linear_const_e",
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
                  "realised_at_U_ref": {"e": e_ref, "t_c_s": t_ref},
                  "notes": ["Law2_ScGeom_ViscElPhys_Basic clips the normal force at zero; tc, "
                            "en above include that (Schwager & Poschel), so e_ref and t_i are "
                            "met at every speed / at U_ref",
                            "tc, en NaN (null in JSON): with the reduced mass M/2 of a "
                            "massless wall no ViscElMat input gives this damping (give the "
                            "wall a large mass)"]})
        v.append(hertz_e_variant(
            "FrictMat + Ip2_FrictMat_FrictMat_MindlinPhys(en) (Hertz, Tsuji damping)",
            {"young": _p(E, "Pa", "FrictMat.young of the sphere; the wall's >= 1e6 x"),
             "young_if_R_half": _p(E * np.sqrt(2.0), "Pa", "if the contact's R = Da Db/(Da+Db)"
                                   " comes out as R/2 (Wall contacts: radius1 = radius2 = R)"),
             "poisson": _p(nu, "1", "FrictMat.poisson"),
             "en": _p(e_ref, "1", "Ip2_FrictMat_FrictMat_MindlinPhys.en (a MatchMaker)")},
            f"Ip2_FrictMat_FrictMat_MindlinPhys(en=MatchMaker(algo='val', val={e_ref:.6g}))",
            True, ["Law2_ScGeom_MindlinPhys_Mindlin clips the normal force at zero", wall]))
    elif code == "mercurydpm":
        v.append(hertz_e_variant(
            "HertzianViscoelasticNormalSpecies",
            {"elasticModulus": _p(E_star, "Pa", "effective E* (enters as 4/3 E sqrt(R d))"),
             "restitution": _p(e_ref, "1", "second argument of "
                               "setElasticModulusAndRestitutionCoefficient")},
            f"species->setElasticModulusAndRestitutionCoefficient({E_star:.6g}, {e_ref:.6g});",
            False, ["force may pull (no clip): exact e", common_t]))
        v.append({"name": "LinearViscoelasticNormalSpecies", "law": "linear_const_e",
                  "parameters": {"tc": _p(t_ref, "s", "collision time"),
                                 "e": _p(e_ref, "1", "restitution coefficient"),
                                 "mass": _p(2.0 * M, "kg", "2/(1/m1 + 1/m2) with a wall of "
                                            "infinite mass: 2 M")},
                  "input": f"species->setCollisionTimeAndRestitutionCoefficient({t_ref:.6g}, "
                           f"{e_ref:.6g}, {2.0 * M:.6g});",
                  "realised_at_U_ref": {"e": e_ref, "t_c_s": t_ref},
                  "notes": ["speed-independent e and t_c"]})
    elif code == "chrono":
        v.append(hertz_e_variant(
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
                   "ContactForceModel::Flores is not implemented (falls through to Hooke)"]))
    elif code == "drake":
        cal = _calibrate("drake_point", M, k, e_ref, t_ref, U_ref, None, 1.0, False)
        v.append({"name": "compliant point contact", "law": "drake_point",
                  "parameters": {
                      "point_contact_stiffness": _p(cal.params["k_lin"], "N/m", "linear k of "
                                                    "fn = k x (1 + d v)"),
                      "hunt_crossley_dissipation": _p(cal.params["d"], "s/m", "d, solved so "
                                                      "that e = e_ref at U_ref exactly")},
                  "input": "<drake:proximity_properties><drake:point_contact_stiffness>"
                           f"{cal.params['k_lin']:.6g}</drake:point_contact_stiffness>"
                           f"<drake:hunt_crossley_dissipation>{cal.params['d']:.6g}"
                           "</drake:hunt_crossley_dissipation></drake:proximity_properties>",
                  "realised_at_U_ref": {"e": e_ref, "t_c_s": t_ref},
                  "notes": ["Drake's point contact is linear in x, not Hertz: t_c is "
                            "speed independent, e falls with d U",
                            "give the ground the same dissipation and a much larger stiffness"
                            " (k is the series combination)"]})
    elif code == "simbody":
        xe = chi_exact(e_ref)
        xf = CHI["hunt_crossley"](e_ref)
        v.append({"name": "HuntCrossleyForce", "law": "hunt_crossley",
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
                                            M, k, np.array([U_ref]))[0])},
                  "notes": ["e varies with speed as x0 = chi U/U_ref (compare_laws)"]})
    return {"code": code, "material": mat.name, "M_kg": M, "R_m": R, "nu": nu,
            "matched_at_speed": _p(U_ref, "m/s", "speed at which the parameters reproduce the "
                                   "model"),
            "target": {"e": e_ref, "t_i_s": t_ref, "G_i_Pa": G, "E_star_Pa": E_star,
                       "k_hertz_N_m1.5": k},
            "variants": v, "sources": CODE_SOURCES[code]}


def restitution_table(material, M: float, R: float, speeds, nu: float = DEFAULT_NU
                      ) -> pd.DataFrame:
    """The model's e(U0), t_i(U0) (with K, beta) for codes that take a tabulated restitution
    coefficient; column names carry the units."""
    nu = _poisson(nu)
    mat = _as_material(material, nu)
    U = _speeds(speeds)
    mod = model_impact(mat, _positive("M", M), _positive("R", R), U, nu)
    return pd.DataFrame({"U0_m_s": U, "e": mod["e"], "t_i_s": mod["t_i"], "K": mod["K"],
                         "beta": mod["beta"]})


def _jsonable(x):
    """NaN -> None (JSON has no NaN), numpy scalars -> Python numbers, recursively."""
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, float | np.floating):
        return None if not np.isfinite(x) else float(x)
    return x


def write_exports(directory, material, M: float, R: float, U_ref: float, *,
                  codes: Sequence[str] = CODES, speeds=None, nu: float = DEFAULT_NU
                  ) -> dict[str, Path]:
    """Write ``<code>.json`` (:func:`export_parameters`; NaN written as null) for each of
    ``codes`` and
    ``restitution_table.csv`` (:func:`restitution_table` over ``speeds``, default U_ref x
    [0.2, 5]) into ``directory``; returns the paths by name."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    grid = (np.geomspace(0.2 * float(U_ref), 5.0 * float(U_ref), 15) if speeds is None
            else speeds)
    paths = {}
    for c in codes:
        d = export_parameters(material, M, R, U_ref, c, nu=nu, speeds=grid)
        p = out / f"{c}.json"
        p.write_text(json.dumps(_jsonable(d), indent=2, allow_nan=False) + "\n",
                     encoding="utf-8")
        paths[c] = p
    p = out / "restitution_table.csv"
    restitution_table(material, M, R, grid, nu).to_csv(p, index=False, float_format="%.10g")
    paths["table"] = p
    return paths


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
                     data: dict | None = None) -> xr.Dataset:
    """:func:`compare_laws` for the paper's materials with their balls and speeds
    (:func:`paper_case`: a 2.54 cm steel ball on BR, NR at 0.03-1.7 m/s; the PMMA and PS
    spheres at 35-200 m/s; laws calibrated at the geometric middle of each range), gathered
    over a ``material`` dimension; the speeds of a material are ``speed(material, point)``.

    ``nu``: Poisson ratio by material name (default :data:`DEFAULT_NU` for all);
    ``data``: the contents of data/materials.yaml (default: the shipped file).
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
        c = paper_case(n, n_speeds=int(n_speeds), nu=nus[n])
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
    out["speed"].attrs = {"long_name": "impact speed U0 (NaN: beyond this material's grid)",
                          "units": "m/s"}
    out["material"].attrs = {"long_name": "the paper's material (data/materials.yaml)",
                             "units": "1"}
    out["point"].attrs = {"long_name": "index of the speed on the material's grid",
                          "units": "1"}
    out["material_source"].attrs = {"long_name": "where the material's moduli come from",
                                    "units": "1"}
    out["calibration"].attrs = {"long_name": "each law's calibrated parameters (JSON, SI)",
                                "units": "1"}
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
