"""The adequacy chart's data (replication.adequacy7) on a small grid: every variable labelled,
the BR finding (7 off by far more than 10 % at the paper's balls and speeds), the bound above
the error wherever it claims adequacy, and the chart written reproducibly."""

import numpy as np
import pytest

from viscoimpact.plots.models import plot_adequacy
from viscoimpact.replication.adequacy7 import adequacy_dataset

pytestmark = pytest.mark.slow  # ~100 full-model impacts and their (7) solutions


@pytest.fixture(scope="module")
def ds():
    return adequacy_dataset(n_d=3, n_u=3, n_r=7, qs=(0.2, 0.8))


def test_dataset(ds):
    for name in list(ds.data_vars) + list(ds.coords):
        assert {"long_name", "units"} <= set(ds[name].attrs), name
    # the middle ball (1.7 cm) at the middle speed (0.3 m/s): inside the paper's range
    assert float(ds["err_br"][1, 1]) > 0.1
    for e, b in ((ds["err_br"], ds["bound_br"]), (ds["err_breadth"], ds["bound_breadth"])):
        claimed = b.values < 0.3
        assert np.all(e.values[claimed] <= b.values[claimed])
    one = ds["err_breadth"].sel(spectrum="one mode").values
    assert one.min() < 1e-3 and one.max() > 0.1  # exact at the ends, off near t_i ~ lambda


def test_chart_is_reproducible(ds, tmp_path):
    a = plot_adequacy(ds, tmp_path / "a" / "x")
    b = plot_adequacy(ds, tmp_path / "b" / "x")
    assert [p.read_bytes() for p in a] == [p.read_bytes() for p in b]
