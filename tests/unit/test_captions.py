"""viscoimpact.replication.captions: the reStructuredText fragments read back through docutils."""

from __future__ import annotations

import html
import math
import re

import pytest
from docutils.core import publish_parts
from hypothesis import given
from hypothesis import strategies as st

from viscoimpact.replication.captions import list_table, number, percent, substitutions

#: a table cell of docutils' HTML (not <thead>)
CELL = re.compile(r"<t[hd](?:\s[^>]*)?>(.*?)</t[hd]>", re.S)


def _html(rst: str) -> str:
    return publish_parts(rst, writer="html", settings_overrides={"report_level": 5})["body"]


@pytest.mark.parametrize(("x", "text"), [(0.718278, "0.718"), (3.5456e-06, "3.55e-6"),
                                         (22.702748, "22.7"), (1e-15, "1e-15"), (100.0, "100"),
                                         (1000.0, "1000"), (123456.0, "123000"),
                                         (float("inf"), "inf"), (float("nan"), "nan")])
def test_number(x, text):
    assert number(x) == text


@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300),
       st.integers(1, 12))
def test_number_reads_back_within_its_rounding(x, digits):
    back = float(number(x, digits))
    assert math.isclose(back, x, rel_tol=0.5 * 10.0 ** (1 - digits) * (1 + 1e-9), abs_tol=1e-300)


def test_percent():
    assert percent(0.11867) == "11.9 %"
    assert percent(4.2264) == "423 %"


def test_substitutions_render_their_values_literally():
    values = {"edge": "0.718", "claim": "K >= 0.7", "odd": "a*b|c_ `d`"}
    body = _html(substitutions(values) + "\nEdge |edge|, claim |claim|, odd |odd|.\n")
    text = html.unescape(re.sub(r"<[^>]+>", "", body))
    assert "Edge 0.718, claim K >= 0.7, odd a*b|c_ `d`." in text
    assert "system-message" not in body


@pytest.mark.parametrize("values", [{"Bad-Name": "1"}, {"ok": "two\nlines"}, {"ok": " "}])
def test_substitutions_reject_bad_entries(values):
    with pytest.raises(ValueError):
        substitutions(values)


def test_list_table_renders_every_cell():
    body = _html(list_table(["s", "t_m/t_i"], [["0", "0.5"], ["1", "0.45*"]], title="T"))
    cells = [html.unescape(c) for c in CELL.findall(body)]
    assert cells == ["s", "t_m/t_i", "0", "0.5", "1", "0.45*"]
    with pytest.raises(ValueError):
        list_table(["a", "b"], [["1"]])


# --- the caption fragments of Figs. 3, 4, approximation (7) and the measurements ---------------
# Each is rendered by docutils with a caption that uses every substitution (warnings are errors),
# on a small dataset built here whose numbers are known in closed form.

def _render(fragment: str) -> str:
    """``fragment`` and a paragraph quoting each of its substitutions, as docutils' text."""
    from docutils.core import publish_doctree

    names = re.findall(r"^\.\. \|([a-z0-9_]+)\| replace::", fragment, re.M)
    assert names, fragment
    doc = publish_doctree(fragment + "\n" + " ".join(f"{n}=[|{n}|]" for n in names) + "\n",
                          settings_overrides={"halt_level": 2, "report_level": 5})
    text = doc.astext()
    assert "|" not in text.replace("\\|", ""), text
    return text


def _sub(text: str, name: str) -> str:
    m = re.search(rf"(?<![a-z0-9_]){name}=\[(.*?)\]", text, re.S)
    assert m, (name, text)
    return " ".join(m.group(1).split())


def _floats(s: str) -> list[float]:
    """The numbers in ``s``; a minus sign only where it does not join a range (1-2)."""
    return [float(x) for x in re.findall(r"(?:(?<![\w.])-)?\d+(?:\.\d*)?(?:e[-+]?\d+)?", s)]


def _fig3_dataset(a, b):
    """Fig. 3's variables with eq13_rel_error = a + b ln U0 per sphere (PMMA, PS, PS)."""
    import numpy as np
    import xarray as xr

    u0 = np.geomspace(1e-2, 300.0, 13)
    err = np.array(a)[:, None] + np.array(b)[:, None] * np.log(u0)[None, :]
    return xr.Dataset(
        {"coeff_eq13": ((), 1.44424759), "law_III_c": ((), 0.0831),
         "published_c": ("material", [0.0439, 0.146]),
         "published_n": ("material", [2.35, 2.18]),
         "point_U0": ("point", [35.0, 80.0, 200.0]),
         "eq13_rel_error": (("sample", "U0"), err)},
        coords={"U0": u0, "material": ["PMMA", "PS"],
                "sample_material": ("sample", ["PMMA", "PS", "PS"]),
                "sample_diameter": ("sample", [9.8, 9.85, 8.09])})


def test_fig3_numbers_error_range_and_validity_edge():
    import numpy as np

    from viscoimpact.replication.captions import fig3_numbers

    a, b = [0.05, 0.2, 0.19], [0.03, 0.04, 0.04]
    text = _render(fig3_numbers(_fig3_dataset(a, b), 0.1))
    assert _sub(text, "d_pmma") == "9.8" and _sub(text, "d_ps") == "9.85, 8.09"
    assert _sub(text, "law_pmma") == "E_d = 0.0439 U0^2.35"
    assert _sub(text, "law_ps") == "E_d = 0.146 U0^2.18"
    assert _sub(text, "law3") == "E_d = 0.0831 U0^2.2"
    assert _sub(text, "coeff13") == "1.444"
    assert _sub(text, "u_data") == "35-200"
    # over 35-200 m/s: a + b ln U0 at the ends (PS: both spheres, the larger of the two)
    err = _sub(text, "eq13_error")
    assert err.startswith("overestimates the loss by ") and "(PMMA) and" in err
    lo_p, hi_p, lo_s, hi_s = _floats(err)
    expect = [100 * (a[0] + b[0] * np.log(35)), 100 * (a[0] + b[0] * np.log(200)),
              100 * (a[2] + b[2] * np.log(35)), 100 * (a[1] + b[1] * np.log(200))]
    np.testing.assert_allclose([lo_p, hi_p, lo_s, hi_s], expect, rtol=5e-3)
    # |err| = 0.1 at ln U0 = (0.1 - a)/b; PS: the first sphere to reach it
    valid = _sub(text, "eq13_valid")
    assert valid.startswith("it is within 10 % only below about")
    u_p, u_s = _floats(valid.split("below about")[1])
    np.testing.assert_allclose([u_p, u_s], [np.exp((0.1 - a[0]) / b[0]),
                                            np.exp((0.1 - a[1]) / b[1])], rtol=5e-2)


def test_fig3_numbers_phrase_other_verdicts():
    from viscoimpact.replication.captions import fig3_numbers

    # PMMA underestimates by 1 % everywhere (within 10 % over the whole grid); PS exceeds 10 %
    # from the first speed of the grid on
    text = _render(fig3_numbers(_fig3_dataset([-0.01, 0.5, 0.5], [0.0, 0.0, 0.0]), 0.1))
    err = _sub(text, "eq13_error")
    assert "underestimates the loss by 1 % (PMMA)" in err
    assert "overestimates the loss by 50 % (PS)" in err
    valid = _sub(text, "eq13_valid")
    assert "within 10 % over the whole grid (PMMA)" in valid
    assert "exceeds 10 % from the smallest speed of the grid on (PS)" in valid


def _fig4_datasets(t_cross):
    """Fig. 4's variables: X_viscoelastic = 100 t^0.8 and a legend Hertz line c X that meet at
    t_cross (ln of their ratio is linear in ln t)."""
    import numpy as np
    import xarray as xr

    t = np.geomspace(1e-3, 1e-1, 30)
    X = np.geomspace(0.1, 10.0, 50)
    c = t_cross ** 0.2 / 100.0
    impact = xr.Dataset(
        {"X_viscoelastic": ("t", 100.0 * t ** 0.8), "t_hertz_legend_as_shear": ("X", c * X),
         "G_legend": ((), 1.4e6), "nr_eta_over_G": ("nr_case", [4.3e-5, 4.9e-5]),
         "t_experiments": ("end", [1e-3, 2e-2]), "speed_experiments": ("end", [0.03, 1.7]),
         "K_BR_at_t_experiments": ("end", [0.00904802, 0.07672603]),
         "K_NR": (("nr_case", "t"), np.linspace(0.031, 0.9949, 60).reshape(2, 30)),
         "eq11_tolerance": ((), 0.1), "eq11_K_min": ((), 0.71812),
         "t_eq11_min": ("nr_case", [1.7e-3, 1.94e-3])},
        coords={"t": t, "X": X})
    spectrum = xr.Dataset(
        {"E_minute": ((), 1.4e6), "G_e": ((), 1.4e6 / 3), "C": ((), 0.87 * 1.4e6 / 3),
         "T": ((), 1.517e-3), "q": ((), 0.362), "G_ratio_reported_at": ("t_check", [2.7, 1.6]),
         "eta_reported_at": ("t_check", [2.3e3, 5.7e3]),
         "G_ratio_at": ("t_check", [2.7084898, 1.56062453]),
         "eta_closed_at": ("t_check", [2287.2198, 5726.3663]),
         "H_chord_slope": ((), 0.465577), "H_slope_reported": ((), 0.47)},
        coords={"t_check": [2e-3, 2e-2]})
    return impact, spectrum


def test_fig4_numbers():
    from viscoimpact.replication.captions import fig4_numbers

    text = _render(fig4_numbers(*_fig4_datasets(5e-3)))
    expected = {"e_tensile": "1.4e6", "e_over_ge": "3", "g_e": "467000", "g_legend": "1.4e6",
                "br_t": "0.001517", "br_q": "0.362", "c_over_ge": "0.87", "speeds": "0.03-1.7",
                "nr_eta_over_g": "4.3e-5 to 4.9e-5", "t_exp": "1-20", "k_exp": "0.009-0.077",
                "t_check": "2-20", "paper_g_ratio": "2.7, 1.6", "paper_eta": "2300, 5700",
                "g_ratio": "2.71, 1.56", "eta": "2290, 5730", "h_slope": "0.466",
                "paper_h_slope": "0.47", "nr_k": "0.031-0.99", "eq11_tol": "10",
                "eq11_k_min": "0.718", "nr_t_eq11": "1.7-1.9"}
    for name, value in expected.items():
        assert _sub(text, name) == value, name
    assert _sub(text, "legend_crossing") == ("would cross the viscoelastic curve near "
                                             "t_i = 5 ms, against the text")


def test_fig4_numbers_without_a_crossing():
    from viscoimpact.replication.captions import fig4_numbers

    # meeting at 1 s, beyond the grid: the legend line stays above the curve
    text = _render(fig4_numbers(*_fig4_datasets(1.0)))
    assert _sub(text, "legend_crossing").startswith("would stay above the viscoelastic curve")


def test_approx7_numbers():
    import numpy as np
    import xarray as xr

    from viscoimpact.replication.captions import approx7_numbers

    k7 = np.array([[0.1, 0.2], [0.3, 0.4]])
    br = xr.Dataset({"K_7": (("diameter", "speed"), k7),
                     "K_full": (("diameter", "speed"), k7 * [[2.5, 3.0], [2.8, 3.2]]),
                     "t_7": (("diameter", "speed"), np.ones((2, 2))),
                     "t_full": (("diameter", "speed"), [[0.72, 0.8], [0.85, 0.9]])},
                    coords={"diameter": [0.0064, 0.0254], "speed": [0.03, 1.7]})
    one = xr.Dataset({"dK": (("g1", "lam"), [[1e-3, -0.2, 0.01], [0.1, 25.6, -0.3]]),
                      "lam_over_ti": (("g1", "lam"), [[0.01, 1.0, 100.0], [0.01, 0.97, 90.0]])})
    text = _render(approx7_numbers(br, one))
    assert _sub(text, "diameters") == "0.64, 2.54"
    assert _sub(text, "n_speeds") == "2" and _sub(text, "speeds") == "0.03-1.7"
    assert _sub(text, "k_ratio") == "2.5-3.2" and _sub(text, "t_ratio") == "0.72-0.9"
    assert _sub(text, "one_mode_max") == "26" and _sub(text, "one_mode_at") == "0.97"
    alt = br.assign(K_full=br["K_7"] * [[4.0, 4.7], [2.8, 3.0]])
    text = _render(approx7_numbers(br.assign_attrs(newtonian_part="kept"), one,
                                   alt.assign_attrs(newtonian_part="dropped")))
    assert _sub(text, "newtonian") == "kept" and _sub(text, "newtonian_alt") == "dropped"
    assert _sub(text, "k_ratio_alt") == "2.8-4.7"


@pytest.mark.parametrize("with_boot", [False, True])
def test_measurements_numbers(with_boot):
    import xarray as xr

    from viscoimpact.replication.captions import measurements_numbers

    ds = xr.Dataset(attrs={"T_s": 1.6123e-3, "T_s_stderr": 4.21e-5, "q": 0.3711,
                           "q_stderr": 0.0123, "C_Pa": 401234.0, "C_Pa_stderr": 5678.0,
                           "n_impacts": 30, "n_fit": 28, "paper_T_s": 1.517e-3,
                           "paper_q": 0.362, "paper_C_Pa": 0.87 * 1.4e6 / 3,
                           "paper_G_e_Pa": 1.4e6 / 3, "paper_poisson_ratio": 0.5})
    boot = xr.Dataset(attrs={"n_resamples": 400, "T_s_boot_stderr": 5.0e-5,
                             "q_boot_stderr": 0.013, "C_Pa_boot_stderr": 6000.0})
    text = _render(measurements_numbers(ds, boot if with_boot else None))
    expected = {"fit_t": "1.612", "fit_t_se": "0.042", "fit_q": "0.3711", "fit_q_se": "0.012",
                "fit_c": "401200", "fit_c_se": "5700", "n_impacts": "30", "n_fit": "28",
                "paper_t": "1.517", "paper_q": "0.362", "paper_c": "406000",
                "paper_c_over_ge": "0.87", "paper_ge": "466700", "paper_e": "1.4e6",
                "paper_nu": "0.5"}
    for name, value in expected.items():
        assert _sub(text, name) == value, name
    assert _sub(text, "bootstrap") == (
        "pairs bootstrap (400 resamples): standard errors 0.05 ms, 0.013, 6000 Pa"
        if with_boot else "no bootstrap")
