"""What every code's exporter starts from: the sphere and the model at ``U_ref``
(:class:`Target`), and the small conversions the exporters share."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .core import (
    DEFAULT_NU,
    ImpactMaterial,
    _as_material,
    _poisson,
    _positive,
    _speeds,
    hertz_stiffness,
    model_impact,
)
from .laws import damping_ratio, hertz_tsuji_law, integrate_law, linear_response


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

    @property
    def common_t(self) -> str:
        return (f"t_c = {self.tsuji_free[1]:.6g} s against the model's t_i = {self.t_ref:.6g} s "
                "at U_ref")

    def hertz_e_variant(self, name: str, params: dict, snippet: str, no_tension: bool,
                        notes: list[str]) -> dict:
        """A variant of the Hertz constant-e law (Tsuji damping) with its realised e, t_c and
        the inputs that match e (clipped force) and t_c as well."""
        e_real, t_real = self.tsuji_clip if no_tension else self.tsuji_free
        d = {"name": name, "law": "hertz_const_e", "parameters": params, "input": snippet,
             "realised_at_U_ref": {"e": e_real, "t_c_s": t_real}, "notes": list(notes)}
        e_use = self.e_ref
        if no_tension:
            e_use = _tsuji_input_for(self.e_ref, True)
            d["parameters"]["e_for_exact_match"] = _p(
                e_use, "1", "restitution input that makes the clipped law realise e_ref "
                            f"= {self.e_ref:.6g} (the code clips the force at zero)")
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
    k = hertz_stiffness(G, R, nu)
    z = damping_ratio(e_ref)
    w0 = np.pi / (t_ref * np.sqrt(1.0 - z * z))
    return Target(mat, M, R, U_ref, nu, grid, e_ref, t_ref, G, float(mod["eta_i"][0]), E_star,
                  2.0 * G * (1.0 + nu), k, 4.0 / 3.0 * E_star, M * w0 * w0, 2.0 * z * w0 * M,
                  integrate_law(hertz_tsuji_law(M, k, e_ref), U_ref, False),
                  integrate_law(hertz_tsuji_law(M, k, e_ref), U_ref, True))
