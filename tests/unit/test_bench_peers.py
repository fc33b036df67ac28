"""The peers of the speed comparison (viscoimpact.bench.peers) against the independent 30-digit
reference, each at its tightest tolerance; skipped where heyoka or numbalsoda is missing."""

from __future__ import annotations

import numpy as np
import pytest
from mpmath import mp, mpf

from viscoimpact.bench import peers as bp
from viscoimpact.reference import reference_impact

# the peers' JIT compiles (heyoka, numbalsoda) take ~30 s: make test, not make test-unit
pytestmark = pytest.mark.slow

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


#: numbalsoda's kernels take ~60 s of numba compilation in a fresh process
SLOW = pytest.mark.slow


@pytest.mark.parametrize("name", [pytest.param(n, marks=SLOW) if bp.PEERS[n] == "numbalsoda"
                                  else n for n in SOLVERS])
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


@pytest.fixture(scope="module")
def wp_reference():
    from viscoimpact.bench.reference_set import reference_dataset, reference_subset

    ref = reference_dataset({"work_precision": np.array([1e-4, 0.05, 3.0, 1e4])}, dps=25)
    return reference_subset(ref, "work_precision")


@pytest.mark.parametrize("method", ["heyoka", "heyoka_batch",
                                    pytest.param("numbalsoda_lsoda", marks=SLOW),
                                    pytest.param("numbalsoda_dop853", marks=SLOW)])
def test_peer_rows_of_work_precision(method, wp_reference):
    """A peer in the work-precision run: its errors against the independent reference fall
    with its tolerance to what test_peer_agrees_with_reference asserts, it is timed, and the
    summary names it with the ratio ours / best peer."""
    from viscoimpact.bench.methods import PEER_METHODS, peer_method_available
    from viscoimpact.bench.summary import _peer_lines
    from viscoimpact.bench.work_precision import work_precision

    if not peer_method_available(method):
        pytest.skip(f"{PEER_METHODS[method]} peer not installed")
    tight = bp.TIGHTEST[PEER_METHODS[method]]
    settings = {"taylor": [1e-8, 1e-15], method: [1e-6, tight]}
    ds = work_precision(wp_reference, settings, ["taylor", method], {}, repeats=1,
                        vector_n=4)
    i = list(ds.method.values).index(method)
    loose, tightest = ds["max_err_K"].values[i, :2]
    assert tightest <= TOL[PEER_METHODS[method]] < loose or tightest <= 1e-13, (loose, tightest)
    assert tightest < loose
    assert np.all(ds["n_fail"].values[i] == 0)
    assert np.all(ds["time_per_solve"].values[i] > 0)
    text = "\n".join(_peer_lines(ds, list(ds.method.values), 0, 1e-5))
    assert method in text and "ours/best peer" in text


def test_peer_below_its_tightest_is_refused():
    from viscoimpact.bench.methods import run_method

    pytest.importorskip("numbalsoda")
    with pytest.raises(ValueError, match="numbalsoda_lsoda.*tightest"):
        run_method("numbalsoda_lsoda", 1e-16, [1.0], [0.1])


@pytest.mark.parametrize("name", ["heyoka", "heyoka_batch"])
def test_heyoka_reused_after_a_late_event_still_stops(name):
    """An integrator reused for a new point after one whose event came late (s = 6.7e3 at tol
    1e-6) must still stop at the new point's event: the event cooldown is reset with the time
    (it was not, and the next solve ran on to the end of time: a hang, in a subprocess here)."""
    pytest.importorskip("heyoka")
    code = ("import sys; sys.path.insert(0, sys.argv[1])\n"
            "from viscoimpact.bench import peers\n"
            "from viscoimpact.bench.methods import paper_coefficients\n"
            f"solve = peers.solve_{name}\n"
            "for s in (6.66e3, 1e-4):\n"
            "    g1, g2 = paper_coefficients([s])\n"
            "    r = solve(g1, g2, 1e-6)\n"
            "    print(float(r['K'][0]), int(r['status'][0]))\n")
    import subprocess
    import sys
    from pathlib import Path

    src = Path(__file__).resolve().parents[2] / "src"
    try:
        out = subprocess.run([sys.executable, "-c", code, str(src)], capture_output=True,
                             text=True, timeout=120)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{name}: the second solve did not stop")
    assert out.returncode == 0, out.stderr[-2000:]
    k2, st2 = out.stdout.split("\n")[1].split()
    assert int(st2) == 0 and 0.99 < float(k2) < 1.0  # s = 1e-4: all but elastic
