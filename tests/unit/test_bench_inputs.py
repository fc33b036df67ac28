"""The peers of the speed comparison (viscoimpact.bench.peers) check g1 and g2 as the solver
does (viscoimpact.checks.bounded): before any work or import of the peer's package, with a
message naming the argument, the rule and the offending value (and its index in an array)."""

from __future__ import annotations

import numpy as np
import pytest

from viscoimpact.bench import peers


@pytest.mark.parametrize("solve", [peers.solve_heyoka, peers.solve_heyoka_batch,
                                   peers.solve_lsoda, peers.solve_dop853])
@pytest.mark.parametrize(("g1", "g2", "match"), [
    (0.0, 1.0, r"^g1 must be finite and > 0; got 0\.0$"),
    (1.0, -1.0, r"^g2 must be finite and >= 0; got -1\.0$"),
    (np.nan, 1.0, r"^g1 must be finite and > 0; got nan$"),
    ([1.0, 2.0], [1.0, np.inf], r"^g2 must be finite and >= 0; got inf at index \(1,\)$"),
    ("1", 1.0, r"^g1 must be a real number or an array of real numbers; got '1'$"),
    (1.0, 1.0 + 1j, r"^g2 must be a real number .* complex"),
])
def test_peers_refuse_bad_coefficients(solve, g1, g2, match):
    with pytest.raises(ValueError, match=match):
        solve(g1, g2, 1e-8)


def test_peers_broadcast_the_coefficients():
    f1, f2, shape = peers._arrays([[1.0], [2.0]], [0.0, 0.5, 1.0])
    assert shape == (2, 3)
    assert f1.tolist() == [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]
    assert f2.tolist() == [0.0, 0.5, 1.0] * 2
