"""viscoimpact.io: atomic, byte-reproducible NetCDF and CSV writers."""

import json
import signal

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import viscoimpact
from viscoimpact import io


def _dataset():
    beta = np.logspace(-3, 2, 7)
    k = np.exp(-beta)
    return xr.Dataset(
        {"K": ("beta", k, {"long_name": "restitution coefficient", "units": "1"}),
         "K_small_beta": ("beta", np.where(beta < 0.05, 1 - 11.136 * beta, np.nan),
                          {"long_name": "Eq. (11)", "units": "1"})},
        coords={"beta": ("beta", beta, {"long_name": "beta", "units": "1"})},
        attrs={"paper": "test"},
    )


def test_netcdf_round_trip_and_attrs(tmp_path):
    ds = _dataset()
    cfg = {"fig2": {"n_beta": 7, "rtol": 1e-15}}
    path = io.write_netcdf(ds, tmp_path / "sub" / "a.nc", config=cfg)
    back = io.read_netcdf(path)
    xr.testing.assert_equal(back, ds)
    for name in ("K", "K_small_beta", "beta"):
        assert back[name].attrs == ds[name].attrs
    assert back.attrs["package_version"] == viscoimpact.__version__
    assert json.loads(back.attrs["config"]) == cfg
    assert back.attrs["paper"] == "test"
    assert "package_version" not in ds.attrs  # the input is not modified
    assert sorted(p.name for p in path.parent.iterdir()) == ["a.nc"]  # no temp file left


def test_netcdf_bytes_reproducible(tmp_path):
    ds = _dataset()
    a = io.write_netcdf(ds, tmp_path / "a.nc", config={"x": 1})
    b = io.write_netcdf(ds, tmp_path / "other" / "b.nc", config={"x": 1})
    c = io.write_netcdf(ds, tmp_path / "a.nc", config={"x": 1})  # overwrite in place
    assert a.read_bytes() == b.read_bytes() == c.read_bytes()


def test_interrupted_write_leaves_old_file(tmp_path, monkeypatch):
    path = tmp_path / "a.nc"
    io.write_netcdf(_dataset(), path)
    before = path.read_bytes()

    def boom(self, *args, **kwargs):
        raise KeyboardInterrupt  # as if the job were killed mid-write

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(KeyboardInterrupt):
        io.write_netcdf(_dataset(), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["a.nc"]


def test_interrupted_write_leaves_no_file(tmp_path, monkeypatch):
    monkeypatch.setattr(pd.DataFrame, "to_csv", lambda *a, **k: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        io.write_csv(pd.DataFrame({"a": [1]}), tmp_path / "t.csv")
    assert list(tmp_path.iterdir()) == []


def test_csv_round_trip_and_permissions(tmp_path):
    df = pd.DataFrame({"asymptote": ["small_beta", "large_beta"], "K_min": [0.7, np.nan],
                       "confirmed": [True, False]})
    path = io.write_csv(df, tmp_path / "t.csv")
    assert path.read_text().splitlines()[0] == "asymptote,K_min,confirmed"
    pd.testing.assert_frame_equal(pd.read_csv(path), df)
    assert path.stat().st_mode & 0o044  # readable by others, not mkstemp's 0600


def test_script_log_records_exception(tmp_path):
    log = tmp_path / "logs" / "x.log"
    with pytest.raises(RuntimeError), io.script_log(log) as logger:
        logger.info("hello")
        print("to stdout")
        raise RuntimeError("solver failed")
    text = log.read_text()
    assert "hello" in text and "to stdout" in text
    assert "RuntimeError: solver failed" in text


def test_stale_temporary_file_is_removed(tmp_path):
    # a writer killed with SIGKILL leaves its temporary file; the next write of the same path
    # removes it (and only it: another file's temporary stays)
    dest = tmp_path / "table.csv"
    stale = tmp_path / ".table.csv.abcd1234.csv.tmp"
    other = tmp_path / ".other.csv.abcd1234.csv.tmp"
    stale.write_text("half")
    other.write_text("half")
    io.write_csv(pd.DataFrame({"a": [1]}), dest)
    assert sorted(p.name for p in tmp_path.iterdir()) == [other.name, dest.name]


def test_sigterm_in_script_log_cleans_up(tmp_path):
    # SIGTERM inside script_log raises SystemExit: the temporary file is removed, the old
    # output kept, the log says why; outside the block the old handler is back
    dest = tmp_path / "out.csv"
    io.write_csv(pd.DataFrame({"a": [1]}), dest)
    old = dest.read_bytes()
    log = tmp_path / "job.log"
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(SystemExit, match="SIGTERM"):
        with io.script_log(log), io.atomic_path(dest, suffix=".csv") as tmp:
            tmp.write_text("partial")
            signal.raise_signal(signal.SIGTERM)
    assert dest.read_bytes() == old
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []
    assert "SIGTERM" in log.read_text()
    assert signal.getsignal(signal.SIGTERM) == before
