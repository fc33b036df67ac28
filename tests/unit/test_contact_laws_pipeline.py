"""The paper's materials through the contact-law comparison (results/models/contact_laws.*):
viscoimpact.replication.contact_laws.paper_comparison, paper_adequacy, the figure and the
caption numbers.

Checked against: compare_laws run on each case by itself (gathering changes nothing); the damped
oscillator's closed form (the constant-e laws return the e they are given at every speed when
the force may pull); the adequacy ranges recomputed from the errors by brute force; the caption
read back through docutils and compared with the table.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from docutils.core import publish_parts

from viscoimpact.io import read_netcdf, write_netcdf
from viscoimpact.plots.contact_laws import plot_contact_laws
from viscoimpact.replication import contact_laws as cl
from viscoimpact.replication.captions import contact_laws_numbers

NAMES = ("NR", "PMMA")


@pytest.fixture(scope="module")
def comparison():
    return cl.paper_comparison(NAMES, n_speeds=5)


@pytest.mark.slow  # the comparison takes ~10 s here
def test_gathered_cases_equal_each_case_alone(comparison):
    for name in NAMES:
        c = cl.paper_case(name, n_speeds=5)
        alone = cl.compare_laws(c["material"], c["M"], c["R"], c["speeds"], c["U_ref"],
                                c["nu"])
        sub = cl.case_dataset(comparison, name)
        np.testing.assert_array_equal(sub["speed"].values, alone["speed"].values)
        for v in ("e_model", "t_model", "e_law", "t_law", "rel_err_e", "rel_err_t"):
            np.testing.assert_array_equal(sub[v].values, alone[v].values)
        assert sub.attrs["U_ref_m_s"] == alone.attrs["U_ref_m_s"]
        assert float(comparison["e_ref"].sel(material=name)) == alone.attrs["e_ref"]


@pytest.mark.slow  # the comparison takes ~10 s here
def test_constant_e_laws_return_e_ref_at_every_speed(comparison):
    # the damped oscillator (linear) and Tsuji's Hertz damping return their input e exactly
    # at every speed when the force may pull (Schwager & Poschel 2007)
    for name in NAMES:
        d = comparison.sel(material=name)
        e_ref = float(d["e_ref"])
        for law in ("linear_const_e", "hertz_const_e"):
            np.testing.assert_allclose(d["e_law"].sel(law=law).values, e_ref, rtol=1e-8)


@pytest.mark.slow  # the comparison takes ~10 s here
def test_adequacy_ranges_by_brute_force(comparison):
    table = cl.paper_adequacy(comparison, (0.01, 0.1))
    assert set(table["material"]) == set(NAMES)
    assert len(table) == len(NAMES) * len(cl.LAWS) * 2 * 2
    for r in table.itertuples():
        sub = cl.case_dataset(comparison, r.material)
        U = sub["speed"].values
        err = np.abs(sub["rel_err_e" if r.quantity == "e" else "rel_err_t"]
                     .sel(law=r.law).values)
        i_ref = int(np.argmin(np.abs(U - sub.attrs["U_ref_m_s"])))
        if not err[i_ref] <= r.tolerance:
            assert np.isnan(r.U_low)
            continue
        # every grid speed in [U_low, U_high] within, the neighbours outside (or the ends)
        inside = (U >= r.U_low) & (U <= r.U_high)
        assert np.all(err[inside] <= r.tolerance)
        lo, hi = np.flatnonzero(inside)[[0, -1]]
        assert lo == 0 or not err[lo - 1] <= r.tolerance
        assert hi == U.size - 1 or not err[hi + 1] <= r.tolerance


@pytest.mark.slow  # the comparison takes ~10 s here
def test_netcdf_round_trip_and_metadata(comparison, tmp_path):
    p = write_netcdf(comparison, tmp_path / "contact_laws.nc")
    back = read_netcdf(p)
    assert list(back["material"].values) == list(NAMES)
    for v in back.data_vars:
        assert "long_name" in back[v].attrs and "units" in back[v].attrs, v
    assert "package_version" in back.attrs and "equations" in back.attrs
    np.testing.assert_array_equal(back["e_law"].values, comparison["e_law"].values)


@pytest.mark.slow  # the comparison takes ~10 s here
def test_figure_and_caption(comparison, tmp_path):
    paths = plot_contact_laws(comparison, tmp_path / "a" / "contact_laws")
    again = plot_contact_laws(comparison, tmp_path / "b" / "contact_laws")
    assert [p.read_bytes() for p in paths] == [p.read_bytes() for p in again]
    table = cl.paper_adequacy(comparison, (0.01, 0.1))
    frag = contact_laws_numbers(comparison, table)
    html = publish_parts(frag + "\n|best_e| ; |cases|\n", writer="html",
                         settings_overrides={"report_level": 2, "halt_level": 2})["body"]
    # the closest law in e of each material, with its largest error, as in the table
    for name in NAMES:
        sub = table[(table.material == name) & (table.quantity == "e")]
        best = sub.loc[sub["max_abs_rel_err"].idxmin()]
        assert re.search(rf"{name} {best.law}", html.replace("\\", ""))
    assert html.count("<tr>") == 1 + len(NAMES) * len(cl.LAWS)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"names": ("PVC",)}, "names must be distinct materials"),
    ({"names": ("NR", "NR")}, "names must be distinct materials"),
    ({"names": ()}, "names must be distinct materials"),
    ({"n_speeds": 2}, "n_speeds must be an integer >= 3"),
    ({"n_speeds": 5.0}, "n_speeds must be an integer >= 3"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        cl.paper_comparison(**kwargs)
