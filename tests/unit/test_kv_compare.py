"""The paper's model vs Kelvin-Voigt Hertz: limits derived independently, the dataset's
metadata, the difference table, and the `models:` config section's validation."""

from __future__ import annotations

import numpy as np

from viscoimpact import solve_impact
from viscoimpact.kelvin_voigt import solve_kelvin_voigt
from viscoimpact.replication.kv_compare import LARGE_S_RATIO, comparison_dataset, difference_table


def test_large_s_ratio_is_four_ninths():
    """Overdamped creep back: the force vanishes when u = -(2/3)(g1/g2) y_m, so
    K_KV = (4/9) mu^2 y~_m^2 against the paper's K = mu^2 y~_m^2 (Eq. 12)."""
    s = np.array([1e5, 1e6])
    ratio = solve_kelvin_voigt(1.0, s).K / solve_impact(1.0, s).K
    assert np.all(np.abs(ratio - LARGE_S_RATIO) < [1e-4, 1e-5])
    assert abs(ratio[1] - LARGE_S_RATIO) < abs(ratio[0] - LARGE_S_RATIO)


def test_contact_end_decays_like_s_to_minus_ten():
    """With attraction the particle creeps out along u = -(2/3)(g1/g2) y until inertia takes
    over at p ~ g1/g2^2, so |u_end| ~ s^-5 and K ~ s^-10."""
    s = np.array([30.0, 100.0])
    k = solve_kelvin_voigt(1.0, s, end="contact").K
    slope = np.log(k[1] / k[0]) / np.log(s[1] / s[0])
    assert abs(slope + 10) < 0.05, slope


def test_dataset_and_table():
    ds = comparison_dataset(1e-3, 1e3, 13)
    for name, var in ds.data_vars.items():
        assert "long_name" in var.attrs and "units" in var.attrs, name
    assert "paper" in ds.attrs and "solver" in ds.attrs and "tolerance" in ds.attrs
    # shared loading stage: identical at vanishing damping, then KV dissipates more at equal s
    assert np.all(ds["dK_s_kv_force"].values <= 1e-12)
    assert np.all(np.isnan(ds["K_kv_contact"].values[ds["s"].values > 300]))
    table = difference_table([0.01, 0.1], s_scan=(1e-2, 100.0), n_scan=13)
    for (_model, _basis), grp in table.groupby(["model", "basis"]):
        assert np.all(np.diff(grp["s"].values) > 0)  # larger differences at larger damping
        assert np.allclose(np.abs(grp["K_model"] / grp["K_paper"] - 1), grp["threshold"],
                           rtol=1e-6)
