"""The BR spectrum redone without Eq. (10): a regularised Prony inversion of the stand-in
impacts through the full hereditary model (issue 23).

The Southern-Thomas measurements are not available; the paper's own Fig. 4 curves at its balls
and speeds stand in for them (**STAND-IN DATA**, :func:`.br_full.stand_in_data`).
:func:`br_prony_dataset` fits a non-negative Prony spectrum to their ln K and ln t_i
(:func:`viscoimpact.measurements.prony_fit.invert_prony`: GCV penalty, bootstrap band, the window
the impacts sense) and sets H(tau), G_i(t_i), eta_i(t_i) beside the paper's Eq. (10) and the
full-model Eq. (10) fit of ``results/models/br_full.nc``, with the residuals of all three.

:func:`pyvisco_round_trip` is issue 23's round trip on a real material: the shear Prony series
the materials reader fits to pyvisco's measured DMTA master curve (../shared/data/dma, not
needed by the pipeline) is the truth; steel-ball impacts synthesised from it by the full model
with 1 % noise are inverted, alone or jointly with the truth's master curve;
:func:`pyvisco_round_trip_rows` gives its table rows (tests/unit/test_prony_pyvisco_material).
On this material the window the inversion reports (G(t)'s averaging kernels, see
:func:`viscoimpact.measurements.prony_fit.window_criteria`) runs from ~t_i,min/4 to ~0.7
t_i,max, and G(t) is within the band over all of it; beyond the longest impact the truth keeps
relaxing where the impacts cannot see (the former rule, half the largest diagonal element of
the resolution matrix, reached 2.5 t_i,max, where G(t) was ~10 %, 5 sd, off).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from ..cf import cf_vars
from ..fit_full import eq10_full_model
from ..ladder import Eq10Law
from ..measurements.prony_fit import PER_DECADE, invert_prony
from ..measurements.prony_window import BAND_LEVEL, CENTRE_FACTOR, KERNEL_LEVEL
from ..paper import PAPER
from ..spectrum import spectrum as H_of
from .br_full import stand_in_data

#: the three spectra compared: the paper's Eq. (10), the full-model Eq. (10) fit (C T kept),
#: and the Prony inversion
MODELS = ("paper", "eq10_full", "prony")


def br_prony_dataset(br_full: xr.Dataset, n_speeds: int = 6, materials: dict | None = None,
                        nu: float = 0.5, rho_steel: float = 7.8e3,
                        per_decade: float = PER_DECADE, n_t: int = 61, log=None) -> xr.Dataset:
    """The Prony inversion of the stand-in data beside the paper's and the full-model
    Eq. (10) spectra (``br_full``: the dataset of :func:`.br_full.br_full_dataset`, C T kept).
    Curves on ``n_t`` log-spaced times over the Prony grid."""
    sd = stand_in_data(n_speeds, materials, nu, rho_steel)
    mat = sd["material"]
    fit = invert_prony(sd["diameter"], mat["rho_steel"], sd["speed"], sd["K"], sd["t_i"],
                    nu=mat["nu"], per_decade=per_decade, log=log)
    if log is not None:
        log.info("Prony inversion: %d weights, alpha %.3g, window %.3g-%.3g s, rms %.3g, "
                 "%d Jacobians, %.1f s", fit.lam.size, fit.alpha, *fit.window,
                 float(np.sqrt(np.mean(fit.residuals ** 2))), fit.n_jacobians, fit.seconds)
    T, q, C = (float(v) for v in br_full["params"].sel(model="kept").values)
    laws = {"paper": sd["law"], "eq10_full": Eq10Law(T, q, C, True)}
    t = np.geomspace(fit.lam[0], fit.lam[-1], n_t)
    t_range = (float(sd["t_i"].min()), float(sd["t_i"].max()))
    n_imp = sd["K"].size
    Km, tm = np.empty((3, n_imp)), np.empty((3, n_imp))
    for j, m in enumerate(MODELS[:2]):
        Km[j], tm[j] = eq10_full_model(laws[m], sd["diameter"], mat["rho_steel"], sd["speed"],
                                       mat["nu"], t_range)
    Km[2], tm[2] = fit.K_fit, fit.t_fit
    mo = fit.moduli(t)
    Hp, Hsd = fit.H()
    G_i = np.array([laws["paper"].G_i(t), laws["eq10_full"].G_i(t), mo["G_i"]])
    eta = np.array([laws["paper"].eta_i(t), laws["eq10_full"].eta_i(t), mo["eta_i"]])
    H = np.array([H_of(t, w.T, w.q, w.C) for w in laws.values()])
    imp, mt = ("impact",), ("model", "t")
    v = {
        "K_data": (imp, sd["K"], "stand-in K (the paper's Fig. 4b curve, not measurements)",
                   "1"),
        "t_data": (imp, sd["t_i"], "stand-in t_i (the paper's Fig. 4a curve, not "
                   "measurements)", "s"),
        "K_model": (("model", "impact"), Km, "K of the full model, Eqs. (1)-(6), with each "
                    "spectrum", "1"),
        "t_model": (("model", "impact"), tm, "t_i of the full model with each spectrum", "s"),
        "G_i": (mt, G_i, "G_i(t_i): Eq. (10), or G_inf + sum of the Prony weights with "
                "lambda >= t_i", "Pa"),
        "eta_i": (mt, eta, "eta_i(t_i): Eq. (10), or eta + sum of G_k lambda_k over lambda < "
                  "t_i", "Pa s"),
        "H_eq10": (("model10", "t"), H, "H(tau) of Eq. (10), paper's and full-model fit",
                   "Pa"),
        "G_i_sd": (("t",), mo["G_i_sd"], "1-sd band of the Prony G_i (bootstrap)", "Pa"),
        "eta_i_sd": (("t",), mo["eta_i_sd"], "1-sd band of the Prony eta_i (bootstrap)",
                     "Pa s"),
        "H": (("lam",), Hp, "H(lambda_k) = G_k / dln lambda of the Prony inversion", "Pa"),
        "H_sd": (("lam",), Hsd, "1-sd band of H (bootstrap of the linearised fit)", "Pa"),
        "G": (("lam",), fit.G, "Prony weight G_k", "Pa"),
        "resolution": (("lam",), fit.resolution, "diagonal of the model-resolution matrix",
                       "1"),
        "gcv": (("alpha",), fit.gcv, "generalised cross-validation function V(alpha)", "1"),
    }
    ds = xr.Dataset(
        cf_vars(v),
        coords={
            "impact": ("impact", np.arange(n_imp), {"long_name": "impact", "units": "1"}),
            "diameter": ("impact", sd["diameter"], {"long_name": "steel ball diameter",
                                                    "units": "m"}),
            "speed": ("impact", sd["speed"], {"long_name": "impact speed U0", "units": "m/s"}),
            "model": ("model", np.array(MODELS), {"long_name": "spectrum: paper's Eq. (10), "
                      "full-model Eq. (10) fit (C T kept), Prony inversion", "units": ""}),
            "model10": ("model10", np.array(MODELS[:2]), {"long_name": "Eq. (10) spectra",
                                                         "units": ""}),
            "t": ("t", t, {"long_name": "impact duration t_i (or relaxation time)",
                           "units": "s"}),
            "lam": ("lam", fit.lam, {"long_name": "relaxation time of the Prony grid",
                                     "units": "s"}),
            "alpha": ("alpha", fit.alphas, {"long_name": "penalty strength / trace(J^T J) "
                      "/ trace(L^T L)", "units": "1"}),
        },
        attrs=_attrs(fit, sd, (T, q, C)),
    )
    return with_window_criteria(ds, fit)


def with_window_criteria(ds: xr.Dataset, fit) -> xr.Dataset:
    """``ds`` with the criteria of the sensed window of ``fit`` (a PronyFit): G(t)'s
    averaging-kernel misfit and band ratio on the times ``t_window`` (s), the rule and its
    levels as attributes (:func:`viscoimpact.measurements.prony_fit.window_criteria`)."""
    crit = fit.info["window_criteria"]
    ds = ds.assign_coords(t_window=("t_window", crit["t"], {
        "long_name": "time of the window's criteria (G(t) averaging kernels)", "units": "s"}))
    ds["window_misfit"] = ("t_window", crit["misfit"], {
        "long_name": "L1 misfit of G(t)'s averaging kernel R^T a(t) to a(t), relative "
                     "(window: <= kernel_level)", "units": "1"})
    ds["window_band_ratio"] = ("t_window", crit["band_ratio"], {
        "long_name": "relative band of G(t) over the data's residual scale (window: <= "
                     "band_level)", "units": "1"})
    ds.attrs.update({
        "window_rule": f"G(t) averaging kernel L1 misfit <= {KERNEL_LEVEL:g}, centred within a "
                       f"factor {CENTRE_FACTOR:g} of t, band <= {BAND_LEVEL:g} x the residual "
                       "scale (prony_fit.window_criteria)",
        "kernel_level": KERNEL_LEVEL, "band_level": BAND_LEVEL})
    return ds


def _attrs(fit, sd: dict, eq10_full: tuple[float, float, float]) -> dict:
    """The attributes of :func:`br_prony_dataset`: the inversion's settings and results."""
    T, q, C = eq10_full
    mat = sd["material"]
    return {
        "title": "BR relaxation spectrum from the impacts without Eq. (10): regularised "
                 "Prony inversion through the full hereditary model",
        "paper": PAPER,
        "data_note": "STAND-IN DATA: the Southern-Thomas measurements are not available; "
                     "the paper's fitted curves (Fig. 4a, 4b) at its balls and speeds "
                     "stand in for them",
        "equations": "Eqs. (1)-(6) with a Prony spectrum (fit); Eq. (10) (paper, full-model "
                     "fit); Eq. (7) split for G_i, eta_i",
        "solver": "viscoimpact.measurements.prony_fit.invert_prony (Gauss-Newton with nnls, "
                  "GCV, bootstrap band; solve_hereditary_fast_batch, "
                  f"rtol {fit.info['rtol']:g})",
        "tolerance": f"fast hereditary solver rtol {fit.info['rtol']:g}",
        "alpha": fit.alpha, "window_lo_s": fit.window[0], "window_hi_s": fit.window[1],
        "G_inf_Pa": fit.G_inf, "eta_Pa_s": fit.eta, "lam_fast_s": fit.lam_fast,
        "sigma_ln": fit.sigma, "dof": fit.dof, "n_jacobians": fit.n_jacobians,
        "G_e": float(mat["G_e"]), "eq10_full_T_q_C": [T, q, C],
        "paper_T_q_C": [float(sd["law"].T), float(sd["law"].q), float(sd["law"].C)],
        "poisson_ratio": float(mat["nu"]), "rho_steel": float(mat["rho_steel"]),
        "package_version": __version__,
    }


def _rms(ds: xr.Dataset, model: str) -> float:
    r = np.concatenate([np.log(ds["K_model"].sel(model=model) / ds["K_data"]),
                        np.log(ds["t_model"].sel(model=model) / ds["t_data"])])
    return float(np.sqrt(np.mean(r ** 2)))


#: the impact durations (s) of the table rows: the paper's T and a long impact, both inside
#: the sensed window of the stand-in data
ROW_TIMES = (1.517e-3, 1.0e-2)


def br_prony_rows(ds: xr.Dataset, tol: float = 0.1) -> pd.DataFrame:
    """Replication-table rows (beyond the paper, STAND-IN DATA): the paper's G_i and eta_i of
    Eq. (10) at the durations ROW_TIMES against the Prony inversion through the full model;
    verdict by the table's ``tolerance`` rule (``agrees`` if abs(rel_diff) <= ``tol``, the
    br_full stage's), the band, window and the rms residuals of the three spectra in the
    note."""
    if not (isinstance(tol, (int, float)) and 0 < tol < 1):
        raise ValueError(f"tol must lie in (0, 1); got {tol!r}")
    rms = {m: _rms(ds, m) for m in MODELS}
    lo, hi = ds.attrs["window_lo_s"], ds.attrs["window_hi_s"]
    rows = []
    paper = Eq10Law(*(float(x) for x in np.atleast_1d(ds.attrs["paper_T_q_C"])), True)
    lt = np.log(ds["t"].values)
    for ti in ROW_TIMES:
        for var, sdv, unit, what in (("G_i", "G_i_sd", "Pa", "G_i"),
                                     ("eta_i", "eta_i_sd", "Pa s", "eta_i")):
            p = float(getattr(paper, what)(ti))
            # the Prony curve and band at ti: log-interpolated between the drawn times
            v = float(np.exp(np.interp(math.log(ti), lt, np.log(ds[var].sel(model="prony")))))
            sd_i = float(np.interp(math.log(ti), lt, ds[sdv].values))
            rel = v / p - 1
            rows.append({
                "id": f"br_prony.{what}.{1e3 * ti:.3g}ms",
                "quantity": f"BR {what}(t_i = {1e3 * ti:.3g} ms) of the Prony spectrum "
                            "found through the full hereditary model from the paper's curves "
                            "(stand-in data), against the paper's Eq. (10)",
                "paper_value": p, "reproduced_value": v, "unit": unit, "rel_diff": rel,
                "verdict": "agrees" if abs(rel) <= tol else "differs",
                "note": f"band +- {sd_i:.2g} {unit} (1 sd); rule tolerance "
                        f"{tol:g}; window the impacts sense {1e3 * lo:.2g}-{1e3 * hi:.3g} ms; "
                        "rms ln(model/data) through the full model: Prony "
                        f"{100 * rms['prony']:.2g} %, Eq. (10) fitted "
                        f"{100 * rms['eq10_full']:.2g} %, paper's Eq. (10) "
                        f"{100 * rms['paper']:.2g} %; STAND-IN DATA: the paper's Fig. 4 curves "
                        "at its balls and speeds, not the measurements"})
    return pd.DataFrame(rows)


# --- the round trip from the pyvisco material's Prony series (issue 23 item 5) -------------

#: the scenes of the pyvisco material's round trip: steel balls of 2-50 mm (t_i ~ R: a factor
#: 25 in t_i) at 0.05-0.5 m/s.  On this stiff polymer (G ~ 0.3-1 GPa at the impacts' times)
#: the impacts last 3e-5-1.6e-3 s, on the slow side of its glass transition, where the
#: spectrum falls by ~3 over the range; no steel ball reaches much shorter (t_i ~ 1.5e-5 s at
#: 1 mm).  The Hertz peak pressure grows as U0^(2/5) and barely depends on the ball:
#: 30-140 MPa over these scenes (135 MPa at 0.5 m/s), below or at a glassy polymer's onset of
#: yield (1.6 Y with Y ~ 50-100 MPa); 2 m/s would give 250 MPa, a plastic impact the linear
#: model does not describe
PYVISCO_DIAMETERS_M = tuple(float(x) for x in np.geomspace(2e-3, 50e-3, 6))
PYVISCO_SPEEDS = tuple(float(x) for x in np.geomspace(0.05, 0.5, 6))
#: log-normal noise put on K and t_i, and its seed
PYVISCO_NOISE, PYVISCO_SEED = 0.01, 1
#: the joint trip's master curve, synthesised from the series: 1e-4-1e8 Hz (12 of the measured
#: 26 decades; the whole curve costs 5x: 78 weights, ~55 s), points per decade, noise seed
PYVISCO_DMA_HZ, PYVISCO_DMA_PER_DECADE, PYVISCO_DMA_SEED = (1e-4, 1e8), 4, 5
#: Prony-grid modes per decade of the joint trip (the grid spans the curve's 1/omega too)
PYVISCO_JOINT_PER_DECADE = 3.0


def hertz_peak_pressure(G, M, R, U0, nu: float) -> np.ndarray:
    """Hertz's peak contact pressure p0 (Pa) of a rigid ball (mass ``M`` kg, radius ``R`` m)
    striking an elastic half-space of shear modulus ``G`` (Pa) and Poisson ratio ``nu`` at
    ``U0`` (m/s): E* = 2 G/(1 - nu), delta = (15 M U0^2/(16 E* R^(1/2)))^(2/5),
    a = (R delta)^(1/2), p0 = 2 E* a/(pi R)."""
    Es = 2.0 * np.asarray(G, float) / (1.0 - nu)
    delta = (15.0 * np.asarray(M, float) * np.asarray(U0, float) ** 2
             / (16.0 * Es * np.sqrt(R))) ** 0.4
    return 2.0 * Es * np.sqrt(np.asarray(R, float) * delta) / (math.pi * np.asarray(R, float))


def synthesise_impacts(truth, diameters_m, speeds, rho: float = 7.8e3, nu: float = 0.5,
                       noise: float = PYVISCO_NOISE, seed: int = PYVISCO_SEED) -> dict:
    """K and t_i of steel balls (every diameter, m, at every speed, m/s) on the Prony series
    ``truth`` by the full hereditary model (solve_hereditary_fast_batch, rtol 1e-8), with
    log-normal noise of sd ``noise`` on each: ``diameter``, ``speed``, ``K``, ``t_i`` (noisy),
    ``K_true``, ``t_true``, ``p0`` (Hertz peak pressure with G(t_i), Pa)."""
    from ..hereditary_fast import solve_hereditary_fast_batch
    from ..scales import sphere_mass

    d = np.repeat(np.asarray(diameters_m, float), len(speeds))
    u = np.tile(np.asarray(speeds, float), len(diameters_m))
    M = sphere_mass(d / 2, rho)
    b = solve_hereditary_fast_batch(truth, M, d / 2, u, nu, rtol=1e-8)
    rng = np.random.default_rng(seed)
    return {"diameter": d, "speed": u, "K_true": b.K, "t_true": b.t_i,
            "K": b.K * np.exp(noise * rng.standard_normal(d.size)),
            "t_i": b.t_i * np.exp(noise * rng.standard_normal(d.size)),
            "p0": hertz_peak_pressure(truth.modulus(b.t_i), M, d / 2, u, nu)}


def pyvisco_round_trip(master_path, nu: float = 0.5, rho: float = 7.8e3, joint: bool = False,
                       per_decade: float | None = None, log=None) -> dict:
    """The round trip of issue 23 item 5 on the pyvisco material: its shear Prony series (the
    materials reader's NNLS fit of the measured DMTA master curve ``master_path``, tensile,
    G = E/(2 (1 + nu))) is the truth; the impacts of PYVISCO_DIAMETERS_M x PYVISCO_SPEEDS by
    the full model with PYVISCO_NOISE are inverted by :func:`invert_prony` (with ``joint``,
    jointly with the truth's G', G'' over PYVISCO_DMA_HZ with the same noise).  Returns
    ``material`` (MaterialData), ``truth`` (Prony), ``data`` (:func:`synthesise_impacts`),
    ``dma`` (or None) and ``fit`` (PronyFit)."""
    from ..loss_tangent import dynamic_moduli
    from ..material_files import read_material

    mat = read_material(master_path, nu=nu)
    truth = mat.law
    data = synthesise_impacts(truth, PYVISCO_DIAMETERS_M, PYVISCO_SPEEDS, rho, nu)
    dma = None
    if joint:
        lo, hi = PYVISCO_DMA_HZ
        om = 2 * math.pi * np.geomspace(lo, hi, int(round(math.log10(hi / lo)
                                                          * PYVISCO_DMA_PER_DECADE)) + 1)
        gs, gl = dynamic_moduli(truth, om)
        rng = np.random.default_rng(PYVISCO_DMA_SEED)
        dma = {"omega": om,
               "G_stor": gs * np.exp(PYVISCO_NOISE * rng.standard_normal(om.size)),
               "G_loss": gl * np.exp(PYVISCO_NOISE * rng.standard_normal(om.size))}
    pd_ = per_decade if per_decade is not None else (PYVISCO_JOINT_PER_DECADE if joint
                                                      else PER_DECADE)
    fit = invert_prony(data["diameter"], rho, data["speed"], data["K"], data["t_i"], nu=nu,
                       per_decade=pd_, dma=dma, log=log)
    if log is not None:
        log.info("pyvisco material round trip%s: window %.3g-%.3g s, t_i %.3g-%.3g s, "
                 "rms %.3g, %.1f s", " (joint with G', G'')" if joint else "", *fit.window,
                 data["t_i"].min(), data["t_i"].max(), fit.sigma, fit.seconds)
    return {"material": mat, "truth": truth, "data": data, "dma": dma, "fit": fit}


#: where the rows of the pyvisco round trip sit: the window's fast edge, the middle of the
#: part the impacts fix, half the longest impact, and the window's slow edge (~0.7 of the
#: longest impact: G(t)'s averaging kernels, prony_fit.window_criteria)
PYVISCO_ROW_POINTS = ("window_lo", "mid", "half_t_max", "window_hi")


def pyvisco_round_trip_rows(rt: dict, tol: float = 0.1) -> pd.DataFrame:
    """Replication-table rows (beyond the paper; a synthetic round trip) of
    :func:`pyvisco_round_trip`: the truth's G(t) (the pyvisco material's series) against the
    one recovered from the impacts, at PYVISCO_ROW_POINTS of the sensed window; verdict by the
    table's ``tolerance`` rule (``agrees`` if abs(rel_diff) <= ``tol``), the band, the window
    and the residual scale in the note."""
    if not (isinstance(tol, (int, float)) and 0 < tol < 1):
        raise ValueError(f"tol must lie in (0, 1); got {tol!r}")
    fit, truth, data = rt["fit"], rt["truth"], rt["data"]
    lo, hi = fit.window
    t_half = float(data["t_i"].max()) / 2
    times = dict(zip(PYVISCO_ROW_POINTS, (lo, math.sqrt(lo * t_half), t_half, hi),
                     strict=True))
    g, sd = fit.relaxation(np.array(list(times.values())))
    joint = rt["dma"] is not None
    rows = []
    for (where, t), gv, sv in zip(times.items(), g, sd, strict=True):
        p = float(truth.modulus(t))
        rel = float(gv) / p - 1
        rows.append({
            "id": f"br_prony.pyvisco{'_joint' if joint else ''}.G.{where}",
            "quantity": f"G(t = {1e3 * t:.3g} ms) of the pyvisco material (its Prony series "
                        "from the DMTA master curve) recovered by the Prony inversion of "
                        "impacts synthesised by the full model with 1 % noise"
                        + (" and of its master curve" if joint else "")
                        + ", against the series",
            "paper_value": p, "reproduced_value": float(gv), "unit": "Pa", "rel_diff": rel,
            "verdict": "agrees" if abs(rel) <= tol else "differs",
            "note": f"round trip (synthetic, not measured impacts); band +- {sv:.3g} Pa (1 sd, "
                    f"{abs(float(gv) - p) / sv:.2g} sd off); rule tolerance {tol:g}; window "
                    f"the impacts sense {1e3 * lo:.2g}-{1e3 * hi:.3g} ms, impacts "
                    f"{1e3 * data['t_i'].min():.2g}-{1e3 * data['t_i'].max():.3g} ms; rms "
                    f"ln residual {100 * fit.sigma:.2g} % (1 % put in)"})
    return pd.DataFrame(rows)
