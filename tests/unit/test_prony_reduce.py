"""The reduction of a Prony series to the modes an impact can tell apart
(viscoimpact.prony_reduce): the reduced solve against the Radau reference and against the
full series over the Southern-Thomas balls and speeds, the Gauss rule's invariants (the
merged groups keep their first moments, positive weights inside the group's range), and
the Jacobian of the reduced series against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from viscoimpact.hereditary import Prony, solve_hereditary_reference
from viscoimpact.hereditary_fast import solve_hereditary_fast, solve_hereditary_fast_batch
from viscoimpact.prony_reduce import reduce_prony
from viscoimpact.replication.approx7 import br_material, br_prony
from viscoimpact.scales import sphere_mass

NU = 0.5


@pytest.fixture(scope="module")
def br():
    mat = br_material()
    return mat, br_prony(mat["C"], mat["T"], mat["q"], 1e-9, 1e3, 3, dashpot=True)


def two_peak():
    lam = np.geomspace(1e-6, 1.0, 19)
    G = 1.2e6 * (np.exp(-0.5 * ((np.log10(lam) + 4.5) / 0.3) ** 2)
                 + 0.5 * np.exp(-0.5 * ((np.log10(lam) + 2.0) / 0.3) ** 2))
    return Prony(4.1e5, G, lam)


def scenes(mat):
    d = np.repeat(np.geomspace(0.0064, 0.0508, 6), 6)
    u = np.tile(np.geomspace(0.03, 1.7, 6), 6)
    return sphere_mass(d / 2, mat["rho_steel"]), d / 2, u


@pytest.mark.parametrize("which", ["br", "two_peak"])
@pytest.mark.parametrize("rtol", [1e-6, 1e-8])
def test_reduced_solve_agrees_with_the_full_series(br, which, rtol):
    """36 impacts (balls 0.64-5.08 cm, 0.03-1.7 m/s): the reduced solve within rtol of the
    full series solved tightly (rtol 1e-11, every mode), at rtol 1e-6 and 1e-8 (measured:
    3e-7 and 3e-9; on every mode 3e-7 and 3e-9 too)."""
    mat, prony = br
    p = prony if which == "br" else two_peak()
    M, R, U = scenes(mat)
    full = solve_hereditary_fast_batch(p, M, R, U, NU, rtol=1e-11, reduce=False)
    red = solve_hereditary_fast_batch(p, M, R, U, NU, rtol=rtol, reduce=True)
    assert np.max(np.abs(red.K / full.K - 1)) < rtol
    assert np.max(np.abs(red.t_i / full.t_i - 1)) < rtol
    one = solve_hereditary_fast(p, float(M[7]), float(R[7]), float(U[7]), NU, rtol=rtol)
    assert one.K == red.K[7] and one.t_i == red.t_i[7]


@pytest.mark.slow  # Radau references: make test, not make test-unit
def test_reduced_solve_against_radau(br):
    """The reduced solve of the 37-mode BR series at rtol 1e-6 against the Radau reference
    at rtol 1e-11 (another formulation and method, every mode), two extreme scenes."""
    mat, prony = br
    for d, u in ((0.0064, 1.7), (0.0508, 0.03)):
        M = float(sphere_mass(d / 2, mat["rho_steel"]))
        ref = solve_hereditary_reference(prony, M, d / 2, u, NU, rtol=1e-11, n_steps=200)
        r = solve_hereditary_fast(prony, M, d / 2, u, NU, rtol=1e-6, reduce=True)
        assert abs(r.K / ref.K - 1) < 1e-6 and abs(r.t_i / ref.t_i - 1) < 1e-6


def test_groups_keep_their_moments(br):
    """Gauss rules of positive measures: the fast group keeps sum G lam^(p+1), p < 4, the
    slow one sum G lam^-p, p < 4; weights positive, times inside each group's range."""
    _, prony = br
    t_max = 5e-3
    red, dG, _ = reduce_prony(prony, t_max, 1e-6)
    assert 3 < red.G.size < prony.G.size
    assert np.all(red.G > 0) and np.all(red.lam > 0)
    kept = np.isin(prony.lam, red.lam)
    fast = ~kept & (prony.lam < t_max)
    slow = ~kept & (prony.lam > t_max)
    assert fast.sum() > 2 and slow.sum() > 2
    rf = ~np.isin(red.lam, prony.lam) & (red.lam < t_max)
    rs = ~np.isin(red.lam, prony.lam) & (red.lam > t_max)
    for p in range(4):
        a = np.sum(prony.G[fast] * prony.lam[fast] ** (p + 1))
        b = np.sum(red.G[rf] * red.lam[rf] ** (p + 1))
        assert abs(b / a - 1) < 1e-9
        a = np.sum(prony.G[slow] * prony.lam[slow] ** -p)
        b = np.sum(red.G[rs] * red.lam[rs] ** -p)
        assert abs(b / a - 1) < 1e-9
    assert prony.lam[fast].min() <= red.lam[rf].min() and red.lam[rf].max() <= prony.lam[fast].max()
    assert prony.lam[slow].min() <= red.lam[rs].min() and red.lam[rs].max() <= prony.lam[slow].max()


def test_jacobian_against_finite_differences(br):
    """d(reduced G, lam)/d(G) of reduce_prony against central differences (groups fixed)."""
    _, prony = br
    red, dG, dlam = reduce_prony(prony, 5e-3, 1e-6)
    rng = np.random.default_rng(3)
    for k in rng.choice(prony.G.size, 8, replace=False):
        h = 1e-6 * prony.G[k]
        Gp, Gm = prony.G.copy(), prony.G.copy()
        Gp[k] += h
        Gm[k] -= h
        rp, _, _ = reduce_prony(Prony(prony.g_inf, Gp, prony.lam), 5e-3, 1e-6)
        rm, _, _ = reduce_prony(Prony(prony.g_inf, Gm, prony.lam), 5e-3, 1e-6)
        assert rp.G.size == rm.G.size == red.G.size
        fdG = (rp.G - rm.G) / (2 * h)
        fdl = (rp.lam - rm.lam) / (2 * h)
        assert np.allclose(dG[:, k], fdG, rtol=1e-5, atol=1e-7 * np.abs(dG).max())
        assert np.allclose(dlam[:, k], fdl, rtol=1e-5, atol=1e-7 * np.abs(dlam).max())


def test_bad_window():
    with pytest.raises(ValueError, match="t_max"):
        reduce_prony(two_peak(), -1.0, 1e-6)
    with pytest.raises(ValueError, match="t_min"):
        reduce_prony(two_peak(), 1e-3, 1e-6, t_min=1e-2)
