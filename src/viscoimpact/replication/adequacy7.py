"""Where is approximation (7) adequate?  The error of (7) against the full hereditary model,
and the ladder's bound on it (:func:`viscoimpact.restitution`), over

* ball diameter and speed for butyl rubber (the Eq. 10 law of the paper, steel balls), and
* the breadth of the spectrum: a one-mode solid (G_1 = G_inf) and Eq. (10) laws with
  q = 0.2 ... 0.8, against t_i/lambda (lambda: the mode's time, T for the laws),

with the 1 % and 10 % levels the chart marks.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import __version__
from ..cf import cf_var
from ..hereditary import Prony
from ..hereditary_fast import solve_hereditary_fast
from ..io import progress
from ..ladder import (
    A7,
    FULL_RTOL,
    INDICATOR_ACCURACY,
    P7,
    SAFETY,
    Eq10Law,
    approx7_bound,
    approx7_indicator,
    approx7_moduli,
    impact_approx7,
    prony_of,
)
from ..paper import PAPER
from ..scales import scales, sphere_mass
from .approx7 import br_material

#: tolerance levels of the chart
LEVELS = (0.01, 0.1)


def _scene(material, M: float, R: float, U0: float, nu: float) -> tuple[float, float, float]:
    """(error of (7), the ladder's bound on it, full t_i) for one impact."""
    a7 = impact_approx7(*approx7_moduli(material), M, R, U0, nu)
    prony = prony_of(material, a7["t_i"])
    ind = approx7_indicator(prony, a7["t_i"], a7["G_i"])
    h = solve_hereditary_fast(prony, M, R, U0, nu, rtol=FULL_RTOL)
    err = max(abs(a7["K"] / h.K - 1), abs(a7["t_i"] / h.t_i - 1))
    return err, approx7_bound(ind), float(h.t_i)


def adequacy_dataset(n_d: int = 9, n_u: int = 9, n_r: int = 17,
                     qs=(0.2, 0.4, 0.6, 0.8), nu: float = 0.5, rho_steel: float = 7.8e3,
                     materials: dict | None = None, log=None) -> xr.Dataset:
    """The error of (7) and its bound over (diameter 0.3-10 cm, speed 0.01-10 m/s) for BR,
    and over t_i/lambda for a one-mode solid and Eq. (10) laws with ``qs``
    (a 2.54 cm steel ball at 0.3 m/s on G_inf = C = 4e5 Pa, lambda or T = 1e-3..1e3 t0).
    BR: T, q, C of data/materials.yaml (``materials``), Newtonian part C T kept."""
    br = br_material(materials)
    BR_LAW = Eq10Law(T=br["T"], q=br["q"], C=br["C"])
    d = np.geomspace(0.003, 0.1, n_d)
    u = np.geomspace(0.01, 10.0, n_u)
    err_br, bnd_br = np.empty((n_d, n_u)), np.empty((n_d, n_u))
    pairs = [(i, j) for i in range(n_d) for j in range(n_u)]
    for i, j in pairs if log is None else progress(pairs, log, desc="BR scenes"):
        M = float(sphere_mass(d[i] / 2, rho_steel))
        err_br[i, j], bnd_br[i, j], _ = _scene(BR_LAW, M, d[i] / 2, float(u[j]), nu)
    M, R, U0, ginf = 0.0343, 0.0127, 0.3, 4.0e5
    t0 = float(scales(ginf, R, U0, nu, M=M).t0)
    r = np.geomspace(1e-3, 1e3, n_r)
    kinds = ["one mode", *[f"q = {q:g}" for q in qs]]
    shape = (len(kinds), n_r)
    err_b, bnd_b, t_lam = np.empty(shape), np.empty(shape), np.empty(shape)
    pairs = [(k, j) for k in range(len(kinds)) for j in range(n_r)]
    for k, j in pairs if log is None else progress(pairs, log, desc="breadth scenes"):
        lam = r[j] * t0
        mat = Prony(ginf, [ginf], [lam]) if k == 0 else Eq10Law(T=lam, q=qs[k - 1], C=ginf)
        err_b[k, j], bnd_b[k, j], ti = _scene(mat, M, R, U0, nu)
        t_lam[k, j] = ti / lam
    v = {
        "err_br": (("diameter", "speed"), err_br, "error of (7) for BR: max(|K_7/K_full - 1|, "
                   "|t_7/t_full - 1|)"),
        "bound_br": (("diameter", "speed"), bnd_br, "the ladder's bound on it (SAFETY A7 I^P7)"),
        "err_breadth": (("spectrum", "lam"), err_b, "error of (7), as err_br"),
        "bound_breadth": (("spectrum", "lam"), bnd_b, "the ladder's bound on it"),
        "t_over_lambda": (("spectrum", "lam"), t_lam, "t_i (full model) / lambda (T for the "
                          "Eq. 10 laws)"),
    }
    ds = xr.Dataset(
        {k: (dims, val, {"long_name": ln, "units": "1"}) for k, (dims, val, ln) in v.items()},
        coords={
            "diameter": cf_var("diameter", d, "steel ball diameter", "m"),
            "speed": cf_var("speed", u, "impact speed U0", "m/s"),
            "spectrum": cf_var("spectrum", np.array(kinds), "spectrum: one mode G_inf + G_inf "
                               "exp(-t/lambda), or Eq. (10) law with this q", ""),
            "lam": cf_var("lam", r, "lambda (or T) / t0 (t0 of Eqs. 8-9 with G_inf)", "1"),
            "level": cf_var("level", np.array(LEVELS), "tolerance levels of the chart", "1"),
        },
        attrs={
            "title": "Where approximation (7) is adequate: its error against the full "
                     "hereditary model, and the ladder's bound",
            "paper": PAPER,
            "equations": "Eqs. (1)-(6) (full) against Eq. (7) with Eqs. (8)-(9); BR: Eq. (10) "
                         f"law T = {BR_LAW.T:g} s, q = {BR_LAW.q:g}, C = {BR_LAW.C:.6g} Pa, "
                         "Newtonian part C T kept",
            "solver": f"viscoimpact.solve_hereditary_fast, rtol {FULL_RTOL:g}",
            "indicator": f"I = sum_k G_k w(lambda_k/t_i)/G_i (viscoimpact.ladder); bound = "
                         f"{SAFETY:g} x {A7:g} I^{P7:g}",
            "indicator_accuracy": INDICATOR_ACCURACY,
            "scenes": f"BR: steel balls (density {rho_steel:g} kg/m^3); breadth: 2.54 cm "
                      f"steel ball at 0.3 m/s, G_inf = C = 4e5 Pa; nu = {nu:g}",
            "package_version": __version__,
        },
    )
    return ds
