"""From a material file to impacts (:func:`restitution_from_file`), and the shipped synthetic
master curve (the BR law of Eq. 10 as G', G'')."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ..hereditary import Prony
from ..ladder import Eq10Law, Restitution, restitution
from ..loss_tangent import C_OMEGA, dynamic_moduli
from ._common import PER_DECADE, MaterialData, MaterialFileWarning
from ._read import read_material


def material_tan_delta(material, omega, t_hint: float = 1e-3):
    """tan delta = G''/G' of a material at ``omega`` (rad/s): a Prony series in closed form, an
    Eq10Law through its Prony discretisation around ``t_hint`` (s)."""
    from ..ladder import prony_of

    p = material if isinstance(material, Prony) else prony_of(material, t_hint)
    gp, gpp = dynamic_moduli(p, omega)
    return gpp / gp


def restitution_from_file(path, R: float, U0, nu: float, *, M: float | None = None,
                          rho: float | None = None, format: str | None = None,
                          tol: float = 1e-2, modulus_unit: str = "Pa",
                          per_decade: int = PER_DECADE) -> list[dict]:
    """K, e, t_i, the energy lost and tan delta at the impact's frequency, per speed, for a
    rigid ball on the material of a file, through the ladder (:func:`viscoimpact.restitution`).

    Parameters
    ----------
    path : str or Path
        Material file (:func:`read_material`).
    R : float
        Ball radius, m.
    U0 : float or sequence of float
        Impact speed(s), m/s.
    nu : float
        Poisson ratio of the material, in [0, 0.5] (also converts tensile data to shear).
    M, rho : float
        Ball mass (kg) or density (kg/m^3): exactly one.
    format, modulus_unit, per_decade
        As :func:`read_material`.
    tol : float
        Relative error allowed in K and t_i (:data:`viscoimpact.ladder.TOL_RANGE`).

    Returns
    -------
    list of dict
        Per speed: ``speed_m_s``, ``e``, ``K``, ``t_i_s``, ``energy_lost_J``,
        ``tan_delta`` (at omega = C_OMEGA/t_i), ``omega_i_rad_s``, ``level`` (the rung that
        served), ``bound``, ``K_7``, ``t_7_s``; a :class:`MaterialFileWarning` for each impact
        whose time scale lies outside the data.
    """
    if (M is None) == (rho is None):
        raise ValueError("give exactly one of M (ball mass, kg) and rho (ball density, kg/m^3)")
    mat = read_material(path, format, nu=nu, modulus_unit=modulus_unit, per_decade=per_decade)
    if M is None:
        from ..scales import sphere_mass

        M = float(sphere_mass(R, rho))
    return impacts_of(mat, M, R, U0, nu, tol)


def impacts_of(mat: MaterialData, M: float, R: float, U0, nu: float,
               tol: float = 1e-2) -> list[dict]:
    """:func:`restitution_from_file` on a material already read."""
    rows = []
    for u in np.atleast_1d(np.asarray(U0, dtype=float)).tolist():
        r: Restitution = restitution(mat.law, M, R, u, nu, tol=tol)
        w = C_OMEGA / r.t_i
        rows.append({"speed_m_s": u, "e": r.e, "K": r.K, "t_i_s": r.t_i,
                     "energy_lost_J": r.energy_lost,
                     "tan_delta": float(material_tan_delta(mat.law, w, r.t_i)),
                     "omega_i_rad_s": w, "level": r.level, "bound": r.bound,
                     "K_7": r.K_7, "t_7_s": r.t_7})
        msg = mat.time_scale_warning(r.t_i)
        if msg:
            warnings.warn(MaterialFileWarning(msg), stacklevel=2)
    return rows


# --- the shipped synthetic master curve ------------------------------------------------------

#: the shipped synthetic master curve (package data): the BR law of Eq. (10) without its
#: Newtonian part, as G'(omega), G''(omega)
SYNTHETIC_MASTER = "br_eq10_master_synthetic.csv"
#: the law behind it: the paper's BR (T, q, C = 0.87 G_e, G_e = 1.4e6/3 Pa), C T dropped
SYNTHETIC_LAW = Eq10Law(T=1.517e-3, q=0.362, C=0.87 * 1.4e6 / 3, dashpot=False)


def eq10_dynamic_moduli(law: Eq10Law, omega) -> tuple[np.ndarray, np.ndarray]:
    """G'(omega), G''(omega) (Pa) of an Eq. (10) law from its spectrum H by quadrature in
    ln lambda: G' = C + int H w^2/(1 + w^2) dln lambda, G'' = omega C T [dashpot] +
    int H w/(1 + w^2) dln lambda, w = omega lambda (independent of any Prony series)."""
    from scipy.integrate import quad

    from ..spectrum import spectrum

    out_p, out_pp = [], []
    for w in np.atleast_1d(np.asarray(omega, float)):
        x0 = -math.log(w)  # ln lambda at the Debye peak

        def h(x):
            return float(spectrum(math.exp(x), law.T, law.q, law.C))

        kw = {"limit": 500, "epsabs": 0.0, "epsrel": 1e-11}
        gp = sum(quad(lambda x, x0=x0: h(x) / (1 + math.exp(2 * (x0 - x))), a, b, **kw)[0]
                 for a, b in ((x0 - 60, x0), (x0, x0 + 60)))
        gpp = sum(quad(lambda x, x0=x0: h(x) / (2 * math.cosh(x - x0)), a, b, **kw)[0]
                  for a, b in ((x0 - 60, x0), (x0, x0 + 60)))
        out_p.append(law.C + gp)
        out_pp.append(gpp + (w * law.C * law.T if law.dashpot else 0.0))
    return np.array(out_p), np.array(out_pp)


def synthetic_master_text(law: Eq10Law = SYNTHETIC_LAW, f_min: float = 1e-2,
                          f_max: float = 1e7, per_decade: int = 10) -> str:
    """The shipped synthetic master curve: pyvisco's two-row header, f (Hz), G_stor and G_loss
    (Pa, 7 significant digits) of ``law`` (:func:`eq10_dynamic_moduli`), with ``#`` lines
    saying what it is."""
    n = int(round(math.log10(f_max / f_min) * per_decade)) + 1
    f = np.array([float(f"{x:.6g}") for x in np.logspace(math.log10(f_min),
                                                           math.log10(f_max), n)])
    gp, gpp = eq10_dynamic_moduli(law, 2 * math.pi * f)
    lines = [
        "# SYNTHETIC master curve (not a measurement): the BR law of Eq. (10) of the paper, "
        f"T = {law.T:g} s, q = {law.q:g}, C = {law.C:.7g} Pa, Newtonian part C T "
        f"{'kept' if law.dashpot else 'dropped'}",
        "# as shear G'(omega), G''(omega) by quadrature of its spectrum "
        "(viscoimpact.material_files.eq10_dynamic_moduli)",
        "f,G_stor,G_loss", "Hz,Pa,Pa"]
    lines += [f"{a:.6g},{b:.7g},{c:.7g}" for a, b, c in zip(f, gp, gpp, strict=True)]
    return "\n".join(lines) + "\n"


def regenerate_synthetic_master() -> Path:
    """Rewrite the shipped synthetic master curve (package data)."""
    from ..materials import shipped_data

    path = shipped_data(SYNTHETIC_MASTER)
    path.write_text(synthetic_master_text(), encoding="utf-8")
    return path
