"""Material readers (issue 22): each format against numbers computed independently of the
reader (the file's own columns, the closed forms of a Prony series and of an Abaqus card), the
real pyvisco example from ../shared when present, and every bad input of the issue."""

from __future__ import annotations

import csv
import math
import os
import warnings
from pathlib import Path

import numpy as np
import pytest

from viscoimpact.hereditary import Prony
from viscoimpact.ladder import Eq10Law
from viscoimpact.loss_tangent import dynamic_moduli
from viscoimpact.material_files import (
    MaterialFileError,
    MaterialFileWarning,
    read_material,
)

DMA = Path(os.environ.get("VISCOIMPACT_DMA", "/work/shared/data/dma"))
MASTER = DMA / "freq_user_master.csv"
RELAX = DMA / "time_user_master.csv"


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _master_text(f, Ep, Epp, names=("f", "E_stor", "E_loss"), units=("Hz", "MPa", "MPa")):
    rows = [",".join(names), ",".join(units)]
    rows += [f"{float(a)!r},{float(b)!r},{float(c)!r}" for a, b, c in zip(f, Ep, Epp, strict=True)]
    return "\n".join(rows) + "\n"


@pytest.mark.skipif(not MASTER.is_file(), reason="pyvisco example not in ../shared")
def test_real_master_curve_shear_and_range():
    m = read_material(MASTER, nu=0.5)
    with MASTER.open(encoding="utf-8-sig") as fh:
        rows = list(csv.reader(fh))
    f0, E0, L0 = (float(x) for x in rows[2])
    # the file's own numbers: omega = 2 pi f, G = E/(2 (1 + nu)) = E/3, MPa -> Pa
    assert m.curve["omega"][0] == pytest.approx(2 * math.pi * f0, rel=1e-15)
    assert m.curve["G_stor"][0] == pytest.approx(E0 * 1e6 / 3, rel=1e-15)
    assert m.curve["G_loss"][0] == pytest.approx(L0 * 1e6 / 3, rel=1e-15)
    assert m.decades == pytest.approx(26.0)  # 1e-12 .. 1e14 Hz
    # the residual recorded is the fit's: recompute it from the series
    gp, gpp = dynamic_moduli(m.law, m.curve["omega"])
    r = np.concatenate([gp / m.curve["G_stor"] - 1, gpp / m.curve["G_loss"] - 1])
    assert m.fit["residual"] == pytest.approx(np.sqrt(np.mean(r * r)), rel=1e-9)
    # shear from nu = 0.3 is E/2.6 of the same data
    m3 = read_material(MASTER, nu=0.3)
    assert m3.curve["G_stor"][0] == pytest.approx(E0 * 1e6 / 2.6, rel=1e-15)


@pytest.mark.skipif(not RELAX.is_file(), reason="pyvisco example not in ../shared")
def test_real_relaxation_curve():
    m = read_material(RELAX, nu=0.5)
    assert m.format == "relaxation"
    G = m.law.modulus(m.curve["t"])
    assert np.sqrt(np.mean((G / m.curve["G_relax"] - 1) ** 2)) == pytest.approx(
        m.fit["residual"], rel=1e-9)
    assert m.fit["residual"] < 0.01  # a smooth monotone curve: fitted to < 1 %


def test_master_curve_of_a_prony_series_is_fitted_back(tmp_path):
    # a 3-mode series with times between the grid's: fitted back to the grid's resolution
    p = Prony(1e6, [2e6, 5e6, 1e7], [1e-4, 1e-2, 1.0])
    f = np.logspace(-3, 5, 81)
    gp, gpp = dynamic_moduli(p, 2 * np.pi * f)
    path = _write(tmp_path / "m.csv", _master_text(f, gp, gpp, ("f", "G_stor", "G_loss"),
                                                   ("Hz", "Pa", "Pa")))
    m = read_material(path)
    assert m.fit["residual"] < 1e-3
    t = np.logspace(-6, 2, 30)
    np.testing.assert_allclose(m.law.modulus(t), p.modulus(t), rtol=2e-3)


def test_prony_csv_pyvisco_layout(tmp_path):
    tau = np.array([1e-4, 1e-2, 1.0])
    alpha = np.array([0.3, 0.2, 0.1])
    E0 = 3000.0  # MPa
    text = "i,tau_i,alpha_i,E_0,E_i\n-,s,-,MPa,MPa\n" + "".join(
        f"{k + 1},{tau[k]},{alpha[k]},{E0},{E0 * alpha[k]}\n" for k in range(3))
    m = read_material(_write(tmp_path / "p.csv", text), nu=0.5)
    assert m.format == "prony"
    t = np.logspace(-6, 2, 9)
    E_t = E0 * 1e6 * (1 - np.sum(alpha * (1 - np.exp(-t[:, None] / tau)), axis=1))
    np.testing.assert_allclose(m.law.modulus(t), E_t / 3, rtol=1e-12)


def test_abaqus_card(tmp_path):
    text = """** a material card
*MATERIAL, NAME=RUBBER
*ELASTIC
 2.4e6, 0.49
*VISCOELASTIC, TIME=PRONY
 0.3, 0.3, 1e-3
 0.2, 0.2, 1e-1
"""
    m = read_material(_write(tmp_path / "rubber.inp", text))
    G0 = 2.4e6 / (2 * 1.49)
    t = np.logspace(-5, 1, 7)
    G_t = G0 * (1 - 0.3 * (1 - np.exp(-t / 1e-3)) - 0.2 * (1 - np.exp(-t / 1e-1)))
    np.testing.assert_allclose(m.law.modulus(t), G_t, rtol=1e-12)
    assert m.nu == 0.49
    # long-term moduli: E is the equilibrium one
    m2 = read_material(_write(tmp_path / "lt.inp", text.replace(
        "*ELASTIC", "*ELASTIC, MODULI=LONG TERM")))
    assert m2.law.g_inf == pytest.approx(G0, rel=1e-14)


def test_law_files(tmp_path):
    m = read_material(_write(tmp_path / "br.yaml", "law: eq10\nT_s: 1.517e-3\nq: 0.362\n"
                                                     "C_Pa: 4.06e5\n"))
    assert m.law == Eq10Law(1.517e-3, 0.362, 4.06e5)
    k = read_material(_write(tmp_path / "kv.yaml", "law: constant\nG_Pa: 1e6\neta_Pa_s: 50\n"))
    gp, gpp = dynamic_moduli(k.law, 1e3)
    assert gp == pytest.approx(1e6, rel=1e-6)  # Kelvin-Voigt: G' = G, G'' = eta omega
    assert gpp == pytest.approx(5e4, rel=1e-5)


# --- bad input: each names file, line and column ----------------------------------------------

F = [0.1, 1.0, 10.0]
EP = [1.0, 2.0, 3.0]
EPP = [0.1, 0.2, 0.3]


@pytest.mark.parametrize("text, where, what", [
    (_master_text([1.0, 0.5, 2.0], EP, EPP), "line 4, column 1 (f)", "increase"),
    (_master_text([1.0, 1.0, 2.0], EP, EPP), "line 4, column 1 (f)", "duplicated"),
    (_master_text([0.0, 1.0, 2.0], EP, EPP), "line 3, column 1 (f)", "> 0"),
    (_master_text(F, [1.0, -2.0, 3.0], EPP), "line 4, column 2 (E_stor)", ">"),
    (_master_text(F, [1.0, math.nan, 3.0], EPP), "line 4, column 2 (E_stor)", "finite"),
    (_master_text(F, EP, [0.1, 0.0, 0.3]), "line 4, column 3 (E_loss)", "> 0"),
    (_master_text(F, EP, EPP, units=("Hz", "psi", "MPa")), "line 2, column 2 (E_stor)",
     "not understood"),
    (_master_text(F, EP, EPP, units=("kHz", "MPa", "MPa")), "line 2, column 1 (f)",
     "not understood"),
    ("f,E_stor,E_loss\n0.1,1,0.1\n1,2,0.2\n", "line 2", "units"),
    ("f,E_stor,E_loss\nHz,MPa,MPa\n0.1,1,x\n", "line 3, column 3 (E_loss)", "not a number"),
])
def test_bad_master(tmp_path, text, where, what):
    path = _write(tmp_path / "bad.csv", text)
    with pytest.raises(MaterialFileError) as ei:
        read_material(path, nu=0.5)
    msg = str(ei.value)
    assert str(path) in msg and where in msg and what in msg


def test_unit_mislabel_warns(tmp_path):
    # MPa values labelled Pa: the column and its values named
    path = _write(tmp_path / "w.csv", _master_text(F, [900.0, 1000.0, 1100.0], [90.0, 95, 99],
                                                   units=("Hz", "Pa", "Pa")))
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        read_material(path, nu=0.5)
    msgs = [str(w.message) for w in rec if w.category is MaterialFileWarning]
    assert len(msgs) == 2
    assert "column 2 (E_stor)" in msgs[0] and "900-1.1e+03 Pa" in msgs[0]
    assert "column 3 (E_loss)" in msgs[1] and "90-99 Pa" in msgs[1]


def test_nu_and_abaqus_checks(tmp_path):
    path = _write(tmp_path / "m.csv", _master_text(F, EP, EPP))
    with pytest.raises(MaterialFileError, match=r"nu .*\[0, 0.5\]"):
        read_material(path, nu=0.7)
    with pytest.raises(MaterialFileError, match="Poisson ratio nu is needed"):
        read_material(path)
    card = "*ELASTIC\n1e6, 0.5\n*VISCOELASTIC, TIME=PRONY\n0.6, 0.6, 1e-3\n0.5, 0.5, 1e-2\n"
    with pytest.raises(MaterialFileError, match=r"line 4, column 1: the g_i sum to 1.1"):
        read_material(_write(tmp_path / "a.inp", card))


def test_nothing_solved_before_the_error(tmp_path, monkeypatch):
    # a bad file never reaches the solver: restitution_from_file fails in the reader
    import viscoimpact.material_files as mf
    import viscoimpact.material_files._impacts as impacts

    def boom(*a, **k):
        raise AssertionError("solved")

    monkeypatch.setattr(impacts, "restitution", boom)
    path = _write(tmp_path / "bad.csv", _master_text([1.0, 0.5, 2.0], EP, EPP))
    with pytest.raises(MaterialFileError), warnings.catch_warnings():
        mf.restitution_from_file(path, 0.005, [0.1], 0.5, rho=7800)


# --- the shipped synthetic master curve: master curve -> Prony -> restitution ------------------


def test_synthetic_master_is_the_eq10_law():
    from viscoimpact.material_files import SYNTHETIC_MASTER, synthetic_master_text
    from viscoimpact.materials import shipped_data

    assert shipped_data(SYNTHETIC_MASTER).read_text(encoding="utf-8") == synthetic_master_text()


def test_eq10_dynamic_moduli_against_its_prony_series():
    # the quadrature of H against the law's own Prony series (8 per decade, a second route)
    from viscoimpact.material_files import SYNTHETIC_LAW, eq10_dynamic_moduli

    w = np.array([10.0, 1e3, 1e5])
    gp, gpp = eq10_dynamic_moduli(SYNTHETIC_LAW, w)
    p = SYNTHETIC_LAW.prony(1e-12, 1e6, per_decade=8)
    gp2, gpp2 = dynamic_moduli(p, w)
    np.testing.assert_allclose(gp, gp2, rtol=1e-4)
    np.testing.assert_allclose(gpp, gpp2, rtol=1e-3)


@pytest.mark.parametrize("d, u", [(0.002, 0.03), (0.01, 0.3), (0.05, 3.0)])
def test_master_curve_round_trip_reproduces_the_full_model(d, u):
    """The shipped master curve, fitted by NNLS, against the full model on the law itself."""
    from viscoimpact.hereditary_fast import solve_hereditary_fast
    from viscoimpact.ladder import approx7_moduli, impact_approx7, prony_of
    from viscoimpact.material_files import SYNTHETIC_LAW, SYNTHETIC_MASTER
    from viscoimpact.materials import shipped_data
    from viscoimpact.scales import sphere_mass

    m = read_material(shipped_data(SYNTHETIC_MASTER), nu=0.5)
    assert m.fit["residual"] < 1e-6  # the file's 7-digit rounding
    M = float(sphere_mass(d / 2, 7800))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the dynamic head at 3 m/s
        t7 = impact_approx7(*approx7_moduli(SYNTHETIC_LAW), M, d / 2, u, 0.5)["t_i"]
    law = solve_hereditary_fast(prony_of(SYNTHETIC_LAW, t7), M, d / 2, u, 0.5, rtol=1e-8)
    fit = solve_hereditary_fast(m.law, M, d / 2, u, 0.5, rtol=1e-8)
    assert fit.K == pytest.approx(law.K, rel=2e-5)  # FULL_BOUND 1e-5 of the law's series
    assert fit.t_i == pytest.approx(law.t_i, rel=1e-5)


def test_impact_outside_the_data_warns_with_numbers(tmp_path):
    # a master curve over 1e3-1e5 Hz; a 50 mm ball at 0.1 m/s rings near 1e2 rad/s
    import viscoimpact.material_files as mf

    p = Prony(1e6, [2e6], [1e-4])
    f = np.logspace(3, 5, 21)
    gp, gpp = dynamic_moduli(p, 2 * np.pi * f)
    path = _write(tmp_path / "m.csv", _master_text(f, gp, gpp, ("f", "G_stor", "G_loss"),
                                                   ("Hz", "Pa", "Pa")))
    with pytest.warns(MaterialFileWarning) as rec:
        rows = mf.restitution_from_file(path, 0.025, [0.1], 0.5, rho=7800)
    msg = str(rec[0].message)
    t_i = rows[0]["t_i_s"]
    lo = 2 * np.pi * f[0]
    off = np.log10(lo / (mf.C_OMEGA / t_i))
    assert f"t_i = {t_i:.3g} s" in msg and f"{off:.2g} decades outside" in msg
    assert f"{lo:.3g}-" in msg


def test_pyvisco_alpha_sum_one_takes_the_slowest_term(tmp_path):
    tau = [1e-3, 1e-1, 1e9]
    alpha = [0.5, 0.3, 0.2]  # sums to 1: pyvisco's rescaled output
    text = "i,tau_i,alpha_i,E_0,E_i\n-,s,-,MPa,MPa\n" + "".join(
        f"{k + 1},{tau[k]},{alpha[k]},3.0,{3.0 * alpha[k]}\n" for k in range(3))
    with pytest.warns(MaterialFileWarning, match=r"tau_i = 1e\+09 s"):
        m = read_material(_write(tmp_path / "p.csv", text), nu=0.5)
    assert m.law.g_inf == pytest.approx(0.2 * 3e6 / 3, rel=1e-12)
    np.testing.assert_allclose(m.law.lam, [1e-3, 1e-1])


@pytest.mark.parametrize("name, text, what", [
    ("r.csv", "t,E_relax\ns,MPa\n1,5\n1,4\n", "line 4, column 1 (t): time 1.0 duplicated"),
    ("r2.csv", "t,E_relax\nmin,MPa\n1,5\n2,4\n", "line 2, column 1 (t): unit 'min'"),
    ("a.inp", "*VISCOELASTIC, TIME=PRONY\n0.1,0.1,1\n", "no *ELASTIC block"),
    ("b.inp", "*ELASTIC\n1e6,0.5\n*VISCOELASTIC, TIME=FREQUENCY DATA\n",
     "line 3: *VISCOELASTIC with TIME='FREQUENCY DATA'"),
    ("c.inp", "*ELASTIC\n1e6,0.5\n*VISCOELASTIC, TIME=PRONY\n0.1,0.1,-1\n",
     "line 4, column 3: tau_i must be finite and > 0"),
    ("l.yaml", "law: eq10\nT_s: 1e-3\nq: 1.5\nC_Pa: 1e5\n", "line 3, column 4: q must"),
    ("l2.yaml", "law: eq10\nT_s: 1e-3\nq: 0.3\nC_Pa: 1e5\nfoo: 1\n", "line 5: unknown key"),
])
def test_bad_other_formats(tmp_path, name, text, what):
    path = _write(tmp_path / name, text)
    with pytest.raises(MaterialFileError) as ei:
        read_material(path, nu=0.5)
    assert str(path) in str(ei.value) and what in str(ei.value)


@pytest.mark.parametrize("special", ["/proc/self/environ", "/dev/zero"])
def test_special_files_are_refused_unread(special):
    if not Path(special).exists():
        pytest.skip(f"no {special}")
    with pytest.raises(MaterialFileError) as ei:
        read_material(special, "master", nu=0.5)
    assert special in str(ei.value) and "=" not in str(ei.value).replace(special, "")
