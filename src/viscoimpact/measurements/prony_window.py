"""The window of relaxation times the impacts sense (issue 23 item 3), for
:func:`viscoimpact.measurements.prony_fit.invert_prony`.

Backus-Gilbert style, from the model-resolution matrix ``R = (J^T J + alpha L^T L)^{-1} J^T
J`` of the impacts' rows over all parameters (``G_inf`` and ``eta`` included), not its
diagonal alone: the resolved relaxation modulus is ``G_hat(t) = A(t) . x_true`` with the
averaging kernel ``A(t) = R^T a(t)`` (``a(t)`` the row mapping the weights to G(t)).  The
window is the span of t, around the best time inside the t_i range, where that kernel is a
faithful one: ``|A(t) - a(t)|_1 / |a(t)|_1 <= KERNEL_LEVEL`` (2 %), nearest to the row of a
time within CENTRE_FACTOR (2) of t, and the band of G(t) at most BAND_LEVEL (1.5) times the
data's residual scale; never beyond WINDOW_BEYOND (10) times the t_i range
(:func:`window_criteria`, :func:`_window`).  The former rule (the span where the diagonal
of R is at least half its maximum) counted modes as sensed that were ~90 % prior on a
material whose largest R_kk is 0.19, and could centre the window outside the t_i range.
"""

from __future__ import annotations

import math

import numpy as np

#: the window's rule (:func:`window_criteria`): the averaging kernel of G(t) misses G(t)'s
#: own row by at most KERNEL_LEVEL (L1, relative) ...
KERNEL_LEVEL = 0.02
#: ... its band is at most BAND_LEVEL times the data's residual scale (ln K, ln t_i) ...
BAND_LEVEL = 1.5
#: ... and the kernel looks most like G's row at a time within this factor of t
CENTRE_FACTOR = 2.0
#: the times tried: this factor beyond the t_i range each side (so no window ever reaches
#: further), WINDOW_PER_DECADE of them per decade
WINDOW_BEYOND, WINDOW_PER_DECADE = 10.0, 24


def window_criteria(lam, Rm, t_range, x, cov_x, sd_ln: float) -> dict:
    """The quantities that bound the window the impacts sense, on times ``t`` (s) from
    ``t_range[0] / WINDOW_BEYOND`` to ``t_range[1] * WINDOW_BEYOND``.

    Backus-Gilbert style, from the inversion's own model-resolution matrix ``Rm`` (of the
    scaled parameters ``x`` = grid weights, G_inf, Newtonian mode; G_inf or the Newtonian
    mode held fixed, a zero row and column, counts as resolved): the resolved relaxation
    modulus is ``G_hat(t) = A(t) . x_true`` with the averaging kernel ``A(t) = Rm^T a(t)``,
    ``a(t) = [exp(-t/lam_k), 1, 0]`` the row that maps the weights to G(t).  Returned
    (arrays over ``t``):

    * ``misfit``: ``|A(t) - a(t)|_1 / |a(t)|_1``, the relative bias of G_hat(t) for a flat
      spectrum (bounded by it); the data fix G(t) where it is small;
    * ``centre``: the time ``t'`` whose row ``a(t')`` the kernel is nearest (L1): where the
      resolved G(t) is an average of G about t' rather than t;
    * ``band_ratio``: the relative 1-sd band of G(t) (``cov_x``, the bootstrap) over the
      data's residual scale ``sd_ln``: above 1, G(t) is set less precisely than one impact;
    * ``score``: max(misfit / KERNEL_LEVEL, band_ratio / BAND_LEVEL, |ln(centre/t)| /
      ln CENTRE_FACTOR); t is sensed where score <= 1.
    """
    lam = np.asarray(lam, float)
    n = lam.size
    R = np.array(Rm, float)
    fixed = ~R.any(axis=0) & ~R.any(axis=1)  # G_inf given, or no Newtonian part
    fixed[:n] = False
    R[fixed, fixed] = 1.0
    lo_t, hi_t = (float(v) for v in t_range)
    dec = math.log10(hi_t / lo_t * WINDOW_BEYOND ** 2)
    t = np.geomspace(lo_t / WINDOW_BEYOND, hi_t * WINDOW_BEYOND,
                     int(math.ceil(WINDOW_PER_DECADE * dec)) + 1)
    a = np.concatenate([np.exp(-t[:, None] / lam[None, :]), np.ones((t.size, 1)),
                        np.zeros((t.size, R.shape[0] - n - 1))], axis=1)
    A = a @ R
    misfit = np.abs(A - a).sum(axis=1) / np.abs(a).sum(axis=1)
    centre = t[np.argmin(np.abs(A[:, None, :] - a[None, :, :]).sum(axis=2), axis=1)]
    g = a @ np.asarray(x, float)
    sd = np.sqrt(np.clip(np.einsum("ij,jk,ik->i", a, cov_x, a), 0, None))
    band_ratio = sd / np.abs(g) / sd_ln
    score = np.maximum.reduce([misfit / KERNEL_LEVEL, band_ratio / BAND_LEVEL,
                               np.abs(np.log(centre / t)) / math.log(CENTRE_FACTOR)])
    return {"t": t, "misfit": misfit, "centre": centre, "band_ratio": band_ratio,
            "score": score, "t_range": (lo_t, hi_t)}


def _window(crit: dict) -> tuple[float, float]:
    """The window the impacts sense (s, s): the contiguous span of t around the best-scored
    time inside the t_i range where :func:`window_criteria`'s score is <= 1 (G(t)'s
    averaging kernel within KERNEL_LEVEL of G(t)'s row and centred within CENTRE_FACTOR of t,
    its band within BAND_LEVEL of the data's scatter); edges interpolated in ln t where the
    score crosses 1.  Never beyond WINDOW_BEYOND times the t_i range; when no time in the t_i
    range qualifies, the window is that best time alone (lo = hi)."""
    t, s = crit["t"], crit["score"]
    lo_t, hi_t = crit["t_range"]
    inside = (t >= lo_t * (1 - 1e-12)) & (t <= hi_t * (1 + 1e-12))
    i = int(np.argmin(np.where(inside, s, np.inf)))
    if s[i] > 1:
        return float(t[i]), float(t[i])
    lo = hi = i
    while lo > 0 and s[lo - 1] <= 1:
        lo -= 1
    while hi < t.size - 1 and s[hi + 1] <= 1:
        hi += 1

    def edge(j_in, j_out):
        # ln t where the score, linear in ln t between the two, crosses 1
        f = (1.0 - s[j_in]) / (s[j_out] - s[j_in])
        return float(math.exp(math.log(t[j_in]) + f * math.log(t[j_out] / t[j_in])))

    return (edge(lo, lo - 1) if lo > 0 else float(t[lo]),
            edge(hi, hi + 1) if hi < t.size - 1 else float(t[hi]))
