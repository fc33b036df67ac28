"""The CF-1.x check of a written NetCDF file, by UDUNITS-2 itself (cf-units) and netCDF4: used
by tests/unit/test_conventions.py and on the pipeline's files (tests/integration)."""

from __future__ import annotations

import math
from pathlib import Path

import netCDF4
import pytest


def scale_is_a_power_of_ten(definition: str) -> bool:
    """A parsed unit's definition starts with its scale factor, if any: "0.001 m" (mm) is an SI
    prefix; "0.2 kg2" (what UDUNITS makes of "kg2/5") or "4 1" ("kg^0.4") is a misreading."""
    head = definition.split(" ")[0]
    try:
        factor = float(head)
    except ValueError:
        return True
    return factor > 0 and math.isclose(math.log10(factor), round(math.log10(factor)),
                                       abs_tol=1e-9)


def check_cf_file(path: Path) -> list[str]:
    """What in a written NetCDF file breaks CF-1.x: no Conventions, a coordinate with a
    _FillValue, a units string UDUNITS-2 does not parse as written."""
    cf_units = pytest.importorskip("cf_units", reason="cf-units (UDUNITS-2) not installed")
    problems = []
    with netCDF4.Dataset(path) as nc:
        if not str(getattr(nc, "Conventions", "")).startswith("CF-1."):
            problems.append("no Conventions CF-1.x")
        for name, var in nc.variables.items():
            if name in nc.dimensions and "_FillValue" in var.ncattrs():
                problems.append(f"{name}: coordinate with _FillValue")
            if "units" not in var.ncattrs():
                continue
            units = var.units
            try:
                unit = cf_units.Unit(units)
            except ValueError:
                problems.append(f"{name}: units {units!r} not parsable")
                continue
            if unit.is_unknown() or not scale_is_a_power_of_ten(unit.definition):
                problems.append(f"{name}: units {units!r} read as {unit.definition!r}")
    return problems
