"""The laws calibrated as users calibrate them (:mod:`viscoimpact.replication.contact_laws`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from .core import CHI, LAWS
from .laws import (
    chi_exact,
    damping_ratio,
    hc_contact_time,
    hc_restitution,
    hertz_const_e_restitution,
    hertz_tsuji_law,
    integrate_law,
    linear_response,
)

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
        from ...kelvin_voigt import solve_kelvin_voigt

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

