"""The loss-tangent rule: restitution from tan delta at the impact's frequency (Willert 2020).

Willert (Front. Mech. Eng. 6:3, 2020) argues that in a low-speed viscoelastic impact the
restitution depends mainly on the loss tangent tan delta = G''/G' at the impact's time scale.
In the paper's terms: approximation (7) replaces G(t) by ``G_i + eta_i delta(t)`` with moduli
read off the relaxation *spectrum* at lambda = t_i.  The rule reads them off the *dynamic*
moduli at the impact's angular frequency instead::

    omega_i = C_OMEGA / t_i,   G_i = G'(omega_i),   eta_i = G''(omega_i)/omega_i,

so that beta = eta_i/(G_i t_i) = tan delta(omega_i)/C_OMEGA and K = K(beta) from the universal
curve of Fig. 2; t_i is self-consistent as in (7).  For a Kelvin-Voigt solid (G' = G_i,
G'' = eta_i omega) the rule *is* Eqs. (8)-(9) whatever C_OMEGA; for small beta Eq. (11),
``K = 1 - c11 beta``, becomes Willert's ``K = 1 - (c11/C_OMEGA) tan delta(omega_i)``.  The
half-sine force pulse of a Hertz impact of duration t_i has its fundamental at omega = pi/t_i:
C_OMEGA = pi is the a-priori choice; the value used is calibrated on one-mode solids against the
full model (:func:`viscoimpact.ladder.loss_tangent_calibration_set`).

Unlike (7), which makes each mode either a spring or a dashpot, the rule keeps the first-order
loss of modes slower than the impact (G'' ~ G_k/(omega lambda_k)) and the stiffening of faster
ones (G' ~ G_k (omega lambda_k)^2).
"""

from __future__ import annotations

import numpy as np

from .hereditary import Prony

#: omega_i t_i: the impact's angular frequency times its duration.  A half-sine pulse: pi;
#: calibrated: the minimax of the rule's error over the 65 one-mode solids of
#: viscoimpact.ladder.loss_tangent_calibration_set (grid step 0.025 in 3.3-3.5): 0.254 at
#: 3.425, against 0.312 at pi (the largest errors, at lambda ~ t_i, fall as c grows to 3.425,
#: then those of slow modes rise)
C_OMEGA = 3.425


def dynamic_moduli(prony: Prony, omega) -> tuple[np.ndarray, np.ndarray]:
    """Storage and loss moduli of a Prony series at angular frequency ``omega`` (rad/s).

    G'(omega) = g_inf + sum_k G_k (omega lam_k)^2/(1 + (omega lam_k)^2),
    G''(omega) = sum_k G_k omega lam_k/(1 + (omega lam_k)^2) (Pa)."""
    w = np.asarray(omega, dtype=float)[..., None] * prony.lam
    d = 1.0 + w * w
    return (prony.g_inf + np.sum(prony.G * w * w / d, axis=-1),
            np.sum(prony.G * w / d, axis=-1))


def tan_delta(prony: Prony, omega) -> np.ndarray:
    """Loss tangent G''/G' of a Prony series at ``omega`` (rad/s)."""
    gp, gpp = dynamic_moduli(prony, omega)
    return gpp / gp


def loss_tangent_moduli(prony: Prony, c_omega: float = C_OMEGA):
    """(G_i(t), eta_i(t)) of the loss-tangent rule: G'(c/t) and G''(c/t) t/c (Pa, Pa s), as
    callables of the impact duration t (s), the form viscoimpact.ladder.impact_approx7 takes."""

    def G_i(t):
        return float(dynamic_moduli(prony, c_omega / t)[0])

    def eta_i(t):
        return float(dynamic_moduli(prony, c_omega / t)[1]) * t / c_omega

    return G_i, eta_i
