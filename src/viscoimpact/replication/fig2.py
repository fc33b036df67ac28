"""Fig. 2: the universal restitution curve K(beta) on a beta grid and the measured validity of
its asymptotes, Eqs. (11) and (12), against the paper's claims."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from ..asymptotics import k_large_beta, k_small_beta
from ..model import DEFAULT_RTOL, SOLVER, solve_impact
from ..paper import PAPER, PAPER_CLAIMS
from ..universal import _rel_err, beta_of_k_exact, k_of_beta_exact, s_of_beta_exact, validity_edges
from .table import (
    VALIDITY_EDGE,
    VALIDITY_IDS,
    PaperNumber,
    shipped_paper_numbers,
    validity_verdicts,
)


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
    s = s_of_beta_exact(beta, rtol)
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
                "(tests/unit/test_accuracy.py)"
            ),
            "normalisation": "g1 = 1; tau(g1, g2) = g1^(-2/5) tau(1, s), y likewise",
            "package_version": __version__,
        },
    )
    if served_tolerance is not None:
        from ..universal import MODELS, k_to_tolerance

        out = k_to_tolerance(beta, served_tolerance)
        ds["K_served"] = _var(out["K"], "K from the cheapest model meeting served_tolerance",
                              "1", tolerance=float(served_tolerance))
        ds["served_by"] = ("beta", out["model"].astype(np.int8), {
            "long_name": "model that served K_served", "units": "1",
            "flag_values": np.arange(len(MODELS), dtype=np.int8),
            "flag_meanings": " ".join(MODELS)})
        ds["K_bound"] = _var(out["bound"], "relative error bound of K_served", "1")
    return ds


def asymptote_validity(ds: xr.Dataset, tolerance: float,
                       paper: dict[str, PaperNumber] | None = None) -> pd.DataFrame:
    """Measured range of beta and K over which each asymptote's relative error in K <= tolerance.

    The edges come from :func:`validity_edges` with the solver tolerance recorded in ``ds``, so
    they do not depend on the figure's grid.  ``verdict`` judges the measured edge (``K_min``
    of Eq. 11, ``K_max`` of Eq. 12) against the paper's printed bound by the rule of its
    replication row (``rule``, :func:`viscoimpact.replication.table.validity_verdicts`, the one
    place it is decided); ``rel_err_at_paper_bound`` is the asymptote's relative error in K at
    the printed bound itself (K = 0.7 and K = 0.02).  ``paper``: the printed numbers
    (paper_numbers.yaml; default the shipped one).
    """
    paper = shipped_paper_numbers() if paper is None else paper
    rtol = float(ds.attrs.get("solver_rtol", DEFAULT_RTOL))
    b_small, b_large = validity_edges(tolerance, rtol)

    def k(b):
        return float(k_of_beta_exact(np.array([b]), rtol)[0]) if 0 < b < np.inf else float(b == 0)

    rows = [
        ("small_beta", 0.0, b_small, k(b_small), 1.0),
        ("large_beta", b_large, np.inf, 0.0, k(b_large)),
    ]
    df = pd.DataFrame(rows, columns=["asymptote", "beta_min", "beta_max", "K_min", "K_max"])
    df["tolerance"] = float(tolerance)
    df["paper_claim"] = [PAPER_CLAIMS[a] for a in df["asymptote"]]
    bound = {a: paper[VALIDITY_IDS[a]].value for a in df["asymptote"]}  # 0.7, 0.02
    df["rel_err_at_paper_bound"] = [
        _rel_err(k_small_beta, rtol)(beta_of_k_exact(bound["small_beta"], rtol)),
        _rel_err(k_large_beta, rtol)(beta_of_k_exact(bound["large_beta"], rtol)),
    ]
    edges = {a: float(df.loc[i, VALIDITY_EDGE[a]]) for i, a in enumerate(df["asymptote"])}
    verdicts = validity_verdicts(edges, paper)
    df["rule"] = [paper[VALIDITY_IDS[a]].rule for a in df["asymptote"]]
    df["verdict"] = [verdicts[a] for a in df["asymptote"]]
    return df
