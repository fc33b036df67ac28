"""viscoimpact impact --material (issue 22): the CLI prints what the Python API computes for
the same file (restitution_from_file), refuses bad files naming the option, file and line, and
keeps --modulus/--viscosity required without --material."""

from __future__ import annotations

import json

import numpy as np
import pytest

from viscoimpact.cli import main
from viscoimpact.hereditary import Prony
from viscoimpact.hereditary_fast import solve_hereditary_fast
from viscoimpact.loss_tangent import dynamic_moduli
from viscoimpact.material_files import restitution_from_file
from viscoimpact.scales import sphere_mass


def _master(tmp_path):
    p = Prony(2e6, [4e6, 8e6], [1e-5, 1e-3])
    f = np.logspace(0, 7, 50)
    gp, gpp = dynamic_moduli(p, 2 * np.pi * f)
    rows = ["f,G_stor,G_loss", "Hz,Pa,Pa"] + [f"{a!r},{b!r},{c!r}" for a, b, c in
                                                  zip(f.tolist(), gp.tolist(), gpp.tolist(),
                                                      strict=True)]
    path = tmp_path / "m.csv"
    path.write_text("\n".join(rows) + "\n")
    return path, p


def test_impact_material_json_matches_api_and_full_model(tmp_path, capsys):
    path, p = _master(tmp_path)
    args = ["impact", "--material", str(path), "--diameter", "0.01", "--density", "7800",
            "--speed", "0.2", "1.0", "--poisson", "0.5", "--tolerance", "1e-3", "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    api = restitution_from_file(path, 0.005, [0.2, 1.0], 0.5, rho=7800, tol=1e-3)
    for rec, ref in zip(out["impacts"], api, strict=True):
        assert rec["K"] == ref["K"] and rec["level"] == ref["level"]
        assert set(rec) >= {"e", "K", "t_i_s", "energy_lost_J", "tan_delta", "level", "bound"}
    # the series behind the master curve, solved directly: K within the fit's resolution
    M = float(sphere_mass(0.005, 7800))
    h = solve_hereditary_fast(p, M, 0.005, 1.0, 0.5, rtol=1e-8)
    assert out["impacts"][1]["K"] == pytest.approx(h.K, rel=2e-3)
    assert out["impacts"][1]["t_i_s"] == pytest.approx(h.t_i, rel=2e-3)


def test_impact_material_table_and_csv(tmp_path, capsys):
    path, _ = _master(tmp_path)
    base = ["impact", "--material", str(path), "--diameter", "0.01", "--mass", "0.004",
            "--speed-range", "0.1", "1", "--n", "3", "--poisson", "0.5"]
    assert main(base) == 0
    text = capsys.readouterr().out
    assert "rung" in text and "tan d(w_i)" in text
    assert main([*base, "--csv"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("speed_m_s,e,K,t_i_s,energy_lost_J,tan_delta") and len(lines) == 4


def test_impact_material_errors(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("f,G_stor,G_loss\nHz,Pa,Pa\n1,1e6,1e5\n0.5,1e6,1e5\n")
    args = ["impact", "--material", str(bad), "--diameter", "0.01", "--density", "7800",
            "--speed", "1", "--poisson", "0.5"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "argument --material" in err and "line 4, column 1 (f)" in err
    assert main([*args, "--modulus", "1e6"]) == 2
    assert "not with --material" in capsys.readouterr().err
    assert main(["impact", "--diameter", "0.01", "--density", "7800", "--speed", "1",
                 "--poisson", "0.5", "--viscosity", "1"]) == 2
    assert "--modulus" in capsys.readouterr().err
