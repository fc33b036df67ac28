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


def test_compilation_is_left_out_of_the_estimate():
    """A solver compiling during the first item (issue 24: "1/6, about 2:42 left", then done
    in 0.05 s): the seconds it compiles are shown and not extrapolated to the other items."""
    from numba import njit

    from viscoimpact import _numba_cache

    _numba_cache.listen()

    @njit  # not cached: compiles in this process, on its first call
    def poly(x):
        s = 0.0
        for k in range(20):
            s = s * x + k
        return s

    def item(i):
        if i == 0:
            poly(0.5)
        return i

    lines = []
    list(progress((item(i) for i in range(6)), lines.append, total=6, every=1, desc="solve"))
    first = re.match(r"^solve: 1/6 \(17 %\), elapsed ([\d.]+) s \(([\d.]+) s compiling\), "
                     r"about ([\d.]+) s left$", lines[0])
    assert first, lines[0]
    elapsed, compiling, left = (float(x) for x in first.groups())
    assert compiling >= 0.1 and compiling <= elapsed + 0.05
    # the items themselves take microseconds: the estimate is the rest, not 5 x the compile
    # (each printed number is rounded to 0.1 s: 0.05 s on elapsed and compiling, times 5
    # items, and 0.05 s on left)
    assert left <= 5 * max(elapsed - compiling, 0.0) + 0.55
    if compiling >= 0.2:
        assert left < 5 * elapsed - 0.5
    assert all(LINE.match(x) for x in lines)
