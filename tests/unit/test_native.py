"""The native kernel of solve_impact (viscoimpact.model.native): the same bits as numba's
kernel, loaded in a fresh process without importing numba, rebuilt when its object is stale
or damaged, and numba's kernel where it is turned off or a call does not finish."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from viscoimpact.model import MAX_STEPS, ORDER, native, solve_impact

SRC = os.path.dirname(os.path.dirname(os.path.abspath(native.__file__)))


def _points(m, seed=3):
    rng = np.random.default_rng(seed)
    g1 = np.exp(rng.uniform(-3.0, 3.0, m))
    s = np.exp(rng.uniform(np.log(1e-6), np.log(1e6), m))
    return g1, s * g1**0.6


def _numba_batch(g1, g2, rtol=1e-15):
    from numba import get_num_threads

    from viscoimpact.model.kernels import _solve_batch

    m = g1.size
    out = [np.empty(m) for _ in range(4)]
    st, stat = np.zeros(m, np.int64), np.zeros(m, np.int64)
    _solve_batch(g1, g2, rtol, ORDER, MAX_STEPS, *out, st, stat, get_num_threads())
    return out, st, stat


@pytest.mark.parametrize("m", [1, 7, 31, 33, 300, 2000])
def test_native_gives_numbas_bits(m):
    """Every output of every point equal, bit for bit, to numba's kernel (sizes across the
    small-batch lanes, one chunk and several chunks on threads)."""
    kern = native.kernel()
    assert kern is not None, native.status()
    g1, g2 = _points(m)
    outs = [np.empty(m) for _ in range(4)]
    st, stat = np.zeros(m, np.int64), np.zeros(m, np.int64)
    assert kern.solve(g1, g2, 1e-15, ORDER, MAX_STEPS, *outs, st, stat)
    ref, rst, rstat = _numba_batch(g1, g2)
    for a, b in zip(outs, ref, strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(st, rst) and np.array_equal(stat, rstat)
    assert np.all(stat == 0)


def _fresh(code, **env):
    e = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", ""), **env}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=e,
                       timeout=600, check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])


FRESH = """
import json, sys
import numpy as np
from viscoimpact import solve_impact
from viscoimpact.model import native
r = solve_impact(np.array([1.0, 2.0, 0.5]), np.array([0.01, 1.0, 30.0]))
print(json.dumps({"K": [float(k) for k in r.K], "numba": "numba" in sys.modules,
                  **{k: v for k, v in native.status().items() if k != "seconds"}}))
"""


def test_a_fresh_process_solves_without_numba():
    """Once the object exists (this process built or loaded it), a new process loads it and
    solves without importing numba, with the same K as this process."""
    assert native.kernel() is not None
    out = _fresh(FRESH)
    assert out["kernel"] == "native" and out["reason"] == "loaded", out
    assert out["numba"] is False
    K = solve_impact(np.array([1.0, 2.0, 0.5]), np.array([0.01, 1.0, 30.0])).K
    assert out["K"] == [float(k) for k in K]


@pytest.mark.slow  # a process importing numba: make test, not make test-unit
def test_turned_off_numba_serves():
    out = _fresh(FRESH, VISCOIMPACT_NATIVE="0")
    assert out["kernel"] == "numba" and "VISCOIMPACT_NATIVE" in out["reason"]
    assert out["numba"] is True
    K = solve_impact(np.array([1.0, 2.0, 0.5]), np.array([0.01, 1.0, 30.0])).K
    assert out["K"] == [float(k) for k in K]


def test_stale_or_damaged_object_is_refused(tmp_path):
    """_read refuses an object of another key and a truncated one; _write leaves no partial
    file behind."""
    path = tmp_path / "solve_impact-k.bin"
    native._write(path, {"key": "k", "symbol": "f"}, b"\x7fELF")
    header, obj = native._read(path, "k")
    assert obj == b"\x7fELF" and header["symbol"] == "f" and header["size"] == 4
    with pytest.raises(ValueError, match="stale or truncated"):
        native._read(path, "other")
    path.write_bytes(path.read_bytes()[:-1] + b"G")  # same size, one byte changed
    with pytest.raises(ValueError, match="damaged"):
        native._read(path, "k")
    path.write_bytes(path.read_bytes()[:-1])
    with pytest.raises(ValueError, match="stale or truncated"):
        native._read(path, "k")
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


@pytest.mark.slow  # a numba build, ~3 s: make test, not make test-unit
def test_damaged_object_is_rebuilt(tmp_path, monkeypatch):
    """A garbled object where the loader looks is built again, stored, and gives numba's
    bits."""
    import llvmlite.binding as llvm

    key = native._key(llvm)
    bad = tmp_path / f"{native._PREFIX}{key}.bin"
    native._write(bad, {"key": key, "symbol": "x"}, b"bad")
    bad.write_bytes(bad.read_bytes()[:-3] + b"BAD")
    monkeypatch.setattr(native._numba_cache, "native_dirs", lambda: [tmp_path])
    monkeypatch.setattr(native._numba_cache, "writable_native_dir", lambda: tmp_path)
    saved = dict(native._state)
    native._state.update(kernel=None, decided=False, seconds=None, path=None, built=False)
    try:
        kern = native.kernel()
        st = native.status()
        assert kern is not None and st["built"] and "unusable" in st["reason"], st
        header, obj = native._read(bad, key)
        assert header["size"] == len(obj) > 1000
        g1, g2 = _points(50)
        outs = [np.empty(50) for _ in range(4)]
        st_, stat = np.zeros(50, np.int64), np.zeros(50, np.int64)
        assert kern.solve(g1, g2, 1e-15, ORDER, MAX_STEPS, *outs, st_, stat)
        assert np.array_equal(outs[2], _numba_batch(g1, g2)[0][2])
    finally:
        native._state.clear()
        native._state.update(saved)


def test_unfinished_call_is_redone_by_numba(monkeypatch):
    """A native call that leaves points unfinished (status -1) falls back to numba's kernel."""
    kern = native.kernel()

    def broken(self, g1, g2, eps, n, max_steps, tau_m, y_m, tau_i, u_end, steps, status):
        status[:] = -1
        tau_i[:] = 0.0
        return False

    g1, g2 = _points(40)
    good = solve_impact(g1, g2)
    monkeypatch.setattr(type(kern), "solve", broken)
    again = solve_impact(g1, g2)
    assert np.array_equal(good.tau_i, again.tau_i) and np.array_equal(good.K, again.K)
