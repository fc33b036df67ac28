"""The hereditary benchmark's summary and chart, on a small hand-made dataset: the summary picks
the fastest rtol that meets the target and states its ratio to Radau; the chart is written to
PNG and PDF with reproducible bytes.  (The benchmark itself: test_hereditary_fast.py, slow.)"""

import numpy as np
import pytest
import xarray as xr

from viscoimpact.bench.hereditary import hereditary_summary, hereditary_table
from viscoimpact.plots.bench import plot_hereditary_work_precision


def _dataset():
    rt = np.array([1e-4, 1e-6, 1e-8])
    # per series: time (s) and error at each rtol; series 3 never reaches 1e-6
    t = np.array([[1e-3, 2e-3, 4e-3], [2e-3, 3e-3, 5e-3], [1e-3, 2e-3, 3e-3]])
    eK = np.array([[1e-5, 3e-8, 1e-10], [4e-6, 2e-6, 5e-7], [1e-3, 1e-4, 1e-5]])
    et = eK / 2
    a = {"long_name": "x", "units": "1"}
    PR = ("per_decade", "rtol")
    return xr.Dataset(
        {"fast_time": (PR, t, a), "fast_err_K": (PR, eK, a), "fast_err_t_i": (PR, et, a),
         "fast_steps": (PR, np.full_like(t, 10.0), a),
         "radau_time": ("per_decade", np.array([2.0, 3.0, 4.0]), a),
         "radau_err_K": ("per_decade", np.full(3, 1e-10), a),
         "radau_err_t_i": ("per_decade", np.full(3, 1e-10), a),
         "time_ratio": (PR, t / np.array([2.0, 3.0, 4.0])[:, None], a),
         "n_modes": ("per_decade", np.array([13, 37, 61]), a)},
        coords={"per_decade": ("per_decade", [1, 3, 5]), "rtol": ("rtol", rt)},
        attrs={"reference": "Radau rtol 1e-11"},
    )


def test_summary_picks_fastest_setting_meeting_the_target():
    text = hereditary_summary(_dataset(), target_error=1e-6)
    lines = text.splitlines()
    assert "2.00 ms per impact at rtol 1e-06" in lines[1] and "1000x slower" in lines[1]
    assert "5.00 ms per impact at rtol 1e-08" in lines[2] and "600x slower" in lines[2]
    assert "no rtol reaches 1e-06" in lines[3]
    assert hereditary_table(_dataset()) in text
    assert len(hereditary_table(_dataset()).splitlines()) == 1 + 3 * 3


@pytest.mark.slow  # chart twice, ~10 s: make test, not make test-unit
def test_chart_is_written_reproducibly(tmp_path):
    ds = _dataset()
    paths = plot_hereditary_work_precision(ds, tmp_path / "a" / "her")
    assert [p.name for p in paths] == ["her.png", "her.pdf"]
    again = plot_hereditary_work_precision(ds, tmp_path / "b" / "her")
    assert [p.read_bytes() for p in again] == [p.read_bytes() for p in paths]
