"""The 30-digit reference of the benchmark points (viscoimpact.reference), computed once a run."""

from __future__ import annotations

import time

import numpy as np

from .methods import Progress, paper_coefficients

#: the point sets of the reference file, as ``flag_values`` of its variable ``subset``
SUBSETS = ("work_precision", "stability")


def reference_dataset(s_sets: dict[str, np.ndarray], dps: int = 30, log=None):
    """The independent mpmath reference (:mod:`viscoimpact.reference`) at ``dps`` digits at
    the paper's coefficients (:func:`paper_coefficients`) of every s of every named set.

    Returns an xarray Dataset over ``point`` with the set of each point in ``subset``; K,
    tau_m, y_m and tau_i at (g1, g2), and ``tau_i1 = g1^{2/5} tau_i = tau_i(1, s)``, rounded
    to double precision (the reference carries ``dps`` digits; rounding adds 1.1e-16).
    """
    import xarray as xr
    from mpmath import mp, mpf

    from ..reference import reference_impact

    unknown = set(s_sets) - set(SUBSETS)
    if unknown:
        raise ValueError(f"unknown point sets {sorted(unknown)}; known: {list(SUBSETS)}")
    names = [k for k in SUBSETS if k in s_sets]
    s = np.concatenate([np.asarray(s_sets[k], dtype=float) for k in names])
    subset = np.concatenate([np.full(len(s_sets[k]), SUBSETS.index(k), dtype=np.int8)
                             for k in names])
    g1, g2 = paper_coefficients(s)
    cols = {k: np.empty(s.size) for k in ("K", "tau_m", "y_m", "tau_i", "tau_i1", "seconds")}
    prog = Progress(log, s.size, f"reference (dps={dps})")
    for i in range(s.size):
        t0 = time.perf_counter()
        r = reference_impact(float(g1[i]), float(g2[i]), dps=dps)
        with mp.workdps(dps):
            for k in ("K", "tau_m", "y_m", "tau_i"):
                cols[k][i] = float(r[k])
            cols["tau_i1"][i] = float(r["tau_i"] * mpf(float(g1[i])) ** (mpf(2) / 5))
        cols["seconds"][i] = time.perf_counter() - t0
        prog.step(note=f"s={s[i]:.3g}")
    meta = {
        "K": ("restitution coefficient K = u^2 at y_e = 0", "1"),
        "tau_m": ("dimensionless time of maximal compression at (g1, g2)", "1"),
        "y_m": ("dimensionless maximal displacement at (g1, g2)", "1"),
        "tau_i": ("dimensionless impact duration at (g1, g2)", "1"),
        "tau_i1": ("impact duration in the universal scaling, tau_i(1, s)", "1"),
        "seconds": ("wall time of the reference solve", "s"),
    }
    ds = xr.Dataset(
        {k: ("point", cols[k], {"long_name": v[0], "units": v[1]}) for k, v in meta.items()},
        coords={
            "point": ("point", np.arange(s.size), {"long_name": "point index", "units": "1"}),
        },
    )
    ds["s"] = ("point", s, {"long_name": "nominal s = g2/g1^(3/5)", "units": "1"})
    ds["g1"] = ("point", g1, {"long_name": "g1 = G_i/G_0 (paper's scale, g1 + g2 = 1)",
                              "units": "1"})
    ds["g2"] = ("point", g2, {"long_name": "g2 = eta_i/(G_0 t_0)", "units": "1"})
    ds["subset"] = ("point", subset, {
        "long_name": "point set", "units": "1",
        "flag_values": np.arange(len(SUBSETS), dtype=np.int8),
        "flag_meanings": " ".join(SUBSETS),
    })
    ds.attrs.update({
        "title": "30-digit reference of the benchmark",
        "equations": "Eqs. (8)-(9) at g1 + g2 = 1 (the paper's G0 = G_i + eta_i/t0)",
        "solver": f"viscoimpact.reference.reference_impact (mpmath Taylor series, dps={dps})",
        "tolerance": f"about 1e-{dps - 5} relative; stored rounded to float64",
    })
    return ds


def reference_subset(ref, name: str):
    """The points of the reference file belonging to the set ``name`` (see :data:`SUBSETS`)."""
    return ref.isel(point=np.flatnonzero(ref["subset"].values == SUBSETS.index(name)))
