"""data/materials.yaml against the paper's text, and the E_d table reader/writer."""

import os
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from viscoimpact import materials as m

PAPER = Path(os.environ.get("VISCOIMPACT_PAPER", "/work/shared/paper/000_d9ec2488d058f905.txt"))


def _norm(text: str) -> str:
    text = re.sub(r"(?<=\d),(?=\d)", ".", text)  # the print uses decimal commas: 1,444
    return " ".join(text.split())


@pytest.fixture(scope="module")
def data():
    return m.load_materials()


@pytest.fixture(scope="module")
def paper_text():
    if not PAPER.exists():
        pytest.skip(f"paper text not found at {PAPER}")
    return _norm(PAPER.read_text(encoding="utf-8"))


def _numbers(v):
    if isinstance(v, dict):
        return list(v.values())
    return v if isinstance(v, list) else [v]


def _printed(x: float, source: str) -> bool:
    """Is x printed in source, as a plain number or as 'm \\cdot 10^{k}'?"""
    for k in range(-6, 10):
        mant = f"{x / 10.0**k:.6g}"
        zeros = "0*" if "." in mant else ""
        tok = re.search(rf"(?<![\d.]){re.escape(mant)}{zeros}(?![\d])", source) is not None
        if k == 0 and tok:
            return True
        power = f"10^{{{k}}}" in source or f"10^{k}" in source
        if k != 0 and power and (tok or mant == "1"):
            return True
    return False


def test_every_source_is_a_verbatim_quote(data, paper_text):
    entries = m.iter_quantities(data)
    assert len(entries) >= 30
    for key, e in entries:
        assert _norm(e["source"]) in paper_text, key


def test_every_value_is_printed_in_its_quote(data):
    for key, e in m.iter_quantities(data):
        src = _norm(e["source"])
        for x in _numbers(e["value"]) + _numbers(e.get("at", [])):
            assert _printed(float(x), src), (key, x)


def test_brief_quantities_present(data):
    q = m.quantity
    assert q(data, "materials.PMMA.sphere_diameter") == pytest.approx(9.8e-3)
    np.testing.assert_allclose(q(data, "materials.PS.sphere_diameter"), [9.85e-3, 8.09e-3])
    assert q(data, "materials.PMMA.shear_modulus_static") == 1.39e9
    assert q(data, "materials.PS.density") == 1.46e3
    np.testing.assert_allclose(q(data, "materials.NR.tensile_modulus_minute"), [0.9e6, 2.9e6])
    assert q(data, "materials.BR.beta_T") == 1.517e-3
    assert q(data, "materials.BR.beta_q") == 0.362
    assert q(data, "materials.PMMA.Ed_fit_law_III") == {"c": 0.0831, "n": 2.2}
    np.testing.assert_allclose(
        q(data, "experiments.southern_thomas_1972.ball_diameters_fig4b"),
        [0.64e-2, 0.87e-2, 1.27e-2, 2.54e-2, 3.81e-2, 5.08e-2])
    assert q(data, "constants.eq13_coefficient") == 1.444
    assert "assumed" not in data  # values the paper does not give are config settings


def _write_yaml(tmp_path, obj):
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(obj), encoding="utf-8")
    return p


@pytest.mark.parametrize("mutate, msg", [
    (lambda d: d["materials"]["PMMA"]["density"].update(value="1.2e3"), "PMMA.density"),
    (lambda d: d["materials"]["PS"]["density"].pop("source"), "missing key 'source'"),
    (lambda d: d["materials"]["BR"]["beta_T"].update(unit="ms"), "unknown unit"),
    (lambda d: d.update(assumed={"nu": {"value": 0.5, "unit": "1", "reason": "x"}}),
     "config section materials"),
    (lambda d: d["materials"]["BR"]["eta_i_reported"].update(at=[2e-3]), "'at'"),
    (lambda d: d.pop("constants"), "constants"),
])
def test_validator_rejects(tmp_path, data, mutate, msg):
    bad = yaml.safe_load(yaml.safe_dump(data))
    mutate(bad)
    with pytest.raises(m.MaterialsError, match=re.escape(msg)):
        m.load_materials(_write_yaml(tmp_path, bad))


def test_csv_is_the_published_fits(data):
    t = m.read_ed_csv()
    assert t.reconstructed.all()
    lo, hi = m.quantity(data, "experiments.okuda_choi_1979.speed_range")
    speeds = np.geomspace(lo, hi, 8)
    for mat, diams in (("PMMA", [9.8]), ("PS", [9.85, 8.09])):
        fit = data["materials"][mat]["Ed_fit_okuda_choi"]["value"]
        for dm in diams:
            s = t.select(mat, dm)
            np.testing.assert_allclose(s.speed_m_s, speeds, rtol=5e-6)
            np.testing.assert_allclose(s.Ed_J_kg, fit["c"] * s.speed_m_s ** fit["n"], rtol=5e-6)
    assert len(t.material) == 24


def test_csv_regenerates_identically(tmp_path):
    p = m.regenerate_okuda_choi_csv(tmp_path / "ed.csv")
    assert p.read_text() == m.OKUDA_CHOI_CSV.read_text()


GOOD_HEADER = "material,diameter_mm,speed_m_s,Ed_J_kg,reconstructed\n"


@pytest.mark.parametrize("body, where", [
    (GOOD_HEADER + "PMMA,9.8,35,abc,false\n", ":2: column 'Ed_J_kg'"),
    (GOOD_HEADER + "PMMA,9.8,35,1,false\nPS,8.09,-4,1,false\n", ":3: column 'speed_m_s'"),
    ("# c\n" + GOOD_HEADER + "PMMA,9.8,35,1,yes\n", ":3: column 'reconstructed'"),
    (GOOD_HEADER + "PMMA,9.8,35\n", ":2: expected 5 fields"),
    (GOOD_HEADER + ",9.8,35,1,true\n", ":2: column 'material'"),
    (GOOD_HEADER + "PMMA,nan,35,1,true\n", ":2: column 'diameter_mm'"),
    ("material,diameter_mm,speed,Ed_J_kg,reconstructed\n", ":1: header"),
    (GOOD_HEADER, "no data rows"),
    ("", "empty file"),
])
def test_reader_rejects_malformed(tmp_path, body, where):
    p = tmp_path / "x.csv"
    p.write_text(body, encoding="utf-8")
    with pytest.raises(m.MaterialsError) as ei:
        m.read_ed_csv(p)
    assert str(p) in str(ei.value)
    assert where in str(ei.value)


def test_reader_accepts_measurements_any_column_order(tmp_path):
    p = tmp_path / "meas.csv"
    p.write_text("Ed_J_kg,material,reconstructed,speed_m_s,diameter_mm\n"
                 "120.5,PMMA,false,40,9.8\n\n# note\n300,PMMA,FALSE,60,9.8\n", encoding="utf-8")
    t = m.read_ed_csv(p)
    np.testing.assert_array_equal(t.Ed_J_kg, [120.5, 300.0])
    np.testing.assert_array_equal(t.speed_m_s, [40.0, 60.0])
    assert not t.reconstructed.any()
