"""The window the impacts sense (measurements.prony_window.window_criteria, _window) on
resolution matrices whose averaging kernels are known in closed form: a perfect resolution
(the whole span tried, never beyond WINDOW_BEYOND times the t_i range), and one that resolves
only the modes of a band of relaxation times (kernel misfit by hand, window edges by bisection
on that closed form)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from viscoimpact.measurements.prony_window import (
    BAND_LEVEL,
    KERNEL_LEVEL,
    WINDOW_BEYOND,
    _window,
    window_criteria,
)

LAM = np.geomspace(1e-6, 10.0, 43)
T_RANGE = (1e-4, 1e-2)
N = LAM.size


def _criteria(R, cov=None, sd_ln=0.01):
    x = np.concatenate([np.full(N, 0.02), [0.5, 0.0]])
    cov = np.zeros((N + 2, N + 2)) if cov is None else cov
    return window_criteria(LAM, R, T_RANGE, x, cov, sd_ln)


@pytest.mark.parametrize("fixed_ginf", [False, True])
def test_perfect_resolution_gives_the_whole_span_and_no_more(fixed_ginf):
    R = np.eye(N + 2)
    if fixed_ginf:  # a parameter held fixed has a zero row and column: it counts as known
        R[N, N] = 0.0
    c = _criteria(R)
    assert np.all(c["misfit"] == 0) and np.allclose(c["centre"], c["t"])
    lo, hi = _window(c)
    assert lo == pytest.approx(T_RANGE[0] / WINDOW_BEYOND, rel=1e-12)
    assert hi == pytest.approx(T_RANGE[1] * WINDOW_BEYOND, rel=1e-12)


def _band_only(l1, l2):
    """Resolution that keeps the weights with l1 <= lam <= l2, merges the slower ones into
    G_inf (an impact sees them as elastic) and zeroes the faster ones: the kernel misfit is
    (sum_slow (1 - exp(-t/lam)) + sum_fast exp(-t/lam)) / (sum_all exp(-t/lam) + 1)."""
    keep = (LAM >= l1) & (LAM <= l2)
    R = np.diag(np.concatenate([keep, [True, True]]).astype(float))
    R[N, np.flatnonzero(LAM > l2)] = 1.0
    return R, keep, LAM > l2


def _misfit_by_hand(t, keep, slow):
    e = np.exp(-t / LAM)
    return ((1 - e[slow]).sum() + e[~keep & ~slow].sum()) / (e.sum() + 1.0)


def _crossing(f, a, b):
    """The root of f(ln t) = 0 between t = a and t = b, by bisection."""
    la, lb = math.log(a), math.log(b)
    for _ in range(200):
        m = 0.5 * (la + lb)
        if (f(m) > 0) == (f(la) > 0):
            la = m
        else:
            lb = m
    return math.exp(0.5 * (la + lb))


def test_kernel_misfit_and_edges_of_a_band_limited_resolution():
    R, keep, slow = _band_only(3e-5, 3e-2)
    c = _criteria(R)
    ref = np.array([_misfit_by_hand(t, keep, slow) for t in c["t"]])
    np.testing.assert_allclose(c["misfit"], ref, rtol=1e-12, atol=1e-15)
    lo, hi = _window(c)
    # the edges where the closed-form misfit crosses KERNEL_LEVEL (the band is zero here),
    # to the spacing of the times tried (the code interpolates the score linearly in ln t)
    g = (lambda lt: _misfit_by_hand(math.exp(lt), keep, slow) - KERNEL_LEVEL)  # noqa: E731
    tt = c["t"]
    assert g(math.log(1e-3)) < 0  # the middle of the t_i range is sensed
    lo_ref = _crossing(g, tt[0], 1e-3)
    hi_ref = _crossing(g, 1e-3, tt[-1])
    step = math.log(tt[1] / tt[0])
    assert abs(math.log(lo / lo_ref)) < 0.2 * step
    assert abs(math.log(hi / hi_ref)) < 0.2 * step
    # a slow edge well short of the slowest resolved mode (3e-2 s): G(t) there already
    # needs the modes beyond, merged into G_inf
    assert T_RANGE[0] / WINDOW_BEYOND < lo < T_RANGE[0] and hi < 1e-2


def test_band_wider_than_the_data_scatter_bounds_the_window():
    # perfect kernels, but G(t)'s band grows with t past the t_i range: the window ends where
    # the relative band reaches BAND_LEVEL times the residual scale
    R = np.eye(N + 2)
    sd_ln = 0.01
    c0 = _criteria(R)
    t = c0["t"]
    # a variance on G_inf alone: sd(G)/G = s / G(t), G(t) = 0.02 sum exp(-t/lam) + 0.5,
    # which falls with t; s set so that the band reaches BAND_LEVEL sd_ln at t = 3 ms
    G = (lambda tt: 0.02 * np.exp(-np.asarray(tt)[..., None] / LAM).sum(axis=-1) + 0.5)  # noqa: E731
    s = BAND_LEVEL * sd_ln * float(G(3e-3))
    cov = np.zeros((N + 2, N + 2))
    cov[N, N] = s ** 2
    c = _criteria(R, cov, sd_ln)
    np.testing.assert_allclose(c["band_ratio"], s / G(t) / sd_ln, rtol=1e-12)
    lo, hi = _window(c)
    assert abs(math.log(hi / 3e-3)) < 0.2 * math.log(t[1] / t[0])
    assert lo == pytest.approx(t[0], rel=1e-12)


def test_nothing_sensed_gives_a_window_of_one_time():
    R = np.zeros((N + 2, N + 2))  # every weight the prior's: (no fixed parameter here)
    R[N + 1, N + 1] = 1.0
    R[N, :N] = 1.0 / N  # G_inf's estimate an average of the weights: nothing resolved
    c = _criteria(R)
    lo, hi = _window(c)
    assert lo == hi and T_RANGE[0] <= lo <= T_RANGE[1]
