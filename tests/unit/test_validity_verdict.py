"""One verdict per claim: the paper's validity ranges of Eqs. (11) and (12) are judged once
(replication.table.validity_verdicts, stored in results/fig2/asymptote_validity.csv) and the
Fig. 2 caption, the replication table and the README say the same.

The independent reference is the ``digits`` rule applied by hand: a one-digit bound b (0.7,
0.02) is met by a measured edge k when |k - b| < u/2, u the unit of that digit.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from viscoimpact.replication import fig2 as f2
from viscoimpact.replication.captions import fig2_numbers
from viscoimpact.replication.table import (
    VALIDITY_IDS,
    replication_table,
    shipped_paper_numbers,
    validity_rows,
)

README = Path(__file__).resolve().parents[2] / "README.md"


@pytest.fixture(scope="module")
def paper():
    return shipped_paper_numbers()


@pytest.fixture(scope="module")
def ds():
    """What the caption and asymptote_validity read of Fig. 2's dataset: the grid, K on it and
    the solver tolerance (the curve itself is tested in test_fig2.py)."""
    beta = np.geomspace(1e-4, 1e3, 8)
    return xr.Dataset({"K": ("beta", np.linspace(0.999, 1e-9, 8))}, coords={"beta": beta},
                      attrs={"solver_rtol": 1e-15})


def _by_hand(k: float, bound: float) -> str:
    unit = 10.0 ** np.floor(np.log10(bound))  # 0.1 for 0.7, 0.01 for 0.02
    return "agrees" if bound - unit / 2 <= k < bound + unit / 2 else "differs"


def _three_views(ds, validity, paper):
    """The verdict on each asymptote as the CSV, the caption and the table give it."""
    csv = dict(zip(validity["asymptote"], validity["verdict"], strict=True))
    subs = dict(re.findall(r"\.\. \|(\w+)\| replace:: (.*)", fig2_numbers(ds, validity)))
    caption = {"small_beta": subs["verdict11"].split(",")[0],
               "large_beta": subs["verdict12"].split(",")[0]}
    rows = validity_rows(validity, np.array([0.01, 0.08]))
    table = replication_table({i: paper[i] for i in rows}, rows).set_index("id")["verdict"]
    return csv, caption, {a: table[VALIDITY_IDS[a]] for a in csv}


def _validity_with_edges(ds, paper, monkeypatch, b_small, b_large, tolerance):
    """asymptote_validity with the root-finding on the solver replaced by given edges (in
    beta): the edges in K still come from the solver, the verdicts from the code under test."""
    monkeypatch.setattr(f2, "validity_edges", lambda tol, rtol: (b_small, b_large))
    return f2.asymptote_validity(ds, tolerance, paper)


@pytest.mark.parametrize("b_small, b_large, expected", [
    # the edges at tolerance 0.1: Eq. (11) K >= 0.718 (rounds to the printed 0.7), Eq. (12)
    # K <= 3.5e-6
    (0.0317, 22.7, {"small_beta": "agrees", "large_beta": "differs"}),
    # made-up edges: Eq. (11) only for K >= 0.91, Eq. (12) up to K ~ 0.022 (rounds to 0.02)
    (0.009, 0.75, {"small_beta": "differs", "large_beta": "agrees"}),
])
def test_caption_csv_and_table_give_one_verdict(ds, paper, monkeypatch, b_small, b_large,
                                                expected):
    validity = _validity_with_edges(ds, paper, monkeypatch, b_small, b_large, 0.1)
    edges = validity.set_index("asymptote")
    k = {"small_beta": edges.loc["small_beta", "K_min"],
         "large_beta": edges.loc["large_beta", "K_max"]}
    by_hand = {a: _by_hand(k[a], paper[VALIDITY_IDS[a]].value) for a in k}
    assert by_hand == expected, k  # the chosen edges do make the two cases
    csv, caption, table = _three_views(ds, validity, paper)
    assert csv == caption == table == by_hand
    assert set(validity["rule"]) == {"digits"}


def test_table_reads_the_stored_verdict_and_judges_nothing(ds, paper, monkeypatch):
    validity = _validity_with_edges(ds, paper, monkeypatch, 0.0317, 22.7, 0.1)
    flipped = validity.assign(verdict=["differs", "agrees"])
    csv, caption, table = _three_views(ds, flipped, paper)
    assert csv == caption == table == {"small_beta": "differs", "large_beta": "agrees"}


def test_table_refuses_a_csv_without_verdicts():
    old = pd.DataFrame({"asymptote": ["small_beta", "large_beta"], "K_min": [0.7, 0.0],
                        "confirmed": [False, False]})
    with pytest.raises(ValueError, match="no 'verdict' column: rerun fig2_compute"):
        validity_rows(old, np.array([0.01]))


def test_readme_states_the_verdicts_of_the_default_run(ds, paper):
    """The README's finding on the asymptotes quotes the edges and verdicts that
    asymptote_validity gives at config fig2.validity_tolerance = 0.1."""
    validity = f2.asymptote_validity(ds, 0.1, paper).set_index("asymptote")
    text = " ".join(README.read_text(encoding="utf-8").split())
    m = re.search(r"Eq\. \(12\) is within 10 % only for K <= ([0-9.e-]+),.*?\*(\w+)\*.*?"
                  r"Eq\. \(11\) is within 10 % for K >= ([0-9.]+): \*(\w+)\*.*?"
                  r"at K = 0\.7 itself it is off by ([0-9.]+) %", text)
    assert m, "README finding on the validity of Eqs. (11), (12) not found"
    k12, v12, k11, v11, err11 = m.groups()
    small, large = validity.loc["small_beta"], validity.loc["large_beta"]
    assert float(k12) == pytest.approx(large["K_max"], rel=0.05)
    assert float(k11) == pytest.approx(small["K_min"], rel=2e-3)
    assert float(err11) == pytest.approx(100 * small["rel_err_at_paper_bound"], rel=5e-3)
    assert (v11, v12) == (small["verdict"], large["verdict"])
