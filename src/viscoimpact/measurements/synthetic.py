"""The forward model of impacts and the shipped synthetic examples (data/examples/).

Two forward models (``forward_impacts(..., model=...)``): ``"full"``, the full hereditary model,
Eqs. (1)-(6), with the law of Eq. (10) as a Prony series (the shipped BR examples: real impacts
follow it, not approximation (7)); ``"approx7"``, the self-consistent t_i of Eq. (14) on the
universal curve, data of a world in which (7) is exact (tests of the (7) inversion itself).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from ..hereditary_fast import solve_hereditary_fast_batch
from ..ladder import SPAN_ABOVE, SPAN_BELOW, Eq10Law
from ..materials import load_materials, quantity, write_commented_csv
from ..model import DEFAULT_RTOL, solve_impact
from ..scales import eq14_mass_speed, mass_speed_variable, scales, sphere_mass
from ..spectrum import relaxation_modulus
from .invert import RHO_STEEL, paper_br_law
from .read import ALLOWED_COLUMNS, BR_SYNTHETIC_CSV, EXAMPLES_DIR

#: the forward full model's Prony series: modes per decade (twice the inversion's
#: viscoimpact.ladder.PER_DECADE) and the fast solver's local tolerance (1e-9; the inversion's
#: FIT_RTOL is 1e-6): the data are not the inversion's own discretisation (they differ from it
#: by ~4e-6 in K and 2e-6 in t_i for the BR examples)
FULL_PER_DECADE, FULL_RTOL = 6, 1e-9
#: the forward models of :func:`forward_impacts`
FORWARD_MODELS = ("approx7", "full")


def _forward_full(law: Eq10Law, D, rho, U, nu: float,
                  rtol: float) -> tuple[np.ndarray, np.ndarray]:
    """(t_i, K) of the full hereditary model, Eqs. (1)-(6), for ``law`` as a Prony series of
    FULL_PER_DECADE modes per decade spanning [SPAN_BELOW t0_min, SPAN_ABOVE 4 t0_max], t0
    Hertz's time with the relaxed modulus C (an impact on the law lasts at most ~3.3 t0)."""
    R = 0.5 * D
    M = sphere_mass(R, rho)
    t0 = np.asarray(scales(law.C, R, U, nu, M=M).t0, float)
    prony = law.prony(SPAN_BELOW * float(t0.min()), SPAN_ABOVE * 4.0 * float(t0.max()),
                      FULL_PER_DECADE)
    b = solve_hereditary_fast_batch(prony, M, R, U, nu, rtol=rtol)
    return np.asarray(b.t_i, float), np.asarray(b.K, float)


def forward_impacts(T: float, q: float, C: float, diameter, density, speed, nu: float,
                    rtol: float | None = None, model: str = "approx7",
                    dashpot: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(t_i, K) of ball impacts (``diameter`` m, ``density`` kg/m^3, ``speed`` m/s) on a
    polymer with the law of Eq. (10), beta = (T/t)^q, G_i(t) = C (1 + beta)^{(1-q)/q}.

    ``model="approx7"``: approximation (7) -- the self-consistent
    t_i = tau_i(1, s) [3(1-nu)/(8 G_i(t_i))]^{2/5} X of Eq. (14), s = s(beta(t_i)),
    K = K(1, s); root in ln s of ln X(s) = ln X, with tau_i and K from the solver of Eqs.
    (8)-(9) itself (not the interpolant the inversion uses); ``rtol`` default DEFAULT_RTOL.

    ``model="full"``: the full hereditary model, Eqs. (1)-(6), with the law's spectrum as a
    Prony series (:class:`viscoimpact.Eq10Law`; ``dashpot``: keep its Newtonian part C T, the
    pipeline's reading, config ``hereditary.dashpot``), solved by
    :func:`viscoimpact.solve_hereditary_fast_batch` (``rtol`` default FULL_RTOL)."""
    if model not in FORWARD_MODELS:
        raise ValueError(f"model must be one of {', '.join(FORWARD_MODELS)}; got {model!r}")
    D, rho, U = np.broadcast_arrays(*(np.asarray(a, float) for a in (diameter, density, speed)))
    if model == "full":
        return _forward_full(Eq10Law(T, q, C, dashpot), D, rho, U, nu,
                             FULL_RTOL if rtol is None else rtol)
    rtol = DEFAULT_RTOL if rtol is None else rtol
    R = 0.5 * D
    X = mass_speed_variable(sphere_mass(R, rho), R, U)
    t_out = np.empty(D.shape)
    K_out = np.empty(D.shape)

    def state(x: float):
        r = solve_impact(1.0, math.exp(x), rtol=rtol)
        beta = math.exp(x) / float(r.tau_i)
        t = T * beta ** (-1.0 / q)
        return r, t, float(eq14_mass_speed(r.tau_i, relaxation_modulus(t, T, q, C), t, nu))

    for k in np.ndindex(D.shape):
        lnX = math.log(X[k])

        def f(x: float, lnX=lnX) -> float:
            return math.log(state(x)[2]) - lnX

        lo, hi = math.log(1e-9), math.log(1e9)
        while f(lo) < 0 and lo > -69.0:
            lo -= 4.0
        while f(hi) > 0 and hi < 69.0:
            hi += 4.0
        x = brentq(f, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps)
        r, t, _ = state(x)
        t_out[k], K_out[k] = t, float(r.K)
    return t_out, K_out


def _sig(x: float, digits: int) -> str:
    return f"{x:.{digits}g}"


def write_impacts_csv(rows: Sequence[Mapping], path: str | Path, comment: str = "",
                      digits: int = 17, columns: Sequence[str] | None = None) -> Path:
    """Write impacts in the format :func:`read_impacts` reads (``digits`` significant digits;
    17 round-trips a double exactly)."""
    cols = list(columns) if columns is not None else [
        c for c in ALLOWED_COLUMNS if c in rows[0]]
    return write_commented_csv(path, comment, cols, ([
        ("true" if r[c] else "false") if c == "synthetic" else _sig(float(r[c]), digits)
        for c in cols] for r in rows))


#: Fig. 4b ball diameters (cm) and 5 speeds log-spaced over Southern & Thomas' 0.03-1.7 m/s
BR_SYNTHETIC_SPEEDS = (0.03, 0.0825, 0.227, 0.624, 1.7)


BR_SYNTHETIC_NOISE = {"t_rel": 0.02, "K_rel": 0.03, "seed": 1986}


def br_synthetic_rows(data: dict | None = None, noise: Mapping | None = None,
                      model: str = "full") -> list[dict]:
    """Synthetic impacts from the paper's BR spectrum (T = 1.517e-3 s, q = 0.362,
    C = 0.87 G_e; nu = 0.5), steel balls (7.8e3 kg/m^3) of the Fig. 4b diameters at
    BR_SYNTHETIC_SPEEDS, by :func:`forward_impacts` (``model``: the full hereditary model of
    the shipped file, or ``"approx7"``), then lognormal noise of relative size ``t_rel`` on t_i
    and ``K_rel`` on K (numpy default_rng(seed)); noise=False for none.  Values are rounded to
    6 significant digits."""
    d = data if data is not None else load_materials()
    br = paper_br_law(d)
    rho = RHO_STEEL
    diam = np.asarray(quantity(d, "experiments.southern_thomas_1972.ball_diameters_fig4b"))
    D, U = (a.ravel() for a in np.meshgrid(diam, np.asarray(BR_SYNTHETIC_SPEEDS),
                                           indexing="ij"))
    t, K = forward_impacts(br["T"], br["q"], br["C"], D, rho, U, br["nu"], model=model)
    if noise is not False:
        nz = dict(BR_SYNTHETIC_NOISE, **(noise or {}))
        rng = np.random.default_rng(nz["seed"])
        t = t * np.exp(nz["t_rel"] * rng.standard_normal(t.size))
        K = np.minimum(K * np.exp(nz["K_rel"] * rng.standard_normal(K.size)), 1.0)
    return [{"ball_diameter_m": float(_sig(a, 6)), "ball_density_kg_m3": rho,
             "speed_m_s": float(_sig(u, 6)), "contact_time_s": float(_sig(ti, 6)),
             "K": float(_sig(k, 6)), "synthetic": True}
            for a, u, ti, k in zip(D, U, t, K, strict=True)]


BR_SYNTHETIC_COMMENT = (
    "SYNTHETIC DATA, NOT MEASUREMENTS: impacts generated from the BR relaxation spectrum of\n"
    "Inzh.-Fiz. Zh. 51(6) 909-916 (1986): beta = (T/t_i)^q, T = 1.517e-3 s, q = 0.362,\n"
    "G_i = C (1 + beta)^((1-q)/q), C = 0.87 G_e, G_e = 1.4e6 Pa / 3, nu = 0.5; steel balls\n"
    "(7.8e3 kg/m^3) of the Fig. 4b diameters at 5 speeds 0.03-1.7 m/s; t_i and K generated by\n"
    "the full hereditary model, Eqs. 1-6, with the paper's BR law of Eq. 10 (a Prony series,\n"
    "6 modes per decade, Newtonian part C T kept; not approximation (7)), then 2 % (t_i) and\n"
    "3 % (K) lognormal noise, seed 1986; 6 significant digits.\n"
    "Regenerate: python -c 'import viscoimpact.measurements as m; m.regenerate_br_synthetic_csv()'"
)


def regenerate_br_synthetic_csv(path: str | Path | None = None) -> Path:
    """Rewrite data/examples/br_synthetic.csv from :func:`br_synthetic_rows`."""
    return write_impacts_csv(br_synthetic_rows(), path or BR_SYNTHETIC_CSV, BR_SYNTHETIC_COMMENT,
                             digits=6)


def _generator(model: str) -> str:
    """The header line naming the forward model of a BR example."""
    if model == "full":
        return ("K generated by the full hereditary model, Eqs. 1-6, with the paper's BR law of "
                "Eq. 10 (Prony series, Newtonian part C T kept; not approximation (7));\n")
    return "K generated under approximation (7) (self-consistent Eq. 14, solver of Eqs. 8-9);\n"


RESTITUTION_EXAMPLES = {
    "restitution": "br_restitution_only.csv",
    "heights": "br_drop_heights.csv",
    "bounces": "nr_bounces.csv",
}


def _br_KU(D, U, model: str = "full") -> np.ndarray:
    br = paper_br_law()
    return forward_impacts(br["T"], br["q"], br["C"], D, RHO_STEEL, U, br["nu"],
                           model=model)[1]


def regenerate_restitution_examples(directory: str | Path | None = None,
                                    gravity: float = 9.80665,
                                    model: str = "full") -> dict[str, Path]:
    """Write the synthetic examples of the restitution-only fit (docs/own-data.md) from the
    forward model (``model``: the BR files by the full hereditary model, Eqs. (1)-(6), as
    shipped, or by ``"approx7"``): the paper's BR law (T = 1.517e-3 s, q = 0.362,
    C = 0.87 G_e) as e(U0)
    without contact times (4 balls x 5 speeds, 1 % lognormal noise on e, seed 1986) and as
    drop/rebound heights (2.54 cm ball, 6 drops, h = U0^2/(2 g), noise-free); NR with the
    paper's constant moduli (G = E/3 of 2.9e6 Pa, eta_i/G_i = 4.6e-5 s) as the bounce
    intervals of one throw of a 2.54 cm steel ball from 0.2 m (U_{n+1} = e(U_n) U_n; constant
    moduli: Eqs. (8)-(9) are then the full model, (7) no approximation).  All rounded to 6
    significant digits and flagged synthetic."""
    from ..scales import impact

    out = Path(directory) if directory is not None else EXAMPLES_DIR
    head = ("SYNTHETIC DATA, NOT MEASUREMENTS: generated by the forward model of viscoimpact "
            "(Inzh.-Fiz. Zh. 51(6) 909-916, 1986)\n")
    paths = {}
    diam = np.array([0.00635, 0.0127, 0.0254, 0.0508])
    D, U = (a.ravel() for a in np.meshgrid(diam, np.geomspace(0.03, 1.7, 5), indexing="ij"))
    e = np.sqrt(_br_KU(D, U, model)) * np.exp(0.01 * np.random.default_rng(1986).standard_normal(
        D.size))
    rows = [{"ball_diameter_m": d, "ball_density_kg_m3": RHO_STEEL, "speed_m_s": u,
             "e": min(x, 1.0), "synthetic": True} for d, u, x in zip(D, U, e, strict=True)]
    paths["restitution"] = write_impacts_csv(
        rows, out / RESTITUTION_EXAMPLES["restitution"], head + (
            "BR law of the paper: beta = (T/t_i)^q, T = 1.517e-3 s, q = 0.362, C = 0.87 G_e, "
            "G_e = 1.4e6 Pa / 3, nu = 0.5;\n" + _generator(model)
            + "steel balls (7.8e3 kg/m^3) of 4 diameters at 5 "
            "speeds 0.03-1.7 m/s; e = sqrt(K) with 1 % lognormal noise (seed 1986); no "
            "contact times.\nRegenerate: python -c 'import viscoimpact.measurements.synthetic "
            "as s; s.regenerate_restitution_examples()'"),
        digits=6, columns=["ball_diameter_m", "ball_density_kg_m3", "speed_m_s", "e",
                           "synthetic"])
    U = np.geomspace(0.05, 1.5, 6)
    K = _br_KU(np.full(U.size, 0.0254), U, model)
    h0 = U**2 / (2.0 * gravity)
    rows = [{"ball_diameter_m": 0.0254, "ball_density_kg_m3": RHO_STEEL, "drop_height_m": a,
             "rebound_height_m": float(_sig(k, 6)) * float(_sig(a, 6)), "synthetic": True}
            for a, k in zip(h0, K, strict=True)]
    paths["heights"] = write_impacts_csv(
        rows, out / RESTITUTION_EXAMPLES["heights"], head + (
            "BR law of the paper (as br_restitution_only.csv);\n" + _generator(model) +
            "a 2.54 cm steel ball dropped "
            f"from h0 = U0^2/(2 g), g = {gravity} m/s^2,\nU0 = 0.05-1.5 m/s; h1 = K h0; no "
            "drag; noise-free.\nRegenerate: as br_restitution_only.csv"), digits=6,
        columns=["ball_diameter_m", "ball_density_kg_m3", "drop_height_m", "rebound_height_m",
                 "synthetic"])
    d = load_materials()
    G_nr = float(np.max(quantity(d, "materials.NR.tensile_modulus_minute"))) / 3.0
    eta_nr = float(np.mean(quantity(d, "materials.NR.eta_over_G"))) * G_nr
    R, u = 0.0127, math.sqrt(2.0 * gravity * 0.2)
    M = 4.0 / 3.0 * math.pi * RHO_STEEL * R**3
    dts = [2.0 * u / gravity]   # flight up to the first impact is a fall: interval = 2 U/g
    for _ in range(7):
        r = impact(G_nr, eta_nr, R, u, 0.5, M=M)
        u = float(r.e) * u
        dts.append(2.0 * u / gravity)
    rows = [{"ball_diameter_m": 2 * R, "ball_density_kg_m3": RHO_STEEL, "bounce_interval_s": t,
             "synthetic": True} for t in dts]
    paths["bounces"] = write_impacts_csv(
        rows, out / RESTITUTION_EXAMPLES["bounces"], head + (
            "NR with the paper's constant moduli: G_i = E/3, E = 2.9e6 Pa, eta_i/G_i = "
            "4.6e-5 s, nu = 0.5 (the two-parameter model);\none throw of a 2.54 cm steel ball "
            f"dropped from 0.2 m, U = sqrt(2 g 0.2 m), g = {gravity} m/s^2: successive flight "
            "times dt_n = 2 U_n/g,\nU_(n+1) = e(U_n) U_n; the first row is the flight that brings "
            "the ball to its first impact; noise-free.\nRegenerate: as "
            "br_restitution_only.csv"), digits=6,
        columns=["ball_diameter_m", "ball_density_kg_m3", "bounce_interval_s", "synthetic"])
    return paths
