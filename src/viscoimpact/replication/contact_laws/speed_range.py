"""The match over a speed range beside the match at one speed: for each exported variant,
the largest error in e over the range of the law matched at ``U_ref``, and the law matched by
least squares in e over the range (its parameters, snippet and largest error).

A variant's law is matched through the e it realises at ``U_ref``, ``e*``: the constant-e
laws realise ``e*`` at every speed, so least squares in e over the range gives ``e*`` = the
mean of the model's e there; the Hunt-Crossley family (Simbody, Drake) realises
``hc_restitution(chi_exact(e*) U/U_ref)``, fitted by a bounded scalar minimisation; the
Kelvin-Voigt law is fitted over the range already.  The least-squares variant is the code's
exporter run again with ``e_ref`` replaced by ``e*``."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from scipy.optimize import minimize_scalar

from .laws import chi_exact, damping_ratio, hc_restitution, hertz_tsuji_law, integrate_law
from .target import Target, _p

_CONSTANT = ("hertz_const_e", "linear_const_e")
_HC = ("hunt_crossley", "drake_point")


def matched_restitution(law: str, e_star: float, ratio) -> np.ndarray:
    """e at the speeds ``ratio`` x U_ref of ``law`` matched exactly to ``e_star`` at U_ref:
    ``e_star`` for the constant-e laws, ``hc_restitution(chi_exact(e_star) ratio)`` for the
    Hunt-Crossley family (``hunt_crossley``, ``drake_point``)."""
    r = np.atleast_1d(np.asarray(ratio, dtype=float))
    if law in _CONSTANT:
        return np.full(r.shape, float(e_star))
    if law in _HC:
        x = chi_exact(e_star)
        return np.array([hc_restitution(x * q) for q in r])
    raise ValueError(f"law must be one of {_CONSTANT + _HC}; got {law!r}")


def least_squares_e(law: str, ratio: np.ndarray, e_model: np.ndarray) -> float:
    """The ``e*`` at U_ref whose matched law is nearest the model's ``e_model`` at the speeds
    ``ratio`` x U_ref in the least-squares sense (absolute differences in e)."""
    if law in _CONSTANT:
        return float(np.mean(e_model))

    def cost(e):
        return float(np.sum((matched_restitution(law, e, ratio) - e_model) ** 2))

    res = minimize_scalar(cost, bounds=(1e-4, 1.0 - 1e-9), method="bounded",
                          options={"xatol": 1e-12, "maxiter": 500})
    return float(res.x)


def retarget(t: Target, e_star: float) -> Target:
    """``t`` with the e to match at U_ref replaced by ``e_star`` (the model's t_i and moduli
    kept): the laws' damping follows it."""
    z = damping_ratio(e_star)
    w0 = np.pi / (t.t_ref * np.sqrt(1.0 - z * z))
    law = hertz_tsuji_law(t.M, t.k, e_star)
    return dataclasses.replace(
        t, e_ref=float(e_star), k_lin=t.M * w0 * w0, c_lin=2.0 * z * w0 * t.M,
        tsuji_free=integrate_law(law, t.U_ref, False),
        tsuji_clip=integrate_law(law, t.U_ref, True))


def _worst(U: np.ndarray, e_law: np.ndarray, e_model: np.ndarray) -> dict:
    err = np.abs(e_law / e_model - 1.0)
    i = int(np.argmax(err))
    return {"max_abs_rel_err_e": float(err[i]), "at_speed_m_s": float(U[i])}


def add_speed_range(t: Target, variants: list[dict],
                    exporter: Callable[[Target], list[dict]]) -> list[dict]:
    """Add ``speed_range`` to each variant: the range ``t.grid``, the largest relative error
    in e there of the variant as exported (``match_at_U_ref``) and the variant matched by
    least squares in e over the range (``least_squares``: ``e_at_U_ref``, parameters,
    snippet, largest error)."""
    U, e_model = t.grid, t.e_grid
    ratio = U / t.U_ref
    stars = {law: least_squares_e(law, ratio, e_model) for law in {v["law"] for v in variants}
             if law in _CONSTANT + _HC}
    again = {}
    for law, e_star in stars.items():
        again[law] = {v["name"]: v for v in exporter(retarget(t, e_star))}
    for v in variants:
        law = v["law"]
        curve = v.pop("_e_grid", None)
        head = {"U_min_m_s": float(U[0]), "U_max_m_s": float(U[-1]), "n_speeds": int(U.size)}
        if law == "kelvin_voigt":
            one = _worst(U, curve, e_model)
            v["speed_range"] = head | {"match_at_U_ref": one, "least_squares": {
                "note": "A is fitted by least squares in e over this range already", **one}}
            continue
        w = again[law][v["name"]]
        w.pop("_e_grid", None)
        e_star = stars[law]
        v["speed_range"] = head | {
            "match_at_U_ref": _worst(U, matched_restitution(law, t.e_ref, ratio), e_model),
            "least_squares": {
                "e_at_U_ref": _p(e_star, "1", "e the law realises at U_ref when fitted by "
                                 "least squares in e over the range"),
                "parameters": w["parameters"], "input": w["input"],
                "force_law": w["force_law"],
                **_worst(U, matched_restitution(law, e_star, ratio), e_model)}}
    return variants
