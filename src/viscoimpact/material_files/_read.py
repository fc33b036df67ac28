"""Which format a file is, and :func:`read_material`, the one entry to the readers."""

from __future__ import annotations

from pathlib import Path

from ._cards import _read_abaqus, _read_law
from ._common import (
    FORMATS,
    PER_DECADE,
    MaterialData,
    MaterialFileError,
    _check_nu,
    _err,
    read_text,
)
from ._curves import _read_master, _read_prony, _read_relaxation


def detect_format(path: Path) -> str:
    """The format of ``path`` from its name and first line (:data:`FORMATS`)."""
    suffix = path.suffix.lower()
    if suffix in (".inp", ".abq"):
        return "abaqus"
    if suffix in (".yaml", ".yml"):
        return "law"
    head = next((ln for ln in read_text(path).splitlines()
                 if ln.strip() and not ln.startswith("#")), "")
    names = {c.strip() for c in head.split(",")}
    if "tau_i" in names:
        return "prony"
    if names & {"E_stor", "G_stor", "E_loss", "G_loss"}:
        return "master"
    if names & {"E_relax", "G_relax"}:
        return "relaxation"
    if head.lstrip().startswith("*"):
        return "abaqus"
    raise _err(path, "format not recognised from the names row (give the format: one of "
               f"{', '.join(FORMATS)})", line=1)


def read_material(path, format: str | None = None, *, nu: float | None = None,
                  modulus_unit: str = "Pa", per_decade: int = PER_DECADE) -> MaterialData:
    """Read a material file into a shear relaxation modulus the ladder takes.

    Parameters
    ----------
    path : str or Path
        The file (formats in the module docstring and docs/your-material.md).
    format : str, optional
        One of :data:`FORMATS`; default: from the file's suffix and names row.
    nu : float, optional
        Poisson ratio in [0, 0.5]; needed for tensile (E) data, G = E/(2 (1 + nu)).
    modulus_unit : str
        Unit of the moduli of an Abaqus file (Pa, kPa, MPa, GPa); default Pa.
    per_decade : int
        Relaxation times per decade of the Prony fit of a curve (>= 1).

    Returns
    -------
    MaterialData
        ``law`` (Prony, Pa and s, or Eq10Law), with the fit and the data's time range.

    Raises
    ------
    MaterialFileError
        Naming file, line and column, before any fit.
    """
    path = Path(path)
    nu = _check_nu(nu)
    if not path.exists():
        raise MaterialFileError(f"{path}: no such file")
    if not (isinstance(per_decade, int) and 1 <= per_decade <= 20):
        raise MaterialFileError(f"per_decade must be an integer in [1, 20]; got {per_decade!r}")
    fmt = detect_format(path) if format is None else format
    if fmt not in FORMATS:
        raise MaterialFileError(f"format {fmt!r} not known; one of {', '.join(FORMATS)}")
    if fmt == "master":
        return _read_master(path, nu, per_decade)
    if fmt == "relaxation":
        return _read_relaxation(path, nu, per_decade)
    if fmt == "prony":
        return _read_prony(path, nu)
    if fmt == "abaqus":
        return _read_abaqus(path, nu, modulus_unit)
    return _read_law(path, nu)
