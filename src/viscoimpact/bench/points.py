"""The benchmark's random point sets (no solver: imported by methods and peers alike)."""

from __future__ import annotations

import numpy as np


def log_uniform_s(n: int, s_min: float, s_max: float, seed: int) -> np.ndarray:
    """``n`` values of s spread log-uniformly over [s_min, s_max]: one uniform draw in each of
    ``n`` equal intervals of ``log s`` (stratified, so a small batch still covers the range),
    sorted."""
    rng = np.random.default_rng(seed)
    u = (np.arange(n) + rng.uniform(size=n)) / n
    return np.exp(np.log(s_min) + u * (np.log(s_max) - np.log(s_min)))
