"""Parameters for DEM and multibody codes (:mod:`viscoimpact.replication.contact_laws`)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from .codes import EXPORTERS
from .core import DEFAULT_NU, _as_material, _poisson, _positive, _speeds, model_impact
from .sources import CODE_SOURCES, CODES
from .speed_range import add_speed_range
from .target import _p, export_target


def export_parameters(material, M: float, R: float, U_ref: float, code: str, *,
                      nu: float = DEFAULT_NU, speeds=None) -> dict:
    """Contact parameters for ``code`` (one of :data:`CODES`) that reproduce the paper's model
    at ``U_ref`` for this sphere on a rigid flat, with units, the matching speed, the realised
    ``e``/``t_c`` at ``U_ref`` and where each name comes from (:data:`CODE_SOURCES`).

    ``speeds`` (m/s; default ``U_ref`` x [0.2, 5], 15 points) is the speed range: the
    Kelvin-Voigt ``A`` is fitted over it, and each variant's ``speed_range`` gives the largest
    relative error in e over it of the law as matched at ``U_ref`` beside the law matched by
    least squares in e over it (:func:`~.speed_range.add_speed_range`).  Returns ``{"code",
    "material", "M_kg", "R_m", "nu", "matched_at_speed", "target", "variants": [...],
    "sources"}``; each variant names the law, its parameters ``{name: {value, unit,
    meaning}}``, an input snippet (units and the version run stated), notes and
    ``speed_range``.
    """
    if code not in CODES:
        raise ValueError(f"code must be one of {CODES}; got {code!r}")
    t = export_target(material, M, R, U_ref, nu=nu, speeds=speeds)
    v = add_speed_range(t, EXPORTERS[code](t), EXPORTERS[code])
    return {"code": code, "material": t.material.name, "M_kg": t.M, "R_m": t.R, "nu": t.nu,
            "matched_at_speed": _p(t.U_ref, "m/s", "speed at which the parameters reproduce "
                                   "the model"),
            "target": {"e": t.e_ref, "t_i_s": t.t_ref, "G_i_Pa": t.G, "E_star_Pa": t.E_star,
                       "k_hertz_N_m1.5": t.k},
            "variants": v, "sources": CODE_SOURCES[code]}


def restitution_table(material, M: float, R: float, speeds, nu: float = DEFAULT_NU
                      ) -> pd.DataFrame:
    """The model's e(U0), t_i(U0) (with K, beta) for codes that take a tabulated restitution
    coefficient; column names carry the units."""
    nu = _poisson(nu)
    mat = _as_material(material, nu)
    U = _speeds(speeds)
    mod = model_impact(mat, _positive("M", M), _positive("R", R), U, nu)
    return pd.DataFrame({"U0_m_s": U, "e": mod["e"], "t_i_s": mod["t_i"], "K": mod["K"],
                         "beta": mod["beta"]})


def _jsonable(x):
    """NaN -> None (JSON has no NaN), numpy scalars -> Python numbers, recursively."""
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, float | np.floating):
        return None if not np.isfinite(x) else float(x)
    return x


def write_exports(directory, material, M: float, R: float, U_ref: float, *,
                  codes: Sequence[str] = CODES, speeds=None, nu: float = DEFAULT_NU
                  ) -> dict[str, Path]:
    """Write ``<code>.json`` (:func:`export_parameters`; NaN written as null) for each of
    ``codes`` and
    ``restitution_table.csv`` (:func:`restitution_table` over ``speeds``, default U_ref x
    [0.2, 5]) into ``directory``; returns the paths by name."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    grid = (np.geomspace(0.2 * float(U_ref), 5.0 * float(U_ref), 15) if speeds is None
            else speeds)
    paths = {}
    for c in codes:
        d = export_parameters(material, M, R, U_ref, c, nu=nu, speeds=grid)
        p = out / f"{c}.json"
        p.write_text(json.dumps(_jsonable(d), indent=2, allow_nan=False) + "\n",
                     encoding="utf-8")
        paths[c] = p
    p = out / "restitution_table.csv"
    restitution_table(material, M, R, grid, nu).to_csv(p, index=False, float_format="%.10g")
    paths["table"] = p
    return paths


