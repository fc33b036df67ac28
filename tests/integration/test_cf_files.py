"""Every NetCDF file of the pipeline's run follows CF-1.x: Conventions, no fill value on a
coordinate, units that UDUNITS-2 parses as meant (tests/cf_check.py)."""

from cf_check import check_cf_file

from viscoimpact.cf import CONVENTIONS


def test_every_result_file_follows_cf(pipeline):
    files = sorted((pipeline["work"] / "results").rglob("*.nc"))
    assert len(files) >= 8
    problems = {str(f.relative_to(pipeline["work"])): check_cf_file(f) for f in files}
    assert {k: v for k, v in problems.items() if v} == {}
    assert CONVENTIONS.startswith("CF-1.")
