"""Where each code's parameter names and formulas were read
(:mod:`viscoimpact.replication.contact_laws`)."""

#: Codes :func:`export_parameters` writes for.
CODES = ("lammps", "liggghts", "yade", "mercurydpm", "chrono", "drake", "simbody", "musen")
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
        "lammps/lammps doc/src/pair_granular.rst (damping tsuji: eta_n = alpha(e) sqrt(m_eff "
        "k_n), alpha = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5 + "
        "4.8218 e^6; viscoelastic: eta_n = eta_n0 a m_eff; mass_velocity: eta_n0 m_eff)",
        "measured in LAMMPS 29 Sep 2021 (Debian) and 22 Jul 2025 (PyPI): 2021 has no damping "
        "coeff_restitution and takes E_eff = E in fix wall/gran hertz/material",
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
        "Yade 2023.02a (Debian libyade) libpkg_dem.so docstring of "
        "Ip2_FrictMat_FrictMat_MindlinPhys: en is turned into betan by Thornton, Cummins & "
        "Cleary (2013) Eq. (B6); c_n = 2 betan sqrt(m_bar k_n), k_n = 3/2 k_no uN^(1/2); the "
        "B6-B7 coefficients h1..h10 as in yade4deepin pkg/dem/HertzMindlin.cpp, checked "
        "against MindlinPhys.betan of the installed Yade",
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
        "Simbody 3.7 (Debian libsimbody-dev) simbody/internal/HuntCrossleyForce.h: stiffness "
        "is the plane-strain modulus E1 = Y1/(1-p1^2) (pressure); E = (s1 E1^(2/3))^(3/2), "
        "k = (4/3) sqrt(R) E, f = k x^(3/2) (1 + 3/2 c xdot)",
    ],
    "musen": [
        "msolids/musen Models/ParticleWall/PWHertzMindlin/ModelPWHertzMindlin.cpp (K_n = 2 "
        "E_eq sqrt(R d); F_n = (2/3) d K_n + 2 sqrt(5/6) alpha v sqrt(K_n m); no clipping)",
        "msolids/musen Modules/SimplifiedScene/SimplifiedScene.cpp (alpha = ln e/sqrt(pi^2 + "
        "ln^2 e); E_eq = 1/((1-nu1^2)/E1 + (1-nu2^2)/E2))",
    ],
}
