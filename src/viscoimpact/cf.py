"""CF conventions of the NetCDF files the package writes (:func:`viscoimpact.io.write_netcdf`).

What a file gets on its way to disk (the Dataset in memory is not changed):

* the global attribute ``Conventions = "CF-1.10"``;
* no ``_FillValue`` on coordinate variables (xarray would give each float one NaN; CF wants
  none on coordinates);
* ``units`` that UDUNITS-2 parses to what they mean.  UDUNITS takes integer exponents only:
  ``kg^(2/5) s^(1/5) m^(-2/5)`` does not parse, and ``kg2/5`` parses to kg^2 divided by 5.  A
  quantity with a fractional unit (the abscissa (M^2/(R U0))^(1/5) of Fig. 4, the coefficient
  of E_d = c U0^2.2) is therefore written as the number it is in SI: ``units = "1"``, with the
  SI unit in ``units_si`` and a ``comment`` saying so (the value divided by its unit, as an
  axis label "X / unit" reads).  A vector of parameters of different units (``s, 1, Pa``) is
  written alike, each element in the SI unit listed in ``units_si``.  Text variables lose an
  empty ``units`` (text is not a quantity).

tests/unit/test_conventions.py checks every written unit with UDUNITS-2 itself (cf-units).
:func:`cf_var`, :func:`cf_vars` and :func:`flag_attrs` build the variables of the result
Datasets.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import xarray as xr

#: the CF version the files follow (global attribute ``Conventions``)
CONVENTIONS = "CF-1.10"

#: a power UDUNITS-2 cannot write: ``^(2/5)``, ``^-2.2``, ``^-n``, ``^0.4``
_NON_INTEGER_POWER = re.compile(r"\^\s*(\(|[-+]?[0-9]*\.[0-9]|[-+]?[A-Za-z])")
#: two-argument power forms UDUNITS reads wrongly: ``kg2/5`` is (kg^2)/5
_SLASH_POWER = re.compile(r"[A-Za-z][0-9]+/[0-9]")
_NOTE = ("UDUNITS-2 has integer exponents only: the values are this quantity divided by its SI "
         "unit {units!r} (units_si), a pure number")
_NOTE_LIST = ("the elements have different units: each is in the SI unit listed in units_si "
              "({units!r}), as a pure number")


def cf_var(dims, data, long_name: str, units: str, **extra) -> tuple:
    """A Dataset variable ``(dims, data, attrs)`` with its CF ``long_name`` and ``units``
    (and the attributes ``extra``)."""
    return (dims, np.asarray(data), {"long_name": long_name, "units": units, **extra})


def flag_attrs(meanings) -> dict[str, Any]:
    """The CF ``flag_values`` (int8 0, 1, ...) and ``flag_meanings`` of a coded variable."""
    return {"flag_values": np.arange(len(meanings), dtype=np.int8),
            "flag_meanings": " ".join(meanings)}


def cf_vars(table: dict[str, tuple], dims=None) -> dict[str, tuple]:
    """``{name: cf_var(*row)}`` of ``{name: (dims, data, long_name, units)}``; with ``dims``
    given, the rows are ``(data, long_name, units)`` on those dimensions."""
    return {k: cf_var(*((dims,) + row if dims is not None else row))
            for k, row in table.items()}


def needs_si_number(units: str) -> bool:
    """Whether ``units`` is a form UDUNITS-2 cannot parse as meant: a fractional or symbolic
    exponent, a slash inside a power, or a list of units (``s, 1, Pa``)."""
    return bool(_NON_INTEGER_POWER.search(units) or _SLASH_POWER.search(units)
                or "," in units)


def cf_attrs(attrs: dict[str, Any], dtype: np.dtype) -> dict[str, Any]:
    """The attributes of one variable as written: ``units`` made UDUNITS-parsable (see the
    module docstring); other attributes unchanged."""
    out = dict(attrs)
    units = out.get("units")
    if not isinstance(units, str):
        return out
    if not units.strip() and dtype.kind in "OSU":
        del out["units"]
    elif needs_si_number(units):
        note = (_NOTE_LIST if "," in units else _NOTE).format(units=units)
        out["units"] = "1"
        out["units_si"] = units
        out["comment"] = f"{out['comment']}; {note}" if out.get("comment") else note
    return out


def cf_dataset(ds: xr.Dataset) -> tuple[xr.Dataset, dict[str, dict[str, Any]]]:
    """``ds`` as CF wants it on disk, and the ``encoding`` argument of ``to_netcdf`` that
    leaves coordinate variables without ``_FillValue``.  ``ds`` itself is not modified."""
    out = ds.copy(deep=False)
    for name in out.variables:
        var = out.variables[name]
        var.attrs = cf_attrs(var.attrs, var.dtype)
    out.attrs = {"Conventions": CONVENTIONS,
                 **{k: v for k, v in out.attrs.items() if k != "Conventions"}}
    encoding = {str(name): {"_FillValue": None} for name in out.coords
                if out[name].dtype.kind in "fc"}
    return out, encoding
