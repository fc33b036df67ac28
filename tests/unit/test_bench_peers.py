"""The peers of the speed comparison (viscoimpact.bench.peers) against the independent 30-digit
reference, each at its tightest tolerance; skipped where heyoka or numbalsoda is missing."""

from __future__ import annotations

import numpy as np
import pytest
from mpmath import mp, mpf

from viscoimpact.bench import peers as bp
from viscoimpact.reference import reference_impact

#: (g1, s): the range of the comparison, g1 away from 1 (the peers integrate the unscaled system)
POINTS = [(1.0, 1e-6), (0.5, 1e-3), (2.0, 0.3), (30.0, 10.0), (1e-2, 1e3), (1.0, 1e6)]
#: max relative error in K and tau_i per peer at TIGHTEST (measured: heyoka ~1e-14, DOP853
#: ~1e-14, LSODA ~3e-12, whose tolerance cannot go below ~4e-14)
TOL = {"heyoka": 1e-13, "heyoka_batch": 1e-13, "dop853": 1e-13, "lsoda": 1e-10}
SOLVERS = {"heyoka": bp.solve_heyoka, "heyoka_batch": bp.solve_heyoka_batch,
           "dop853": bp.solve_dop853, "lsoda": bp.solve_lsoda}


@pytest.fixture(scope="module")
def reference():
    g1 = np.array([p[0] for p in POINTS])
    g2 = np.array([p[1] for p in POINTS]) * g1**0.6
    refs = [reference_impact(a, b) for a, b in zip(g1, g2, strict=True)]
    return g1, g2, refs


def _errors(out: dict, refs: list) -> tuple[float, float]:
    with mp.workdps(30):
        eK = max(float(abs(mpf(float(v)) / r["K"] - 1)) for v, r in zip(out["K"], refs,
                                                                        strict=True))
        eT = max(float(abs(mpf(float(v)) / r["tau_i"] - 1)) for v, r in zip(out["tau_i"], refs,
                                                                            strict=True))
    return eK, eT


@pytest.mark.parametrize("name", list(SOLVERS))
def test_peer_agrees_with_reference(name, reference):
    pytest.importorskip(bp.PEERS[name])
    g1, g2, refs = reference
    kwargs = {"lanes": 4} if name == "heyoka_batch" else {}  # 6 points: a padded last group
    out = SOLVERS[name](g1, g2, bp.TIGHTEST[name], **kwargs)
    assert np.all(out["status"] == 0)
    eK, eT = _errors(out, refs)
    assert eK <= TOL[name] and eT <= TOL[name], (name, eK, eT)


def test_heyoka_batch_equals_scalar_order_free(reference):
    """The batch peer returns each point in its own place whatever the sorting by s."""
    pytest.importorskip("heyoka")
    g1, g2, _ = reference
    perm = np.array([3, 0, 5, 1, 4, 2])
    a = bp.solve_heyoka_batch(g1, g2, lanes=4)
    b = bp.solve_heyoka_batch(g1[perm], g2[perm], lanes=4)
    np.testing.assert_allclose(b["K"], a["K"][perm], rtol=1e-13)
    np.testing.assert_allclose(b["tau_i"], a["tau_i"][perm], rtol=1e-13)


def test_peer_available():
    assert bp.peer_available("no_such_package_xyz") is False
    for name, pkg in bp.PEERS.items():
        try:
            __import__(pkg)
            present = True
        except ImportError:
            present = False
        assert bp.peer_available(name) is present


def test_compare_peers_table():
    pytest.importorskip("heyoka")
    ds = bp.compare_peers(n=24, rounds=1, n_ref=3, peers=("heyoka", "heyoka_batch"), lanes=(4,))
    assert set(ds.solver.values) >= {"heyoka scalar", "heyoka batch 4"}
    assert np.all(np.isfinite(ds.us_per_solve)) and np.all(ds.failed == 0)
    assert float(ds.ratio.sel(solver=ds.attrs["ours"])) == 1.0
    assert "us/solve" in bp.format_table(ds)
