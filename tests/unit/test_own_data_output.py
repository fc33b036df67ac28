"""What a user of `viscoimpact invert` reads of a restitution-only fit: the figure (no empty
t_i panel, tick labels that do not run into each other, readable parameter names), the console
(each statement once, the CLI's option names, a hint to try the constant law when q ~ 1) and
the pointers to the documentation (a section that exists).

Independent references: the drawn tick labels' boxes from matplotlib's renderer, Eq. (10) at
q = 1 (constant moduli), the headings of docs/own-data.md, the parser's own option strings."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from viscoimpact.cli import _cli_terms, build_parser
from viscoimpact.plots import common
from viscoimpact.plots import restitution_fit as rf
from viscoimpact.replication.captions import identifiability_reason, law_hint

REPO = Path(__file__).resolve().parents[2]


def _fit_dataset(times: bool, fitted_times: bool) -> xr.Dataset:
    X = np.linspace(0.71, 0.755, 7)  # nr_bounces.csv: X within a tenth of a decade
    K = 0.8986 + 0.125 * (X - 0.71)
    t = np.where(times, 6.8e-3, np.nan) * np.ones(7)
    return xr.Dataset(
        {"mass_speed": ("impact", X), "K": ("impact", K), "K_fit": ("impact", K * 1.0001),
         "contact_time": ("impact", t),
         "t_fit": ("impact", (6.7e-3 + 0.01 * (X - 0.71)) if fitted_times else np.full(7, np.nan))},
        attrs={"law": "spectrum", "measurement": "nr_bounces", "parameters": "q, ln_TC25",
               "not_identifiable": "T, C"})


def _overlaps(fig, ax) -> list[tuple[str, str]]:
    renderer = fig.canvas.get_renderer()
    labels = [t for t in ax.get_xticklabels() + ax.get_xticklabels(minor=True)
              if t.get_visible() and t.get_text()]
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in labels]
    return [(a, b) for i, (a, ba) in enumerate(boxes) for b, bb in boxes[i + 1:]
            if ba.overlaps(bb)]


class Drawn:
    """What plot_restitution_fit drew: its axes, title, and per axes the x tick labels shown
    and the pairs of them that overlap (measured on the Agg canvas before it is closed)."""

    def __init__(self, fig):
        fig.canvas.draw()
        self.axes = list(fig.axes)
        self.title = fig.get_suptitle()
        self.overlaps = [_overlaps(fig, ax) for ax in self.axes]
        self.labels = [[t.get_text() for t in ax.get_xticklabels() if t.get_text()]
                       for ax in self.axes]


def _drawn(monkeypatch, ds) -> Drawn:
    out = []
    # every figure is written by common.save_figure (through common.draw_and_save)
    monkeypatch.setattr(common, "save_figure", lambda fig, stem: out.append(Drawn(fig)) or [])
    rf.plot_restitution_fit(ds, "unused")
    return out[0]


def test_restitution_only_fit_draws_no_empty_panel(monkeypatch):
    d = _drawn(monkeypatch, _fit_dataset(times=False, fitted_times=False))
    assert len(d.axes) == 1
    assert "no t_i measured" in d.title
    assert "ln_TC25" not in d.title and "T C^(2/5)" in d.title


@pytest.mark.parametrize("times, fitted", [(True, False), (False, True), (True, True)])
def test_t_i_panel_only_with_something_in_it(monkeypatch, times, fitted):
    d = _drawn(monkeypatch, _fit_dataset(times, fitted))
    assert len(d.axes) == 2
    assert d.axes[1].lines, "the t_i panel is empty"
    assert d.overlaps == [[], []]
    assert all(len(shown) >= 2 for shown in d.labels), d.labels


def test_tick_labels_of_a_narrow_range_do_not_run_together(monkeypatch):
    d = _drawn(monkeypatch, _fit_dataset(times=False, fitted_times=False))
    assert d.overlaps == [[]] and len(d.labels[0]) >= 2
    # a wide range stays logarithmic
    ds = _fit_dataset(times=False, fitted_times=False)
    ds["mass_speed"] = ("impact", np.geomspace(0.05, 5.0, 7))
    d = _drawn(monkeypatch, ds)
    assert d.axes[0].get_xscale() == "log" and d.overlaps == [[]]


def test_readable_parameter_names():
    assert rf.readable_parameters("q, ln_TC25") == "q, T C^(2/5)"
    assert rf.readable_parameters("q, ln_T, ln_C") == "q, T, C"
    assert rf.readable_parameters("ln_P") == "eta_i/G_i^(3/5)"


def test_constant_law_hint_where_eq10_is_constant_moduli():
    # Eq. (10) at q = 1: G_i = C (1 + beta)^0 = C and eta_i = beta G_i t_i = C T: constant
    assert "try law: constant" in law_hint({"law": "spectrum", "q": 0.98, "q_stderr": 0.0091})
    assert "--law constant" in _cli_terms(law_hint({"law": "spectrum", "q": 0.98}))
    assert law_hint({"law": "spectrum", "q": 0.64, "q_stderr": 0.02}) == ""
    assert law_hint({"law": "spectrum", "q": 0.9, "q_stderr": 0.06}) != ""  # 1 within 2 se
    assert law_hint({"law": "constant"}) == ""


def test_cli_messages_name_the_cli_options():
    parser = build_parser()
    options = {o for a in parser._subparsers._group_actions[0].choices["invert"]._actions
               for o in a.option_strings}
    msg = ("give modulus_Pa (the relaxed modulus C), or contact_time_s on at least one row; "
           "try law: constant; invert with model: full (or auto); modulus_kind young")
    out = _cli_terms(msg)
    for option in re.findall(r"--[a-z-]+", out):
        assert option in options, option
    assert "modulus_Pa" not in out and "give --modulus (" in out
    assert "contact_time_s" in out  # a CSV column, not an option: kept
    reason = identifiability_reason({"not_identifiable": "T, C",
                                     "notes": "not identifiable: T, C: the restitution ..."})
    assert reason == "the restitution ..."


def test_documentation_pointers_name_sections_that_exist():
    headings = {m.group(1).strip() for m in re.finditer(r"^#+ (.*)$", (
        REPO / "docs/own-data.md").read_text(encoding="utf-8"), flags=re.M)}
    readme = {m.group(1).strip() for m in re.finditer(r"^#+ (.*)$", (
        REPO / "README.md").read_text(encoding="utf-8"), flags=re.M)}
    texts = [(REPO / "config/config.yaml").read_text(), build_parser()._subparsers
             ._group_actions[0].choices["invert"].format_help()]
    for text in texts:
        flat = " ".join(text.split())
        for section in re.findall(r"README (?:section )?['\"]([^'\"]+)['\"]", flat):
            assert section in readme, f"README has no section {section!r}"
        for section in re.findall(r"docs/own-data\.md, ['\"]([^'\"]+)['\"]", flat):
            assert section in headings, section
    assert "docs/own-data.md" in texts[1].replace("\n", " ")


@pytest.mark.slow  # a restitution-only fit through the CLI (~10-40 s)
def test_invert_console_of_a_bounce_file(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "viscoimpact", "invert", "viscoimpact:examples/nr_bounces.csv",
         "--poisson", "0.5", "--bootstrap", "0", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert out.count("not identifiable") == 1, out
    assert "modulus_Pa" not in out and "--modulus" in out
    assert "--law constant" in out
