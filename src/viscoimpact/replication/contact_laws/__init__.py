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
    ``HuntCrossleyForce`` is this law with ``stiffness = E*`` (Pa, the plane-strain modulus;
    simbody/internal/HuntCrossleyForce.h) and ``dissipation = chi / (1.5 v0)``.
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

The package: :mod:`.core` (constants, checks, the paper's materials and model),
:mod:`.laws` (force laws, integrator, closed forms), :mod:`.calibration` (the laws calibrated
as users calibrate them), :mod:`.comparison` (the laws beside the model, the adequacy table,
the paper's materials side by side), :mod:`.export`, :mod:`.target` and :mod:`.codes` (the
parameters for each code: one exporter per code in :data:`~.codes.EXPORTERS`),
:mod:`.sources` (where each code's names and formulas were read).
"""

from .calibration import Calibration
from .codes import EXPORTERS
from .comparison import adequacy_table, case_dataset, compare_laws, paper_adequacy, paper_comparison
from .core import (
                   CHI,
                   CHI_SOURCES,
                   DEFAULT_NU,
                   LAWS,
                   MATERIALS,
                   RHO_STEEL,
                   ImpactMaterial,
                   hertz_stiffness,
                   model_impact,
                   paper_case,
                   paper_material,
)
from .export import export_parameters, restitution_table, write_exports
from .laws import (
                   ForceLaw,
                   chi_exact,
                   damping_ratio,
                   hc_contact_time,
                   hc_restitution,
                   hertz_const_e_restitution,
                   hertz_hc_law,
                   hertz_tsuji_law,
                   integrate_law,
                   kelvin_voigt_law,
                   linear_hc_law,
                   linear_law,
                   linear_response,
)
from .sources import CODE_SOURCES, CODES
from .target import Target, export_target

__all__ = [
    "CHI", "CHI_SOURCES", "CODES", "CODE_SOURCES", "DEFAULT_NU", "EXPORTERS", "LAWS",
    "MATERIALS", "RHO_STEEL", "Calibration", "ForceLaw", "ImpactMaterial", "Target",
    "adequacy_table", "case_dataset", "chi_exact", "compare_laws", "damping_ratio",
    "export_parameters", "export_target", "hc_contact_time", "hc_restitution",
    "hertz_const_e_restitution", "hertz_hc_law", "hertz_stiffness", "hertz_tsuji_law",
    "integrate_law", "kelvin_voigt_law", "linear_hc_law", "linear_law", "linear_response",
    "model_impact", "paper_adequacy", "paper_case", "paper_comparison", "paper_material",
    "restitution_table", "write_exports",
]
