"""Fig. 1 data: the contact radius through the impact, against Hertz's symmetric solution."""

import numpy as np

from viscoimpact.replication.fig1 import contact_radius_dataset


def test_elastic_radius_is_symmetric_and_t1_mirrors():
    ds = contact_radius_dataset([0.0, 1.0], n_t=201)
    x0 = ds["x"].sel(s=0.0).values
    # Hertz: a(t) = a(t_i - t), so t_1(t) = t_i - t
    np.testing.assert_allclose(x0, x0[::-1], atol=2e-4)
    t1 = ds["t1_frac"].sel(s=0.0).values
    frac = ds["t_frac"].values
    m = np.isfinite(t1)
    # inverting a(t) near its maximum is ill-conditioned: loose there, tight beyond
    np.testing.assert_allclose(t1[m], 1.0 - frac[m], atol=3e-3)
    far = frac > 0.55
    np.testing.assert_allclose(t1[far], 1.0 - frac[far], atol=2e-4)
    # largest radius sqrt(y_m); a viscous sphere loses the symmetry: t_m < t_i / 2
    np.testing.assert_allclose(ds["x"].max("t_frac"), np.sqrt(ds["y_m"]), rtol=1e-3)
    assert float(ds["tau_m"].sel(s=1.0) / ds["tau_i"].sel(s=1.0)) < 0.46
    assert np.all(np.isfinite(ds["t1_frac"].values[:, frac > 0.5]))
