"""Constants, input checks, the paper's materials and cases, and the paper's model for the
contact-law comparison (:mod:`viscoimpact.replication.contact_laws`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ... import checks
from ... import materials as mt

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
#: Steel density of the balls of Southern & Thomas: the default of :func:`paper_case`; the
#: workflow passes config ``materials.density_steel``.
RHO_STEEL = 7.8e3


_RTOL = 1e-10
#: 1 - x0 e below which a Hunt-Crossley contact counts as stuck (hc_contact_time -> inf)
_STICK = 1e-12


# --------------------------------------------------------------------------------------------
# input checks
# --------------------------------------------------------------------------------------------

def _positive(name: str, x) -> float:
    return checks.real_scalar(name, x, 0.0, low_open=True)


def _restitution(name: str, e) -> float:
    return checks.real_scalar(name, e, 0.0, 1.0, low_open=True, high_open=True)


def _poisson(nu) -> float:
    return checks.real_scalar("nu", nu, 0.0, 0.5)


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

    from ...spectrum import effective_viscosity, relaxation_modulus
    from ..fig4 import br_parameters, nr_dense_modulus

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
               nu: float = DEFAULT_NU, rho_steel: float = RHO_STEEL) -> dict:
    """Realistic impacts of the paper's experiments: ``material``, ``M`` (kg), ``R`` (m),
    ``speeds`` (m/s, log-spaced over the experiments' range) and ``U_ref`` (their geometric
    middle).

    BR, NR: a steel ball (``diameter`` default 2.54 cm, the middle of Fig. 4's 0.64-5.08 cm;
    density ``rho_steel``, kg/m^3, config ``materials.density_steel``) on the rubber at
    0.03-1.7 m/s (Southern & Thomas); PMMA, PS: spheres of the polymer, 9.8 and 9.85 mm, at
    35-200 m/s (Okuda & Choi).
    """
    rho_steel = _positive("rho_steel", rho_steel)
    d = mt.load_materials()
    mat = paper_material(name, nu, d)
    if name in ("BR", "NR"):
        st = "experiments.southern_thomas_1972"
        D = 0.0254 if diameter is None else _positive("diameter", diameter)
        lo, hi = mt.quantity(d, f"{st}.speed_range")
        R = D / 2
        M = 4.0 / 3.0 * np.pi * rho_steel * R**3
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


def _sphere_case(material, nu, M, R, U_ref) -> tuple[ImpactMaterial, float, float, float, float]:
    """The material, Poisson ratio, ball mass M (kg), radius R (m) and reference speed U_ref
    (m/s) of one sphere on the wall, checked."""
    nu = _poisson(nu)
    return (_as_material(material, nu), nu, _positive("M", M), _positive("R", R),
            _positive("U_ref", U_ref))


# --------------------------------------------------------------------------------------------
# the paper's model
# --------------------------------------------------------------------------------------------

def model_impact(material: ImpactMaterial, M: float, R: float, speeds, nu: float) -> dict:
    """The paper's model, Eqs. (8)-(9), at each speed (SI): ``e = sqrt(K)``, ``t_i``, ``K``,
    ``beta``, ``s`` and the ``G_i``, ``eta_i`` used.  Constant moduli: one call of
    :func:`viscoimpact.scales.impact`; BR: approximation (7) solved self-consistently in t_i
    (:func:`viscoimpact.replication.approx7.impact_approx7`)."""
    from ...scales import impact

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
        from ..approx7 import impact_approx7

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
