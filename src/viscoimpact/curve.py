"""The universal restitution curve K(beta) of Fig. 2 and the measured validity of its asymptotes.

K depends on (g1, g2) only through s = g2/g1^{3/5}, and beta = s/tau_i(1, s) increases
monotonically with s (beta ~ s/tau_i(1,0) for s -> 0, beta ~ s^{10/9} for s -> infinity), so
the curve is computed at g1 = 1 on a beta grid by inverting beta(s) with the solver.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from scipy.optimize import brentq

from . import __version__
from .asymptotics import k_large_beta, k_small_beta
from .model import DEFAULT_RTOL, ORDER, solve_impact
from .paper import PAPER, PAPER_BOUNDS, PAPER_CLAIMS  # noqa: F401 - PAPER re-exported

SOLVER = (
    f"viscoimpact.solve_impact: Taylor series of order {ORDER} in the contact radius "
    "p = sqrt(y) and time dtau = 2 p dsigma (polynomial right-hand sides), Jorba-Zou step "
    "control per component, events u = 0 and y_e = 0 as roots of the step polynomial"
)

_LS_TABLE = np.linspace(np.log(1e-9), np.log(1e9), 181)


def _log_beta(log_s: np.ndarray, rtol: float) -> np.ndarray:
    r = solve_impact(1.0, np.exp(log_s), rtol=rtol)
    return np.log(r.beta)


def s_of_beta(beta, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """s = g2/g1^{3/5} at which the solver gives ``beta``: Newton on log beta(log s).

    beta must lie in the range covered by s in [1e-9, 1e9] (about 3e-10 to 1e10).
    """
    b = np.asarray(beta, dtype=float)
    lb_table = _log_beta(_LS_TABLE, rtol)
    lb = np.log(b)
    if not np.all(np.isfinite(lb)) or np.any(lb < lb_table[0]) or np.any(lb > lb_table[-1]):
        raise ValueError(
            f"beta must lie in [{np.exp(lb_table[0]):.3g}, {np.exp(lb_table[-1]):.3g}]"
        )
    x = np.interp(lb, lb_table, _LS_TABLE)
    dx = 1e-5
    for _ in range(8):
        f = _log_beta(x, rtol) - lb
        d = (_log_beta(x + dx, rtol) - _log_beta(x - dx, rtol)) / (2 * dx)
        step = f / d
        x = x - step
        if np.all(np.abs(step) < 1e-15 * np.maximum(1.0, np.abs(x))):
            break
    return np.exp(x)


def k_of_beta_solver(beta, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """K(beta) by the solver at s = s_of_beta(beta) (the universal curve, Fig. 2)."""
    return solve_impact(1.0, s_of_beta(beta, rtol), rtol=rtol).K


def beta_of_k(k: float, rtol: float = DEFAULT_RTOL) -> float:
    """beta at which the universal curve has restitution coefficient ``k`` (0 < k < 1)."""
    if not 0 < k < 1:
        raise ValueError(f"k must lie in (0, 1); got {k}")
    def f(ls):
        return float(solve_impact(1.0, np.exp(ls), rtol=rtol).K) - k
    ls = brentq(f, np.log(1e-12), np.log(1e9), xtol=1e-14, rtol=1e-15)
    return float(solve_impact(1.0, np.exp(ls), rtol=rtol).beta)


def _var(data, long_name: str, units: str, **extra) -> tuple:
    attrs = {"long_name": long_name, "units": units, **extra}
    return ("beta", np.asarray(data, dtype=float), attrs)


def k_beta_dataset(beta_min: float, beta_max: float, n_beta: int,
                   rtol: float = DEFAULT_RTOL,
                   served_tolerance: float | None = None) -> xr.Dataset:
    """Fig. 2: K, s, tau_i, tau_m, y_m (g1 = 1) on a log-uniform beta grid, and Eqs. (11)-(12).

    With ``served_tolerance``, also K from the cheapest model meeting it at each beta
    (universal.k_to_tolerance: Eq. 11, Eq. 12, interpolant or solver), which one served and
    its error bound; the solver's K stays the reference the figure and the validity use.
    """
    if not (0 < beta_min < beta_max) or n_beta < 2:
        raise ValueError(
            f"need 0 < beta_min < beta_max and n_beta >= 2; got {beta_min}, {beta_max}, {n_beta}"
        )
    beta = np.logspace(np.log10(beta_min), np.log10(beta_max), int(n_beta))
    s = s_of_beta(beta, rtol)
    r = solve_impact(1.0, s, rtol=rtol)
    ds = xr.Dataset(
        {
            "K": _var(r.K, "restitution coefficient (kinetic energy ratio), Eqs. (8)-(9)", "1"),
            "s": _var(s, "similarity parameter g2/g1^(3/5)", "1"),
            "tau_i": _var(r.tau_i, "dimensionless impact duration tau_i(1, s)", "1"),
            "tau_m": _var(r.tau_m, "dimensionless time of maximal deformation tau_m(1, s)", "1"),
            "y_m": _var(r.y_m, "dimensionless maximal displacement y_m(1, s)", "1"),
            "K_small_beta": _var(
                k_small_beta(beta), "K of the small-beta asymptote, Eq. (11)", "1",
                comment="1 - (120 pi/11) tan(pi/10) beta; NaN where not positive",
            ),
            "K_large_beta": _var(
                k_large_beta(beta), "K of the large-beta asymptote, Eq. (12)", "1",
                comment="mu^2 y_m^2 at beta = 1/(mu tau_i); NaN where (12) is undefined",
            ),
        },
        coords={"beta": ("beta", beta, {"long_name": "beta = eta_i/(G_i t_i)", "units": "1"})},
        attrs={
            "title": "Universal restitution curve K(beta), Fig. 2",
            "paper": PAPER,
            "equations": "Eqs. (8)-(9) (solver); Eq. (11) (small beta); Eq. (12) (large beta)",
            "solver": SOLVER,
            "solver_rtol": float(rtol),
            "tolerance": (
                f"local relative tolerance {rtol:g} per Taylor step; at the default 1e-15 the "
                "error in K and tau_i is below 1e-14 against a 30-digit reference "
                "(tests/test_accuracy.py)"
            ),
            "normalisation": "g1 = 1; tau(g1, g2) = g1^(-2/5) tau(1, s), y likewise",
            "package_version": __version__,
        },
    )
    if served_tolerance is not None:
        from .universal import MODELS, k_to_tolerance

        out = k_to_tolerance(beta, served_tolerance)
        ds["K_served"] = _var(out["K"], "K from the cheapest model meeting served_tolerance",
                              "1", tolerance=float(served_tolerance))
        ds["served_by"] = ("beta", out["model"].astype(np.int8), {
            "long_name": "model that served K_served", "units": "1",
            "flag_values": np.arange(len(MODELS), dtype=np.int8),
            "flag_meanings": " ".join(MODELS)})
        ds["K_bound"] = _var(out["bound"], "relative error bound of K_served", "1")
    return ds


def _crossing(err, lo: float, hi: float, tol: float) -> float:
    """beta in [lo, hi] where the relative error crosses ``tol`` (bisection in log beta)."""
    return float(np.exp(brentq(lambda lb: err(np.exp(lb)) - tol, np.log(lo), np.log(hi),
                               xtol=1e-12, rtol=1e-12)))


def _rel_err(asym, rtol: float):
    def err(b):
        ka = float(asym(b))
        k = float(k_of_beta_solver(np.array([b]), rtol)[0])
        return abs(ka - k) / k if np.isfinite(ka) else np.inf

    return err


_SCAN = np.logspace(-8, 9, 69)


def validity_edges(tolerance: float, rtol: float = DEFAULT_RTOL) -> tuple[float, float]:
    """Edges of the beta ranges in which Eq. (11) and Eq. (12) are within ``tolerance`` in K.

    Returns ``(beta_small_max, beta_large_min)``: Eq. (11) is within tolerance on
    ``(0, beta_small_max]`` and Eq. (12) on ``[beta_large_min, inf)`` (the largest such intervals
    reaching the asymptotic ends).  A scan over beta in [1e-8, 1e9] brackets each edge, which is
    then located to 1e-12 by root-finding on the solver; ``inf`` where (12) misses the tolerance
    over the whole scan, ``0`` where (11) does.
    """
    if not 0 < tolerance < 1:
        raise ValueError(f"tolerance must lie in (0, 1); got {tolerance}")
    k = solve_impact(1.0, s_of_beta(_SCAN, rtol), rtol=rtol).K
    with np.errstate(invalid="ignore"):
        e_small = np.abs(k_small_beta(_SCAN) - k) / k
        e_large = np.abs(k_large_beta(_SCAN) - k) / k
    bad = np.flatnonzero(~(e_small <= tolerance))
    if bad[0] == 0:
        b_small = 0.0
    else:
        b_small = _crossing(_rel_err(k_small_beta, rtol), _SCAN[bad[0] - 1], _SCAN[bad[0]],
                            tolerance)
    bad = np.flatnonzero(~(e_large <= tolerance))
    if bad[-1] == _SCAN.size - 1:
        b_large = np.inf
    else:
        b_large = _crossing(_rel_err(k_large_beta, rtol), _SCAN[bad[-1]], _SCAN[bad[-1] + 1],
                            tolerance)
    return b_small, b_large


def asymptote_validity(ds: xr.Dataset, tolerance: float) -> pd.DataFrame:
    """Measured range of beta and K over which each asymptote's relative error in K <= tolerance.

    The edges come from :func:`validity_edges` with the solver tolerance recorded in ``ds``, so
    they do not depend on the figure's grid.  ``confirmed`` says whether the measured range
    covers the paper's claimed K range; ``rel_err_at_paper_bound`` is the asymptote's relative
    error in K at the edge of that claim (K = 0.7 and K = 0.02).
    """
    rtol = float(ds.attrs.get("solver_rtol", DEFAULT_RTOL))
    b_small, b_large = validity_edges(tolerance, rtol)

    def k(b):
        return float(k_of_beta_solver(np.array([b]), rtol)[0]) if 0 < b < np.inf else float(b == 0)

    rows = [
        ("small_beta", 0.0, b_small, k(b_small), 1.0),
        ("large_beta", b_large, np.inf, 0.0, k(b_large)),
    ]
    df = pd.DataFrame(rows, columns=["asymptote", "beta_min", "beta_max", "K_min", "K_max"])
    df["tolerance"] = float(tolerance)
    df["paper_claim"] = [PAPER_CLAIMS[a] for a in df["asymptote"]]
    df["rel_err_at_paper_bound"] = [
        _rel_err(k_small_beta, rtol)(beta_of_k(PAPER_BOUNDS["small_beta"], rtol)),
        _rel_err(k_large_beta, rtol)(beta_of_k(PAPER_BOUNDS["large_beta"], rtol)),
    ]
    df["confirmed"] = [
        bool(df.loc[0, "K_min"] <= PAPER_BOUNDS["small_beta"]),
        bool(df.loc[1, "K_max"] >= PAPER_BOUNDS["large_beta"]),
    ]
    return df
