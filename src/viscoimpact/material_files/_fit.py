"""The Prony fit of a master or relaxation curve: non-negative least squares (scipy's nnls)
of the relative residuals on a log-spaced grid of relaxation times."""

from __future__ import annotations

import math

import numpy as np

from ..hereditary import Prony
from ..loss_tangent import dynamic_moduli
from ._common import MaterialFileError


def fit_prony(tau_grid: np.ndarray, *, omega=None, G_stor=None, G_loss=None, t=None,
              G_relax=None) -> tuple[Prony, dict]:
    """Non-negative least squares fit of a Prony series with relaxation times ``tau_grid`` (s)
    to a master curve (``omega`` rad/s, ``G_stor``, ``G_loss`` Pa) or a relaxation curve
    (``t`` s, ``G_relax`` Pa); residuals relative to each datum.  Returns the series (modes with
    zero weight dropped) and ``{"residual": rms, "max_residual", "modes", "grid"}``."""
    from scipy.optimize import nnls

    tau = np.asarray(tau_grid, float)
    if omega is not None:
        w = np.asarray(omega, float)[:, None] * tau
        A = np.vstack([np.hstack([np.ones((w.shape[0], 1)), w * w / (1 + w * w)]),
                       np.hstack([np.zeros((w.shape[0], 1)), w / (1 + w * w)])])
        b = np.concatenate([G_stor, G_loss])
    else:
        A = np.hstack([np.ones((len(t), 1)), np.exp(-np.asarray(t, float)[:, None] / tau)])
        b = np.asarray(G_relax, float)
    Aw = A / b[:, None]
    x, _ = nnls(Aw, np.ones_like(b), maxiter=50 * A.shape[1])
    keep = x[1:] > 0
    g_inf, G, lam = float(x[0]), x[1:][keep], tau[keep]
    merged = False
    if not g_inf > 0:
        if G.size < 2:
            raise MaterialFileError(
                "the Prony fit finds no equilibrium modulus (G_inf = 0: the material flows at "
                "the longest times of the data); the impact model needs a solid")
        # no plateau within the data: the slowest mode (elastic on any impact's time scale)
        # carries the equilibrium modulus
        g_inf, G, lam, merged = float(G[-1]), G[:-1], lam[:-1], True
    prony = Prony(g_inf, G, lam)
    if omega is not None:
        gp, gpp = dynamic_moduli(prony, omega)
        r1, r2 = gp / np.asarray(G_stor) - 1, gpp / np.asarray(G_loss) - 1
    else:
        r1, r2 = prony.modulus(t) / np.asarray(G_relax) - 1, np.zeros(0)
    r = np.concatenate([r1, r2])
    info = {"residual": float(np.sqrt(np.mean(r * r))), "max_residual": float(np.abs(r).max()),
            "residual_stor": float(np.sqrt(np.mean(r1 * r1))),
            "residual_loss": float(np.sqrt(np.mean(r2 * r2))) if r2.size else 0.0,
            "modes": int(G.size), "grid": int(tau.size), "slowest_as_equilibrium": merged}
    return prony, info


#: decades by which the grid of relaxation times extends beyond the data's on each side: the
#: modes just outside shape the curve at its ends (the synthetic BR master curve: rms relative
#: residual 5.5e-2 without, 1.2e-4 with 1 decade, 1.0e-7, its rounding, with 2)
EXTEND_MASTER, EXTEND_RELAXATION = 2, 1


def _tau_grid(t_lo: float, t_hi: float, per_decade: int, extend: int = 0) -> np.ndarray:
    lo, hi = math.log10(t_lo) - extend, math.log10(t_hi) + extend
    n = max(2, int(math.ceil((hi - lo) * per_decade)) + 1)
    return np.logspace(lo, hi, n)
