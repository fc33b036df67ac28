"""viscoimpact.plots.fig2: Fig. 2 drawn to PNG and PDF with reproducible bytes."""

import matplotlib
import numpy as np
import pytest
import xarray as xr

from viscoimpact.plots import fig2 as plotting


def _dataset():
    beta = np.logspace(-4, 3, 40)
    k = 1 / (1 + 11.136 * beta + 30 * beta**2) ** 1.5
    attrs = {"long_name": "restitution coefficient", "units": "1"}
    return xr.Dataset(
        {"K": ("beta", k, attrs),
         "K_small_beta": ("beta", np.where(beta < 0.09, 1 - 11.136 * beta, np.nan), attrs),
         "K_large_beta": ("beta", np.where(beta > 0.5, 0.2 * beta**-3, np.nan), attrs)},
        coords={"beta": ("beta", beta)},
    )


def test_backend_is_agg():
    assert matplotlib.get_backend().lower() == "agg"


@pytest.mark.slow  # Fig. 2 twice, ~7 s: make test, not make test-unit
def test_plot_fig2_writes_png_and_pdf_reproducibly(tmp_path):
    ds = _dataset()
    paths = plotting.plot_fig2(ds, tmp_path / "a" / "fig2")
    assert [p.name for p in paths] == ["fig2.png", "fig2.pdf"]
    png, pdf = (p.read_bytes() for p in paths)
    assert png.startswith(b"\x89PNG") and pdf.startswith(b"%PDF")
    assert b"CreationDate" not in pdf and b"Producer" not in pdf and b"viscoimpact" in pdf
    assert b"Software" not in png
    again = plotting.plot_fig2(ds, tmp_path / "b" / "fig2")
    assert [p.read_bytes() for p in again] == [png, pdf]
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == ["fig2.pdf", "fig2.png"]
