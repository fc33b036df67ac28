"""What every code's exporter starts from: the sphere and the model at ``U_ref``
(:class:`Target`), and the small conversions the exporters share."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from .core import (
    DEFAULT_NU,
    ImpactMaterial,
    _speeds,
    _sphere_case,
    hertz_stiffness,
    model_impact,
)
from .laws import ForceLaw, damping_ratio, hertz_tsuji_law, integrate_law, linear_response


def _p(value: float, unit: str, meaning: str) -> dict:
    return {"value": float(value), "unit": unit, "meaning": meaning}


def force_law_json(law: ForceLaw, no_tension: bool) -> dict:
    """The normal force a code computes with a variant's inputs, for the sphere on the wall:
    ``F = sum c d^(i/4) v^j`` (N; ``terms`` = [c, i, j], SI), the force clipped at zero if
    ``no_tension``: the law :func:`~.laws.integrate_law` predicts the code's e, t_c with."""
    return {"mass_kg": float(law.M), "terms": [[float(c), int(i), int(j)] for c, i, j in
                                                 law.terms],
            "no_tension": bool(no_tension),
            "meaning": "F = sum c d^(i/4) v^j (N), d the overlap (m), v its rate (m/s)"}


def force_law_from_json(d: dict) -> tuple[ForceLaw, bool]:
    """(law, no_tension) of a variant's ``force_law`` (:func:`force_law_json`)."""
    return (ForceLaw(float(d["mass_kg"]), tuple((float(c), int(i), int(j))
                                                for c, i, j in d["terms"])),
            bool(d["no_tension"]))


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


#: LAMMPS ``damping tsuji``: eta_n = alpha(e) sqrt(m_eff k_n) with this polynomial in the
#: entered e (doc/src/pair_granular.rst; the same in the 29 Sep 2021 and 22 Jul 2025 releases)
LAMMPS_TSUJI = (1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218)
#: Yade 2023.02a ``Ip2_FrictMat_FrictMat_MindlinPhys(en=...)``: the damping ratio from Thornton,
#: Cummins & Cleary (Powder Technol. 233, 2013), Eqs. (B6)-(B7), fitting coefficients h1..h10
#: (pkg/dem/HertzMindlin.cpp; its docstring in libpkg_dem.so cites "(B6) from [Thornton2013]")
YADE_THORNTON_H = (-6.918798, -16.41105, 146.8049, -796.4559, 2928.711, -7206.864, 11494.29,
                   -11342.18, 6276.757, -1489.915)


def tsuji_alpha(e: float) -> float:
    """sqrt(5) |ln e| / sqrt(ln^2 e + pi^2): the exact coefficient of the constant-e Hertz law
    ``F = k d^{3/2} + alpha sqrt(M k) d^{1/4} v`` (free force; module docstring)."""
    lb = np.log(e)
    return float(np.sqrt(5.0) * abs(lb) / np.sqrt(lb * lb + np.pi**2))


def lammps_tsuji_input(alpha: float) -> float:
    """The e to enter with LAMMPS ``damping tsuji`` so that its polynomial gives ``alpha``
    (the polynomial falls from 1.2728 at e = 0 to 3e-4 at e = 1); NaN outside that range."""
    def g(x):
        return sum(c * x**i for i, c in enumerate(LAMMPS_TSUJI)) - alpha

    if not (g(1.0) < 0.0 < g(0.0)):
        return float("nan")
    return float(brentq(g, 0.0, 1.0, xtol=1e-15, rtol=1e-15))


def yade_thornton_betan(en: float) -> float:
    """Yade 2023.02a's damping ratio for the restitution input ``en`` (Thornton 2013, B6-B7):
    ``betan = sqrt(1/(1 - (1 + en)^2 exp(a)) - 1)``, ``a = en (h1 + en (h2 + ... h10))``."""
    a = en * np.polyval(YADE_THORNTON_H[::-1], en)
    return float(np.sqrt(1.0 / (1.0 - (1.0 + en) ** 2 * np.exp(a)) - 1.0))


def yade_thornton_en(betan: float) -> float:
    """The ``en`` for which Yade 2023.02a computes the damping ratio ``betan`` (the inverse
    of :func:`yade_thornton_betan`, which falls monotonically on (0.01, 1)); NaN if none."""
    def g(x):
        return yade_thornton_betan(x) - betan

    lo, hi = 0.01, 1.0 - 1e-12
    if not (g(hi) < 0.0 < g(lo)):
        return float("nan")
    return float(brentq(g, lo, hi, xtol=1e-15, rtol=1e-15))


@dataclass
class Target:
    """What every code's exporter starts from: the sphere, the model at ``U_ref`` and the laws'
    stiffnesses derived from it (SI); built by :func:`export_target`."""

    material: ImpactMaterial
    M: float
    R: float
    U_ref: float
    nu: float
    grid: np.ndarray
    e_ref: float
    t_ref: float
    G: float
    eta: float
    E_star: float
    E: float
    k: float
    k_pressure: float
    k_lin: float
    c_lin: float
    tsuji_free: tuple[float, float]
    tsuji_clip: tuple[float, float]
    e_grid: np.ndarray
    #: results shared by the variants of one export (the Kelvin-Voigt fit)
    cache: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def rho(self) -> float:
        """Density of a sphere of mass M and radius R (kg/m^3), for codes that take one."""
        return self.M / (4.0 / 3.0 * np.pi * self.R**3)

    def tsuji(self, e_input: float, no_tension: bool) -> tuple[float, float]:
        """(e, t_c) at U_ref of the Hertz constant-e law entered with ``e_input``."""
        return integrate_law(hertz_tsuji_law(self.M, self.k, e_input), self.U_ref, no_tension)

    @property
    def common_t(self) -> str:
        return (f"t_c = {self.tsuji_free[1]:.6g} s against the model's t_i = {self.t_ref:.6g} s "
                "at U_ref")

    def hertz_e_variant(self, name: str, params: dict, snippet: str, no_tension: bool,
                        notes: list[str]) -> dict:
        """A variant of the Hertz constant-e law (Tsuji damping) with its realised e, t_c and
        the inputs that match e (clipped force) and t_c as well."""
        d = {"name": name, "law": "hertz_const_e", "parameters": params, "input": snippet,
             "realised_at_U_ref": None, "notes": list(notes)}
        e_use = self.e_ref
        if no_tension:
            e_use = _tsuji_input_for(self.e_ref, True)
            d["parameters"]["e_for_exact_match"] = _p(
                e_use, "1", "restitution input that makes the clipped law realise e_ref "
                            f"= {self.e_ref:.6g} (the code clips the force at zero)")
        # the snippets of clipping codes enter e_for_exact_match: they realise e_ref
        e_real, t_real = self.tsuji(e_use, True) if no_tension else self.tsuji_free
        d["realised_at_U_ref"] = {"e": e_real, "t_c_s": t_real}
        d["force_law"] = force_law_json(hertz_tsuji_law(self.M, self.k, e_use), no_tension)
        # e does not depend on the modulus, t_c ~ k^(-2/5): the modulus that also gives t_i
        t_use = integrate_law(hertz_tsuji_law(self.M, self.k, e_use), self.U_ref, no_tension)[1]
        key = next(iter(params))
        d["parameters"][f"{key}_for_t_c_match"] = _p(
            params[key]["value"] * (t_use / self.t_ref) ** 2.5, params[key]["unit"],
            f"{key} that gives t_c = t_i(U_ref) = {self.t_ref:.6g} s as well (with the e input "
            f"{e_use:.6g})")
        return d


def export_target(material, M: float, R: float, U_ref: float, *, nu: float = DEFAULT_NU,
                  speeds=None) -> Target:
    """The checked inputs of :func:`export_parameters` and the model at ``U_ref``."""
    mat, nu, M, R, U_ref = _sphere_case(material, nu, M, R, U_ref)
    grid = (np.geomspace(0.2 * U_ref, 5.0 * U_ref, 15) if speeds is None else _speeds(speeds))
    mod = model_impact(mat, M, R, np.array([U_ref]), nu)
    e_ref, t_ref = float(mod["e"][0]), float(mod["t_i"][0])
    G = float(mod["G_i"][0])
    E_star = 2.0 * G / (1.0 - nu)
    k = hertz_stiffness(G, R, nu)
    z = damping_ratio(e_ref)
    w0 = np.pi / (t_ref * np.sqrt(1.0 - z * z))
    return Target(mat, M, R, U_ref, nu, grid, e_ref, t_ref, G, float(mod["eta_i"][0]), E_star,
                  2.0 * G * (1.0 + nu), k, 4.0 / 3.0 * E_star, M * w0 * w0, 2.0 * z * w0 * M,
                  integrate_law(hertz_tsuji_law(M, k, e_ref), U_ref, False),
                  integrate_law(hertz_tsuji_law(M, k, e_ref), U_ref, True),
                  model_impact(mat, M, R, grid, nu)["e"])
