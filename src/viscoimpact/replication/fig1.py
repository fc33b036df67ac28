"""Fig. 1: the contact radius a(t) through both stages and the map t_1(t) of the unloading.

In stage 2 the contact radius shrinks, and the hereditary solution (Eqs. 3, 5) refers each
instant t > t_m to the earlier instant t_1(t) < t_m with the same radius, a(t_1(t)) = a(t)
(paper, Fig. 1).  With approximation (7) the radius is x = sqrt(y) in stage 1 and
x = sqrt(y_e) in stage 2 (Eq. 9); a viscoelastic sphere has an asymmetric a(t).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import __version__
from ..cf import cf_var as _v
from ..model import DEFAULT_RTOL, SOLVER, trajectory
from ..paper import PAPER


def contact_radius_dataset(s_values, n_t: int = 401, rtol: float = DEFAULT_RTOL) -> xr.Dataset:
    """x = a/a0, y = h/h0 and u against t/t_i for each s = g2/g1^{3/5} (at g1 = 1), and t_1(t).

    The trajectory is sampled at Gauss nodes of every Taylor step and interpolated linearly
    onto ``n_t`` equal fractions of the impact duration, x through x^2 (a plotting grid; the
    scalars tau_m, tau_i, y_m, K are the solver's own).
    """
    s_values = np.atleast_1d(np.asarray(s_values, dtype=float))
    if s_values.size == 0 or np.any(~np.isfinite(s_values) | (s_values < 0)):
        raise ValueError(f"s_values must be finite, >= 0 and not empty; got {s_values}")
    if n_t < 3:
        raise ValueError(f"n_t must be >= 3; got {n_t}")
    frac = np.linspace(0.0, 1.0, n_t)
    shape = (s_values.size, n_t)
    x, y, u, t1 = (np.full(shape, np.nan) for _ in range(4))
    scal = {k: np.empty(s_values.size) for k in ("tau_m", "tau_i", "y_m", "K")}
    for i, s in enumerate(s_values):
        tr = trajectory(1.0, float(s), nodes=32, rtol=rtol)
        for k in scal:
            scal[k][i] = tr[k]
        tau = np.concatenate([[0.0], tr["tau"], [tr["tau_i"]]])
        xs = np.concatenate([[0.0], tr["x"], [0.0]])
        ys = np.concatenate([[0.0], tr["y"], [tr["y"][-1]]])
        us = np.concatenate([[1.0], tr["u"], [np.sqrt(tr["K"])]])
        t = frac * tr["tau_i"]
        # x^2 (y or y_e) is linear in tau at both ends, where x itself has a square root
        x[i] = np.sqrt(np.interp(t, tau, xs * xs))
        y[i], u[i] = (np.interp(t, tau, v) for v in (ys, us))
        u[i] = np.where(t <= tr["tau_m"], u[i], -u[i])  # signed: toward the barrier positive
        s1 = tr["stage"] == 1
        # stage-1 radius is increasing: invert it for the instant with the same radius
        unloading = t > tr["tau_m"]
        t1[i, unloading] = np.interp(
            x[i, unloading], np.concatenate([[0.0], tr["x"][s1]]),
            np.concatenate([[0.0], tr["tau"][s1]]),
        ) / tr["tau_i"]
    dims = ("s", "t_frac")
    return xr.Dataset(
        {
            "x": _v(dims, x, "contact radius a/a0", "1"),
            "y": _v(dims, y, "displacement of the centre of mass h/h0", "1"),
            "u": _v(dims, u, "speed U/U0, positive toward the barrier", "1"),
            "t1_frac": _v(dims, t1, "t_1(t)/t_i: earlier instant with the same contact radius",
                          "1", comment="defined for t > t_m (stage 2) only"),
            "tau_m": _v("s", scal["tau_m"], "end of stage 1 tau_m(1, s)", "1"),
            "tau_i": _v("s", scal["tau_i"], "impact duration tau_i(1, s)", "1"),
            "y_m": _v("s", scal["y_m"], "maximal displacement y_m(1, s)", "1"),
            "K": _v("s", scal["K"], "restitution coefficient", "1"),
        },
        coords={
            "s": _v("s", s_values, "similarity parameter g2/g1^(3/5)", "1"),
            "t_frac": _v("t_frac", frac, "time over impact duration t/t_i", "1"),
        },
        attrs={
            "title": "Contact radius through the impact, Fig. 1",
            "paper": PAPER,
            "equations": "Eqs. (8)-(9); a(t) = a(t_1(t)) for t > t_m (Fig. 1)",
            "solver": SOLVER,
            "solver_rtol": float(rtol),
            "tolerance": f"local relative tolerance {rtol:g}; curves interpolated linearly "
                         "between Gauss nodes of the Taylor steps",
            "package_version": __version__,
        },
    )
