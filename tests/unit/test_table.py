"""The replication table: printed-number parsing, the verdict rules, data/paper_numbers.yaml."""

import math
import os
import re
from pathlib import Path

import pytest
import yaml

from viscoimpact import materials as mt
from viscoimpact.replication import table as rp

PAPER = Path(os.environ.get("VISCOIMPACT_PAPER", "/work/shared/paper/000_d9ec2488d058f905.txt"))
NUMBERS = Path(__file__).resolve().parents[2] / "src/viscoimpact/data/paper_numbers.yaml"


def _norm(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def data():
    return mt.load_materials()


@pytest.fixture(scope="module")
def numbers(data):
    return rp.load_paper_numbers(NUMBERS, data)


@pytest.mark.parametrize(("token", "value", "digits", "bare"), [
    ("3,460", 3.46, 4, False), ("11,136", 11.136, 5, False),
    ("1.1 \\cdot 10^3", 1100.0, 2, False), ("2 \\cdot 10^{-5}", 2e-5, 1, False),
    ("2.5 \\cdot 10^4", 2.5e4, 2, False), ("10^{-4}", 1e-4, 1, True), ("10^3", 1e3, 1, True),
    ("50", 50.0, 1, False), ("0.02", 0.02, 1, False), ("0.0831", 0.0831, 3, False),
    ("0.47", 0.47, 2, False), ("1.6", 1.6, 2, False),
])
def test_parse_printed(token, value, digits, bare):
    v, d, b = rp.parse_printed(token)
    assert v == pytest.approx(value, rel=1e-15)
    assert (d, b) == (digits, bare)


def test_parse_printed_rejects_non_numbers():
    with pytest.raises(ValueError, match="not a printed number"):
        rp.parse_printed("about five")


def _num(rule, printed="1", value=None, digits=None, **kw):
    if value is None:
        value, digits, _ = rp.parse_printed(printed)
    return rp.PaperNumber(id="x", quantity="q", rule=rule, printed=printed, value=value,
                          digits=digits or 0, unit="1", source=printed, **kw)


@pytest.mark.parametrize(("printed", "x", "expected"), [
    ("2.7", 2.7485, "agrees"), ("2.7", 2.651, "agrees"), ("2.7", 2.7501, "differs"),
    ("2.7", 2.649, "differs"), ("1.1 \\cdot 10^3", 1115.0, "agrees"),
    ("1.1 \\cdot 10^3", 1151.0, "differs"), ("3,460", 3.46035, "agrees"),
    ("3,460", 3.4606, "differs"), ("50", 54.9, "agrees"), ("50", 44.4, "differs"),
])
def test_digits_rule_is_rounding_at_the_printed_precision(printed, x, expected):
    assert rp.verdict(_num("digits", printed), rp.Reproduced(x)) == expected
    # the same as: the recomputed value rounds to the printed number
    n = _num("digits", printed)
    assert (rp.round_sig(x, n.digits) == pytest.approx(n.value, rel=1e-12)) == (
        expected == "agrees")


def test_digits_rule_on_a_range():
    # NR: eta_i = (4.3-4.9)e-5 s x G; "50" (one digit) is met if any value rounds to 50
    n = _num("digits", "50")
    assert rp.verdict(n, rp.Reproduced(44.5, lo=41.6, hi=47.4)) == "agrees"
    assert rp.verdict(n, rp.Reproduced(43.0, lo=41.6, hi=44.9)) == "differs"


@pytest.mark.parametrize(("x", "expected"), [
    (3.1e3, "agrees"), (3.2e3, "differs"), (320.0, "agrees"), (310.0, "differs"),
    (1.0e3, "agrees"), (-5.0, "differs"),
])
def test_order_rule_is_half_a_decade(x, expected):
    assert rp.verdict(_num("order", "10^3"), rp.Reproduced(x)) == expected
    if x > 0:
        assert (abs(math.log10(x / 1e3)) <= 0.5) == (expected == "agrees")


def test_order_rule_on_a_range():
    n = _num("order", "10^8")
    assert rp.verdict(n, rp.Reproduced(6e7, lo=4.3e7, hi=9e7)) == "agrees"
    assert rp.verdict(n, rp.Reproduced(2e7, lo=1e7, hi=3e7)) == "differs"


@pytest.mark.parametrize(("x", "expected"), [
    (0.0173, "agrees"), (0.0232, "agrees"), (0.0249, "agrees"), (0.026, "differs"),
    (0.0376, "differs"),
])
def test_upper_bound_rule(x, expected):
    # "<= 0.02" at one digit: 0.0232 is printed as 0.02
    assert rp.verdict(_num("upper_bound", "0.02"), rp.Reproduced(x)) == expected


def test_formula_and_misprint_rules():
    f = _num("formula", value=math.pi, digits=0)
    assert rp.verdict(f, rp.Reproduced(math.pi * (1 + 5e-9))) == "agrees"
    assert rp.verdict(f, rp.Reproduced(math.pi * (1 + 5e-8))) == "differs"
    m = _num("misprint", value=0.638, digits=0, printed_formula="1 - q",
             corrected_formula="(1 - q)/q", corrected_value=0.638 / 0.362)
    assert rp.verdict(m, rp.Reproduced(0.638 / 0.362)) == "corrected"
    assert rp.verdict(m, rp.Reproduced(0.638)) == "agrees"
    assert rp.verdict(m, rp.Reproduced(1.0)) == "differs"
    assert rp.verdict(m, rp.Reproduced(float("nan"))) == "differs"


def test_eval_formula_names_checked():
    assert rp.eval_formula("(4/5)**(3/5) * B(2/5, 1/2)") == pytest.approx(3.2180654597, 1e-9)
    assert rp.eval_formula("(1 - q)/q", {"q": 0.5}) == 1.0
    with pytest.raises(ValueError, match="unknown names"):
        rp.eval_formula("__import__('os')")


def test_shipped_numbers_cover_the_required_ids(numbers):
    assert set(rp.REQUIRED_IDS) <= set(numbers)
    assert {n.rule for n in numbers.values()} == set(rp.RULES)


def test_every_sentence_is_a_verbatim_quote_and_holds_its_number(numbers):
    if not PAPER.exists():
        pytest.skip(f"paper text not found at {PAPER}")
    text = _norm(PAPER.read_text(encoding="utf-8"))
    for nid, n in numbers.items():
        assert n.source in text, nid
        assert n.printed in n.source, nid


def test_values_taken_from_materials_yaml(numbers, data):
    assert numbers["BR_G_ratio_2ms"].value == data["materials"]["BR"]["G_over_Ge_reported"][
        "value"][0]
    assert numbers["law_III_coeff"].value == 0.0831
    assert numbers["eq10_exponent"].corrected_value == pytest.approx((1 - 0.362) / 0.362)


def _write(tmp_path, mutate):
    raw = yaml.safe_load(NUMBERS.read_text(encoding="utf-8"))
    mutate(raw)
    p = tmp_path / "numbers.yaml"
    p.write_text(yaml.safe_dump(raw), encoding="utf-8")
    return p


@pytest.mark.parametrize(("mutate", "msg"), [
    (lambda d: d["NR_eta"].update(printed="60"), "NR_eta: printed '60' is 60.0"),
    (lambda d: d["coeff_1444"].update(rule="close"), "coeff_1444: 'rule' must be one of"),
    (lambda d: d["BR_H_slope"].update(source="x"), "BR_H_slope: give exactly one of"),
    (lambda d: d["tau_i_elastic"].update(formula="gamma(2)"), "tau_i_elastic: formula"),
    (lambda d: d["eta_PS"].update(rule="digits"), "eta_PS: a bare power of ten"),
    (lambda d: d["BR_eta_2ms"].update(index=7), "BR_eta_2ms: 'index' must be"),
    (lambda d: d["eq10_exponent"].update(printed="[1 + q]"), "eq10_exponent: 'printed'"),
    (lambda d: d["NR_H"].update(colour="red"), "NR_H: unknown keys"),
    (lambda d: d["NR_H"].update({"from": "materials.NR.H_missing"}), "NR_H: 'from'"),
])
def test_bad_paper_numbers_rejected_naming_file_and_id(tmp_path, data, mutate, msg):
    p = _write(tmp_path, mutate)
    with pytest.raises(mt.MaterialsError, match=re.escape(msg)) as ei:
        rp.load_paper_numbers(p, data)
    assert str(p) in str(ei.value)


def test_table_needs_every_row(numbers):
    with pytest.raises(KeyError, match="no recomputed value"):
        rp.replication_table(numbers, {"coeff_1444": rp.Reproduced(1.444)})


def test_table_columns_and_markdown(numbers):
    rep = {k: rp.Reproduced(n.value if n.rule != "misprint" else n.corrected_value)
           for k, n in numbers.items()}
    df = rp.replication_table(numbers, rep)
    assert list(df.columns) == list(rp.COLUMNS)
    assert set(df["verdict"]) == {"agrees", "corrected"}
    md = rp.to_markdown(df, numbers)
    assert md.count("\n| ") == len(df) + 1
    assert "| coeff_3460 | " in md and "| 3.460 |" in md  # printed precision kept
