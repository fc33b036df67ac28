"""viscoimpact: replication of 'Collision of polymer particle with rigid barrier' (1986).

The public API, imported on first use (a job that only plots or writes files does not pay for
numba and the solver, ~0.3 s a process).  ``viscoimpact.<name>`` for each name of
:data:`__all__`; the table says which module holds it.  Units: the solver and the universal
curve are dimensionless (Eqs. 8-9); :func:`impact`, :func:`solve_hereditary` and the
measurements take SI units.
"""

from importlib import import_module

#: public name -> module of the package that defines it
API = {
    # Eqs. (8)-(9): the two-stage impact in the paper's dimensionless variables
    "solve_impact": "model", "ImpactResult": "model", "trajectory": "model",
    # the universal curve of Fig. 2 (interpolated; *_exact: the solver itself)
    "k_of_s": "universal", "tau_i_of_s": "universal", "s_of_beta": "universal",
    "k_of_beta": "universal", "s_of_k": "universal", "k_to_tolerance": "universal",
    "s_of_beta_exact": "universal", "k_of_beta_exact": "universal",
    "beta_of_k_exact": "universal", "validity_edges": "universal",
    # the asymptotes, Eqs. (11) and (12)
    "k_small_beta": "asymptotics", "k_large_beta": "asymptotics",
    # physical units: scales after Eq. (9), Eq. (14)
    "impact": "scales", "DimensionalImpact": "scales", "impact_duration": "scales",
    # beyond the paper: Kelvin-Voigt (DEM codes) and the full hereditary model, Eqs. (1)-(6)
    # solve_hereditary: the fast solver (method="fast", also solve_hereditary_fast); Radau's
    # reference as method="radau" or solve_hereditary_reference
    "solve_kelvin_voigt": "kelvin_voigt", "solve_hereditary": "hereditary_methods",
    "solve_hereditary_reference": "hereditary", "solve_hereditary_fast": "hereditary_fast",
    "solve_hereditary_fast_batch": "hereditary_fast",
    # the ladder one level up: (7) + the universal curve, or the full hereditary model
    "restitution": "ladder", "Restitution": "ladder",
    # the material laws, one home (hereditary.Prony, ladder.Eq10Law re-export them)
    "ConstantLaw": "laws", "Eq10Law": "laws", "Prony": "laws", "prony_from_spectrum": "laws",
    # your own material (issue 22): DMA master curves, relaxation curves, Prony series, Abaqus
    # cards, laws -> restitution through the ladder; the loss-tangent rule
    "read_material": "material_files", "restitution_from_file": "material_files",
    "MaterialData": "material_files", "dynamic_moduli": "loss_tangent",
    "tan_delta": "loss_tangent",
    # your own impact data
    "read_impacts": "measurements.read", "invert_impacts": "measurements.invert",
    "invert_file": "runs",
    # the spectrum from impacts without a family (issue 23)
    "invert_prony": "measurements.prony_fit", "read_prony": "measurements.prony_fit",
    "hereditary_sensitivities": "hereditary_fast", "reduce_prony": "prony_reduce",
    # the independent high-precision reference of Eqs. (8)-(9)
    "reference_impact": "reference",
}

__all__ = ["__version__", *API]

# before any module compiles with numba: a writable cache directory, or a warning (issue 16)
from ._numba_cache import configure as _configure_numba_cache  # noqa: E402

_configure_numba_cache()


def _version() -> str:
    """The installed distribution's version (importlib.metadata costs ~0.1 s: read on first
    use, not at import)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("viscoimpact")
    except PackageNotFoundError:  # pragma: no cover - a source tree without install
        return "0+unknown"


def __getattr__(name: str):
    if name == "__version__":
        value = globals()["__version__"] = _version()
        return value
    module = API.get(name)
    if module is None:
        raise AttributeError(f"module 'viscoimpact' has no attribute {name!r}")
    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
