"""The BR spectrum through the full model (replication.br_full) on a small grid (two speeds
per ball): properties any least-squares fit must have (its residuals below those of the
paper's (T, q, C) under the same full model; a symmetric positive-definite covariance), the
fitted curves of Eq. (10) against their closed forms, the replication rows and their verdict
rule, the figure's panels and labels, and a failed fit that raises and returns nothing."""

import numpy as np
import pytest

from viscoimpact.fit_full import eq10_full_model
from viscoimpact.ladder import Eq10Law
from viscoimpact.plots.br_full import STAND_IN_LABEL, draw_br_full
from viscoimpact.replication import br_full as bf
from viscoimpact.replication.table import EXTRA_ROW_IDS, VERDICTS

pytestmark = pytest.mark.slow  # two fits through the full model, ~6 s


@pytest.fixture(scope="module")
def ds():
    return bf.br_full_dataset(n_speeds=2, n_t=5, rtol=1e-5)


def test_every_variable_is_labelled_and_stand_in_is_said(ds):
    for name in list(ds.data_vars) + list(ds.coords):
        assert {"long_name", "units"} <= set(ds[name].attrs), name
    for attr in ("paper", "equations", "solver", "tolerance"):
        assert attr in ds.attrs, attr
    assert "STAND-IN" in ds.attrs["data_note"]
    assert "not measurements" in ds["K_data"].attrs["long_name"]


def test_fit_beats_the_paper_values_under_the_full_model(ds):
    """Least squares minimises the residuals: the fitted (T, q, C) cannot do worse than the
    paper's under the same model, and the residuals stored are those of the stored fit."""
    for r in bf.READINGS:
        assert float(ds["rms_residual"].sel(reading=r)) < float(
            ds["rms_residual_paper"].sel(reading=r))
        res = np.concatenate([np.log(ds["K_fit"].sel(reading=r) / ds["K_data"]),
                              np.log(ds["t_fit"].sel(reading=r) / ds["t_data"])])
        assert np.sqrt(np.mean(res**2)) == pytest.approx(
            float(ds["rms_residual"].sel(reading=r)), rel=1e-6)


def test_covariance_is_symmetric_positive_definite(ds):
    for r in bf.READINGS:
        cov = ds["cov"].sel(reading=r).values
        np.testing.assert_allclose(cov, cov.T, rtol=1e-12, atol=0)
        assert np.all(np.linalg.eigvalsh(cov) > 0)
        np.testing.assert_allclose(np.sqrt(np.diag(cov)),
                                   ds["params_se"].sel(model=r).values, rtol=1e-12)


def test_fitted_model_is_the_full_model_at_the_fitted_law(ds):
    """K_fit, t_fit re-evaluated from the stored (T, q, C) (another call of the model)."""
    r = "kept"
    T, q, C = ds["params"].sel(model=r).values
    t = ds["t_data"].values
    K, ti = eq10_full_model(Eq10Law(T, q, C, True), ds["diameter"].values,
                            ds.attrs["rho_steel"], ds["speed"].values, 0.5,
                            (t.min(), t.max()), rtol=1e-8)
    np.testing.assert_allclose(ds["K_fit"].sel(reading=r), K, rtol=1e-4)
    np.testing.assert_allclose(ds["t_fit"].sel(reading=r), ti, rtol=1e-4)


def test_spectra_are_eq10_closed_forms(ds):
    """G_i = C (1 + (T/t)^q)^((1-q)/q), eta_i = C T (1 + (t/T)^q)^((1-q)/q) [- C T with the
    Newtonian part dropped] and H = (1-q) G_i/(1 + (t/T)^q): Eq. (10), typed here."""
    Ge, t = float(ds.attrs["G_e"]), ds["t"].values
    for m in ds["model"].values:
        T, q, C = ds["params"].sel(model=m).values
        G = C * (1 + (T / t) ** q) ** ((1 - q) / q)
        eta = C * T * (1 + (t / T) ** q) ** ((1 - q) / q) - (C * T if m == "dropped" else 0)
        np.testing.assert_allclose(ds["G_ratio"].sel(model=m), G / Ge, rtol=1e-12)
        np.testing.assert_allclose(ds["eta"].sel(model=m), eta, rtol=1e-12)
        np.testing.assert_allclose(ds["H"].sel(model=m), (1 - q) * G / (1 + (t / T) ** q),
                                   rtol=1e-12)


def test_rows_verdicts_by_tolerance(ds):
    rows = bf.br_full_rows(ds, tol=0.1)
    assert set(rows["id"]) == {i for i in EXTRA_ROW_IDS if i.startswith("br_full.")}
    assert set(rows["verdict"]) <= set(VERDICTS)
    expect = np.where(np.abs(rows["reproduced_value"] / rows["paper_value"] - 1) <= 0.1,
                      "agrees", "differs")
    assert list(rows["verdict"]) == list(expect)
    assert rows["note"].str.contains("STAND-IN DATA").all()
    # a tolerance wide enough for everything turns every verdict into agrees
    wide = bf.br_full_rows(ds, tol=0.999999)
    assert (np.abs(wide["rel_diff"]) > 0.999999).sum() == (wide["verdict"] == "differs").sum()
    with pytest.raises(ValueError, match="tol must lie"):
        bf.br_full_rows(ds, tol=0.0)


def test_figure_labels_stand_in(ds):
    """Every panel drawn, the stand-in data labelled so in (d) and (e).  Not saved here (two
    renders, ~10 s): plot_br_full is draw_br_full + save_figure, whose byte reproducibility
    tests/unit/test_plots.py checks; the pipeline test checks the PNG and PDF it writes."""
    import matplotlib.pyplot as plt

    fig = draw_br_full(ds)
    try:
        axes = fig.axes
        assert [ax.get_title(loc="left")[:3] for ax in axes] == ["(a)", "(b)", "(c)", "(d)",
                                                                  "(e)", "(f)"]
        for ax in axes[3:5]:
            assert STAND_IN_LABEL in [t.get_text() for t in ax.get_legend().get_texts()]
        assert "not measurements" in STAND_IN_LABEL
        # (a): one curve per model, the paper's first, at G_i/G_e of the dataset
        np.testing.assert_allclose(axes[0].lines[0].get_ydata(),
                                   ds["G_ratio"].sel(model="paper").values)
    finally:
        plt.close(fig)


def test_caption_numbers(ds):
    from viscoimpact.replication.captions import br_full_numbers, number

    text = br_full_numbers(ds)
    T = float(ds["params"].sel(model="kept", param="T"))
    assert f".. |t_kept| replace:: {number(1e3 * T, 3)}" in text
    assert ".. |q_paper| replace:: 0.362" in text and ".. |c_paper| replace:: 0.87" in text


def test_failed_fit_raises_with_the_last_iterate(monkeypatch):
    """A fit that does not converge raises RuntimeError naming its last iterate; the dataset
    (and so any file) is not produced."""
    real = bf.fit_eq10_full
    monkeypatch.setattr(bf, "fit_eq10_full", lambda *a, **k: real(*a, **{**k, "max_nfev": 1}))
    with pytest.raises(RuntimeError, match="did not converge.*last iterate T = "):
        bf.br_full_dataset(n_speeds=2, n_t=5, rtol=1e-4)


@pytest.mark.parametrize(("kw", "named"), [({"n_speeds": 1}, "n_speeds"), ({"n_t": 2.5}, "n_t"),
                                           ({"t_min": 1.0, "t_max": 0.1}, "t_min"),
                                           ({"rtol": 0.5}, "rtol")])
def test_bad_settings_are_named_before_work(kw, named):
    with pytest.raises(ValueError, match=named):
        bf.br_full_dataset(**kw)
