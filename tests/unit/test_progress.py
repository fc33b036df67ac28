"""viscoimpact.io.progress (progress lines in a rule's log) and io.write_text."""

from __future__ import annotations

import re

import pytest

from viscoimpact.io import progress, script_log, write_text

LINE = re.compile(r"^solve: (\d+)/(\d+) \((\d+) %\), elapsed .+, about .+ left$")


def test_items_pass_through_and_lines_cover_the_run():
    lines = []
    items = list(range(45))
    assert list(progress(items, lines.append, desc="solve")) == items
    counts = [int(LINE.match(x).group(1)) for x in lines]
    # about 20 lines by default: every ceil(45/20) = 3 items, and the last one
    assert counts == list(range(3, 46, 3))
    assert LINE.match(lines[-1]).group(2, 3) == ("45", "100")


def test_unsized_iterable_reports_its_end():
    lines = []
    assert sum(progress((i for i in range(7)), lines.append, every=3)) == 21
    assert [int(re.match(r"progress: (\d+) done", x).group(1)) for x in lines] == [3, 6, 7]


def test_interval_zero_writes_a_line_per_item():
    lines = []
    list(progress(range(5), lines.append, every=100, interval=0.0))
    assert len(lines) == 5


def test_bad_every_fails_before_any_item():
    with pytest.raises(ValueError, match="every"):
        progress(range(3), print, every=0)


def test_lines_reach_the_rule_log(tmp_path):
    log_path = tmp_path / "logs" / "rule.log"
    with script_log(log_path) as log:
        for _ in progress(range(4), log, every=2, desc="grid"):
            pass
    text = log_path.read_text()
    assert "grid: 2/4 (50 %)" in text and "grid: 4/4 (100 %)" in text


def test_write_text_is_exact_and_leaves_no_temporary(tmp_path):
    path = write_text("a\nb é\n", tmp_path / "sub" / "x.rst")
    assert path.read_bytes() == "a\nb é\n".encode()
    assert [p.name for p in path.parent.iterdir()] == ["x.rst"]


def test_compilation_is_left_out_of_the_estimate(monkeypatch):
    """A solver compiling during the first item (issue 24: "1/6, about 2:42 left", then done
    in 0.05 s): the seconds it compiles are shown and not extrapolated to the other items.
    The compile is simulated (0.5 s counted by the compile clock that numba's events feed,
    as _numba_cache.listen does): a real njit compile of a small function takes 0.05-0.5 s
    depending on the machine's load, too close to the 0.1 s the line shows.  That a real
    compile reaches the clock is test_first_call's."""
    import time

    from viscoimpact import _numba_cache

    clock = {"compiled": 0.0}
    monkeypatch.setattr(_numba_cache, "compile_seconds", lambda: clock["compiled"])

    def item(i):
        if i == 0:
            time.sleep(0.5)
            clock["compiled"] += 0.5
        return i

    lines = []
    list(progress((item(i) for i in range(6)), lines.append, total=6, every=1, desc="solve"))
    first = re.match(r"^solve: 1/6 \(17 %\), elapsed ([\d.]+) s \(([\d.]+) s compiling\), "
                     r"about ([\d.]+) s left$", lines[0])
    assert first, lines[0]
    elapsed, compiling, left = (float(x) for x in first.groups())
    assert compiling == 0.5 and elapsed >= 0.5
    # the items themselves take microseconds: the estimate is the rest (each printed number
    # rounded to 0.1 s), not 5 x the compile (2.5 s)
    assert left <= 5 * max(elapsed - compiling, 0.0) + 0.55
    assert left < 5 * elapsed - 1.0  # extrapolating the compile would give ~5 x elapsed
    assert all(LINE.match(x) for x in lines)
