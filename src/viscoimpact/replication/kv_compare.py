"""The paper's two-stage impact (Eqs. 8-9) against the Kelvin-Voigt Hertz impact of DEM codes.

Both models share the loading stage (Eq. 8); they differ in the unloading.  The paper (after
Ting) keeps only the elastic force in stage 2 and lets the displacement lag the contact radius,
Eq. (9); the Kelvin-Voigt model (:mod:`viscoimpact.kelvin_voigt`) keeps the viscous force,
ending either when the force vanishes (no attraction) or at y = 0 (attraction).  Compared

* at equal s = g2/g1^{3/5}: the same particle, material (G_i, eta_i) and speed;
* at equal beta = g2/(g1 tau): the universal-curve view, each model with its own duration.

Large-s limits (derived from the overdamped creep back, u = -(2/3)(g1/g2) y, and Eq. 12):
K_KV,force / K_paper -> 4/9, both ~ s^{-10/3}; K_KV,contact falls like s^{-10}.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from scipy.optimize import brentq

from .. import __version__
from ..kelvin_voigt import S_MAX_KV, eps_pade, solve_kelvin_voigt
from ..model import DEFAULT_RTOL, SOLVER, solve_impact
from ..paper import PAPER
from ..universal import INTERP_RTOL, k_of_beta

MODELS = ("kv_force", "kv_contact")
#: limit of K_KV,force / K_paper as s -> infinity
LARGE_S_RATIO = 4.0 / 9.0
KV_SOLVER = (
    "viscoimpact.solve_kelvin_voigt: model.py's Taylor series (order 24) in p = sqrt(y), "
    "dtau = 2 p dsigma, continued after u = 0 to the end event (force per unit p, carried as "
    "its own component, = 0; or p = 0), a root of the step polynomial"
)


def _kv(s, end: str, rtol: float):
    """Kelvin-Voigt at g1 = 1; NaN beyond the end's accepted range of s."""
    s = np.asarray(s, dtype=float)
    ok = s <= S_MAX_KV[end]
    K = np.full(s.shape, np.nan)
    tau = np.full(s.shape, np.nan)
    y_end = np.full(s.shape, np.nan)
    if np.any(ok):
        r = solve_kelvin_voigt(1.0, s[ok], end=end, rtol=rtol)
        K[ok], tau[ok], y_end[ok] = r.K, r.tau_c, r.y_end
    return K, tau, y_end


def comparison_dataset(s_min: float, s_max: float, n_s: int,
                       rtol: float = DEFAULT_RTOL) -> xr.Dataset:
    """K, duration and beta of the three models on a log-uniform grid of s (g1 = 1), plus
    each model's relative difference from the paper at equal s and at equal beta (the paper's
    K(beta) from the certified interpolant :func:`viscoimpact.universal.k_of_beta`), and the
    Muller-Poschel Pade [3/6] approximant of the no-attraction Kelvin-Voigt curve."""
    if not (0 < s_min < s_max) or int(n_s) < 2:
        raise ValueError(f"need 0 < s_min < s_max and n_s >= 2; got {s_min}, {s_max}, {n_s}")
    s = np.logspace(np.log10(s_min), np.log10(s_max), int(n_s))
    p = solve_impact(1.0, s, rtol=rtol)
    data = {
        "K_paper": (p.K, "K of the paper's two-stage model, Eqs. (8)-(9)"),
        "tau_paper": (p.tau_i, "impact duration tau_i of Eqs. (8)-(9), g1 = 1"),
        "beta_paper": (p.beta, "beta = g2/(g1 tau_i), Eqs. (8)-(9)"),
    }
    for name, end in (("kv_force", "force"), ("kv_contact", "contact")):
        K, tau, y_end = _kv(s, end, rtol)
        beta = s / tau
        label = "no attraction, ends at zero force" if end == "force" else "ends at y = 0"
        data[f"K_{name}"] = (K, f"K of the Kelvin-Voigt Hertz model ({label})")
        data[f"tau_{name}"] = (tau, f"contact duration tau_c, Kelvin-Voigt ({label}), g1 = 1")
        data[f"beta_{name}"] = (beta, f"beta = g2/(g1 tau_c), Kelvin-Voigt ({label})")
        data[f"yend_{name}"] = (y_end, f"displacement y when contact ends, Kelvin-Voigt "
                                       f"({label}), g1 = 1")
        data[f"dK_s_{name}"] = (K / p.K - 1, f"K_{name}/K_paper - 1 at equal s")
        fin = np.isfinite(beta)
        kp_at_beta = np.full(s.shape, np.nan)
        if np.any(fin):
            kp_at_beta[fin] = k_of_beta(beta[fin])
        data[f"dK_beta_{name}"] = (K / kp_at_beta - 1,
                                   f"K_{name}/K_paper(beta_{name}) - 1 at equal beta")
    data["K_pade36"] = (eps_pade(np.sqrt(1.5 * s), "3/6") ** 2,
                        "K = eps^2 of the Muller-Poschel (2011) Pade [3/6] in v* = sqrt(3s/2)")
    ds = xr.Dataset(
        {k: ("s", np.asarray(v, dtype=float), {"long_name": ln, "units": "1"})
         for k, (v, ln) in data.items()},
        coords={"s": ("s", s, {"long_name": "similarity parameter s = g2/g1^(3/5)",
                               "units": "1"})},
        attrs={
            "title": "Restitution coefficient: the paper's two-stage model vs Kelvin-Voigt Hertz",
            "paper": PAPER,
            "equations": "Eqs. (8)-(9) (paper); Eq. (8) throughout the contact (Kelvin-Voigt)",
            "solver": SOLVER,
            "kv_solver": KV_SOLVER,
            "solver_rtol": float(rtol),
            "tolerance": (
                f"local relative tolerance {rtol:g} per Taylor step; at 1e-15 the error in K "
                "and the durations is below 1e-14 against 30- and 20-digit references "
                "(tests/unit/test_accuracy.py, tests/unit/test_kelvin_voigt.py); K_paper at equal "
                "beta "
                f"from viscoimpact.universal.k_of_beta (relative error <= {INTERP_RTOL:g})"
            ),
            "kv_contact_range": f"s <= {S_MAX_KV['contact']:g} (NaN beyond: stiff creep, "
                                "K < 1e-25)",
            "large_s_limit": "K_kv_force/K_paper -> 4/9 (both ~ s^(-10/3))",
            "pade_source": "Muller & Poschel, Phys. Rev. E 84, 021302 (2011), as coded in Yade "
                           "pkg/dem/HertzMindlin.cpp",
            "normalisation": "g1 = 1; K depends on s only",
            "package_version": __version__,
        },
    )
    return ds


def _rel_diff(model: str, basis: str, rtol: float):
    end = "force" if model == "kv_force" else "contact"

    def f(log_s: float) -> float:
        s = float(np.exp(log_s))
        r = solve_kelvin_voigt(1.0, s, end=end, rtol=rtol)
        if basis == "s":
            kp = float(solve_impact(1.0, s, rtol=rtol).K)
        else:
            kp = float(k_of_beta(float(r.beta)))
        return abs(float(r.K) / kp - 1)

    return f


def difference_table(thresholds, rtol: float = DEFAULT_RTOL,
                     s_scan=(1e-4, 250.0), n_scan: int = 61) -> pd.DataFrame:
    """Where each Kelvin-Voigt variant first differs from the paper by more than each relative
    threshold in K, at equal s and at equal beta: s (and the paper's K and beta there) at the
    crossing, located to 1e-10 in log s by root-finding on the solvers after a scan of s."""
    rows = []
    scan = np.logspace(np.log10(s_scan[0]), np.log10(s_scan[1]), int(n_scan))
    for model in MODELS:
        for basis in ("s", "beta"):
            f = _rel_diff(model, basis, rtol)
            err = np.array([f(np.log(x)) for x in scan])
            for tol in thresholds:
                above = np.flatnonzero(err > tol)
                if above.size == 0:
                    s_star = np.nan
                elif above[0] == 0:
                    s_star = scan[0]
                else:
                    j = above[0]
                    lo, hi = np.log(scan[j - 1]), np.log(scan[j])
                    s_star = float(np.exp(brentq(lambda x, t=tol, g=f: g(x) - t, lo, hi,
                                                 xtol=1e-10)))
                if np.isfinite(s_star):
                    end = "force" if model == "kv_force" else "contact"
                    r = solve_kelvin_voigt(1.0, s_star, end=end, rtol=rtol)
                    pr = solve_impact(1.0, s_star, rtol=rtol)
                    k_kv, beta_kv = float(r.K), float(r.beta)
                    k_p = float(pr.K) if basis == "s" else float(k_of_beta(beta_kv))
                    beta_p = float(pr.beta) if basis == "s" else beta_kv
                else:
                    k_kv = beta_kv = k_p = beta_p = np.nan
                rows.append({"model": model, "basis": basis, "threshold": float(tol),
                             "s": s_star, "beta_model": beta_kv, "beta_paper": beta_p,
                             "K_model": k_kv, "K_paper": k_p})
    return pd.DataFrame(rows)
