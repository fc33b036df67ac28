"""The spectrum from impacts (issue 23): the sensitivities of the full model against central
differences of the Radau reference and of the fast solver at a tight tolerance, the bad-input
messages, and round trips on impacts synthesised by the full model with 1 % noise."""

from __future__ import annotations

import numpy as np
import pytest

from viscoimpact.hereditary import Prony, solve_hereditary_reference
from viscoimpact.hereditary_fast import hereditary_sensitivities, solve_hereditary_fast_batch
from viscoimpact.measurements.prony_fit import (
    SpectrumInversionError,
    check_data,
    grid_for,
    invert_prony,
)
from viscoimpact.scales import sphere_mass

RHO = 7.8e3
SERIES = Prony(1e6, np.array([2e6, 1e6, 5e5]), np.array([1e-5, 1e-4, 1e-3]))
BALL = (float(sphere_mass(0.0127 / 2, RHO)), 0.0127 / 2, 0.5)


def _central(solve, prony, k, h):
    """Central difference of (K, t_i) in G_k (k = -1: g_inf) with step h (Pa)."""
    out = []
    for sgn in (1, -1):
        if k < 0:
            p = Prony(prony.g_inf + sgn * h, prony.G, prony.lam)
        else:
            G = prony.G.copy()
            G[k] += sgn * h
            p = Prony(prony.g_inf, G, prony.lam)
        r = solve(p)
        out.append((r.K, r.t_i))
    return [(a - b) / (2 * h) for a, b in zip(*out, strict=True)]


def _check(s, k, ref, tol):
    got = (s.dK_dG[0, k], s.dt_dG[0, k]) if k >= 0 else (s.dK_dginf[0], s.dt_dginf[0])
    for g, r in zip(got, ref, strict=True):
        assert abs(g / float(np.squeeze(r)) - 1) < tol


def test_sensitivities_against_tight_central_differences():
    s = hereditary_sensitivities(SERIES, *BALL, 0.5)
    for k in (-1, 0, 1, 2):
        ref = _central(lambda p: solve_hereditary_fast_batch(p, *BALL, 0.5, rtol=1e-11),
                       SERIES, k, 1e3)
        _check(s, k, ref, 3e-3)  # forward step 1e-3 g_inf: O(step) error


@pytest.mark.slow
def test_sensitivities_against_radau_reference():
    s = hereditary_sensitivities(SERIES, *BALL, 0.5)
    for k in (-1, 1):
        ref = _central(lambda p: solve_hereditary_reference(p, *BALL, 0.5, rtol=1e-10),
                       SERIES, k, 1e4)
        _check(s, k, ref, 1e-2)


def test_bad_input_messages():
    with pytest.raises(SpectrumInversionError, match=r"one time scale.*ratio 1\.1"):
        check_data(np.array([1e-3, 1.1e-3] * 5), 10)
    with pytest.raises(SpectrumInversionError, match=r"too few impacts.*7 given.*needs at "
                       r"least 8"):
        check_data(np.geomspace(1e-3, 1e-1, 7), 7)
    with pytest.raises(SpectrumInversionError, match=r"does not contain the data's window"):
        grid_for(np.geomspace(1e-3, 1e-2, 10), lam_range=(1e-6, 1e-3))
    with pytest.raises(SpectrumInversionError, match="K alone"):
        invert_prony([0.01] * 8, RHO, np.geomspace(0.1, 1, 8), [0.5] * 8)


def two_peak() -> Prony:
    """A spectrum Eq. (10) cannot represent: two log-normal peaks (1e-4 s and 1e-2 s)."""
    lam = np.geomspace(1e-7, 1e2, 91)
    x = np.log10(lam)
    H = 3e6 * np.exp(-0.5 * ((x + 4) / 0.35) ** 2) + 1e6 * np.exp(-0.5 * ((x + 2) / 0.35) ** 2)
    return Prony(1e6, H * np.log(lam[1] / lam[0]), lam)


def synthesise(truth: Prony, noise=0.01, seed=1):
    d = np.repeat(np.geomspace(0.0064, 0.0508, 6), 6)
    u = np.tile(np.geomspace(0.03, 1.7, 6), 6)
    b = solve_hereditary_fast_batch(truth, sphere_mass(d / 2, RHO), d / 2, u, 0.5, rtol=1e-8)
    rng = np.random.default_rng(seed)
    return (d, u, b.K * np.exp(noise * rng.standard_normal(d.size)),
            b.t_i * np.exp(noise * rng.standard_normal(d.size)))


def relaxation(prony: Prony, t):
    return prony.g_inf + np.sum(prony.G * np.exp(-np.asarray(t)[:, None] / prony.lam), axis=1)


def _round_trip(truth: Prony):
    d, u, K, t = synthesise(truth)
    f = invert_prony(d, RHO, u, K, t, nu=0.5)
    lo, hi = f.window
    assert lo < 0.3 * t.min() and hi > t.max() / 3  # the window brackets the data's scale
    tt = np.geomspace(lo, hi, 9)
    g, sd = f.relaxation(tt)
    gt = relaxation(truth, tt)
    # inside the window: the relaxation modulus within 3 sd of the band and 5 %
    assert np.all(np.abs(g - gt) <= 3 * sd)
    assert np.all(np.abs(g / gt - 1) < 0.05)
    # GCV's penalty leaves residuals at the noise put in (1 %), not below (overfit)
    assert 0.007 < f.sigma < 0.013
    return f


@pytest.mark.slow
def test_round_trip_two_peak_spectrum():
    _round_trip(two_peak())


@pytest.mark.slow
def test_round_trip_broad_prony_series():
    from viscoimpact.replication.approx7 import br_material, br_prony

    mat = br_material()
    _round_trip(br_prony(mat["C"], mat["T"], mat["q"], 1e-9, 1e3, 4, dashpot=False))


@pytest.mark.slow
def test_written_spectrum_reads_back_for_restitution(tmp_path):
    import viscoimpact
    from viscoimpact.io import write_netcdf
    from viscoimpact.measurements.prony_fit import prony_dataset

    d, u, K, t = synthesise(two_peak())
    f = invert_prony(d, RHO, u, K, t, nu=0.5, alpha=1e-4)
    path = write_netcdf(prony_dataset(f), tmp_path / "spectrum.nc")
    p = viscoimpact.read_prony(path)
    ref = f.prony()
    assert np.array_equal(p.G, ref.G) and np.array_equal(p.lam, ref.lam)
    r = viscoimpact.restitution(p, *BALL, 0.5)
    # the ladder (any level) against the full model on the same series
    b = solve_hereditary_fast_batch(p, *BALL, 0.5, rtol=1e-8)
    assert abs(r.K / float(b.K) - 1) < 0.05
    bad = write_netcdf(prony_dataset(f).drop_vars("G"), tmp_path / "bad.nc")
    with pytest.raises(ValueError, match="not a Prony spectrum.*missing G"):
        viscoimpact.read_prony(bad)


def _cli(capsys, *argv):
    from viscoimpact.cli import main

    try:
        rc = main(list(argv))
    except SystemExit as e:
        rc = e.code
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.mark.slow
def test_cli_law_prony_writes_a_spectrum_read_prony_reads(capsys, tmp_path):
    import viscoimpact

    rc, out, err = _cli(capsys, "invert", "viscoimpact:examples/br_synthetic.csv", "--poisson",
                        "0.5", "--law", "prony", "--out", str(tmp_path))
    assert rc == 0, err
    assert "the impacts sense relaxation times" in out
    p = viscoimpact.read_prony(tmp_path / "spectrum_prony.nc")
    assert p.G.size > 20 and p.g_inf > 0
    assert (tmp_path / "spectrum_prony.png").exists()


def test_cli_law_prony_bad_input_writes_nothing(capsys, tmp_path):
    csv = tmp_path / "one_scale.csv"
    csv.write_text("ball_diameter_m,ball_density_kg_m3,speed_m_s,contact_time_s,K\n"
                   + "".join(f"0.0127,7800,{0.5 + 0.01 * i},0.001{i},0.5\n" for i in range(8)))
    out_dir = tmp_path / "out"
    rc, _, err = _cli(capsys, "invert", str(csv), "--poisson", "0.5", "--law", "prony",
                      "--out", str(out_dir))
    assert rc == 2 and "one time scale" in err and "ratio" in err
    assert not out_dir.exists()


def dynamic_moduli(prony: Prony, omega):
    """G'(omega), G''(omega) of a Prony series (closed form)."""
    wl = np.asarray(omega)[:, None] * prony.lam[None, :]
    return (prony.g_inf + np.sum(prony.G * wl**2 / (1 + wl**2), axis=1),
            np.sum(prony.G * wl / (1 + wl**2), axis=1))


@pytest.mark.slow
def test_joint_inversion_with_a_master_curve_recovers_beyond_the_impacts_window():
    truth = two_peak()
    d, u, K, t = synthesise(truth)
    om = np.geomspace(1e-1, 1e5, 25)
    Gs, Gl = dynamic_moduli(truth, om)
    rng = np.random.default_rng(5)
    dma = {"omega": om, "G_stor": Gs * np.exp(0.01 * rng.standard_normal(om.size)),
           "G_loss": Gl * np.exp(0.01 * rng.standard_normal(om.size))}
    f = invert_prony(d, RHO, u, K, t, nu=0.5, dma=dma)
    tt = np.geomspace(1e-5, 3, 12)  # the impacts alone sense ~3e-5-1e-2 s
    g, sd = f.relaxation(tt)
    gt = relaxation(truth, tt)
    assert np.all(np.abs(g / gt - 1) < 0.02)
    assert np.all(np.abs(g - gt) <= 3 * sd)
    assert 0.005 < np.sqrt(np.mean(f.info["dma_residuals"] ** 2)) < 0.015  # the 1 % put in
    # the window is the impacts': not widened by the master curve
    assert f.window[1] < 0.1


def test_measurement_entry_law_prony_checked_before_any_job(tmp_path):
    from viscoimpact.measurements.entries import check_entries
    from viscoimpact.measurements.read import MeasurementsError

    csv = tmp_path / "one_scale.csv"
    csv.write_text("ball_diameter_m,ball_density_kg_m3,speed_m_s,contact_time_s,K\n"
                   + "".join(f"0.0127,7800,{0.5 + 0.01 * i},0.001{i},0.5\n" for i in range(8)))
    e = {"name": "x", "file": str(csv), "poisson_ratio": 0.5, "law": "prony",
         "model": "auto", "model_tolerance": 0.01}
    with pytest.raises(MeasurementsError, match=r"measurements\[0\] \(x\).*one time scale"):
        check_entries([e])
    no_t = tmp_path / "no_times.csv"
    no_t.write_text("ball_diameter_m,ball_density_kg_m3,speed_m_s,K\n"
                    + "".join(f"0.0127,7800,{0.1 * (i + 1)},0.5\n" for i in range(8)))
    with pytest.raises(MeasurementsError, match="8 of 8 rows have no contact time"):
        check_entries([{**e, "file": str(no_t)}])
    good = tmp_path / "good.csv"
    d, u, K, t = synthesise(two_peak())
    good.write_text("ball_diameter_m,ball_density_kg_m3,speed_m_s,contact_time_s,K\n" + "".join(
        f"{a},7800,{b},{c},{k}\n" for a, b, c, k in zip(d, u, t, K, strict=True)))
    assert check_entries([{**e, "file": str(good)}])[0]["inversion"] == "prony"


def test_law_misfit_message_against_the_scatter_of_repeats():
    from viscoimpact.measurements.prony_fit import law_misfit_message

    rng = np.random.default_rng(3)
    d = np.repeat([0.01, 0.02, 0.04], 4)
    u = np.tile([0.5, 0.5, 1.0, 1.0], 3)
    noise = 0.01 * rng.standard_normal((2, d.size))
    # a systematic misfit of 10 % by ball, 1 % scatter in the repeats: 10x the scatter
    sysK = np.repeat([0.1, -0.1, 0.1], 4)
    msg = law_misfit_message(d, u, sysK + noise[0], noise[1], 0.08)
    assert msg is not None and "--law prony" in msg and "times the scatter" in msg
    assert law_misfit_message(d, u, noise[0], noise[1], 0.012) is None
    # no repeats: the absolute bound
    d1, u1 = np.geomspace(0.01, 0.05, 6), np.geomspace(0.1, 1, 6)
    assert "above 0.1" in law_misfit_message(d1, u1, np.zeros(6) + 0.2, np.zeros(6), 0.2)
    assert law_misfit_message(d1, u1, np.zeros(6), np.zeros(6), 0.05) is None


@pytest.mark.parametrize(("gcv", "i"), [
    ([3.0, 2.0, 1.0, 2.0, 3.0], 2),  # a strict interior minimum: itself
    ([1.0, 1.0, 1.0, 2.0, 3.0], 2),  # flat where the penalty is inactive: the flat run's end
    ([2.0, 1.0, 1.0 + 5e-4, 1.2, 1.0 + 5e-4], 2),  # within GCV_FLAT, but only the run up
])
def test_gcv_choice_takes_the_smoothest_of_the_equal_values(gcv, i):
    """Worked out by hand: the largest alpha of the run up from V's minimum within GCV_FLAT."""
    from viscoimpact.measurements.prony_fit import GCV_FLAT, _gcv_choice

    assert GCV_FLAT == 1e-3
    assert _gcv_choice(np.array(gcv)) == i


@pytest.mark.slow
def test_the_fit_does_not_depend_on_the_jacobians_route(monkeypatch):
    """The inversion's fixed point is the penalised optimum (where J^T r + alpha L^T L x
    meets the bounds), whatever Jacobian leads there: at a fixed alpha the exact tangent and
    the forward differences (~1e-3 off) give the same spectrum and residuals to 1e-4 (found
    1e-5), on data with 8 % scatter (the stand-in BR data's residuals), where a wrong
    Jacobian's fixed point would be off by (J_wrong - J)^T r."""
    import functools

    import viscoimpact.measurements.prony_fit as pf

    d, u, K, t = synthesise(two_peak(), noise=0.08)
    fits = {}
    for method in ("tangent", "difference"):
        monkeypatch.setattr(pf, "hereditary_sensitivities",
                            functools.partial(hereditary_sensitivities, method=method))
        fits[method] = pf.invert_prony(d, RHO, u, K, t, nu=0.5, alpha=1e-2, per_decade=4)
    a, b = fits["tangent"], fits["difference"]
    tt = np.geomspace(*a.window, 9)
    ga, gb = a.relaxation(tt)[0], b.relaxation(tt)[0]
    assert np.max(np.abs(ga / gb - 1)) < 1e-4
    assert np.max(np.abs(a.residuals - b.residuals)) < 1e-4
