"""Bring your own impact data: read ball-drop measurements and invert them as the paper does
for butyl rubber (README, docs/own-data.md).

* :mod:`.read`: the CSV format and its checks (file, line and column named);
* :mod:`.fit`: the one fitting path: forward models (approx7, full), material
  parametrisations (constant, eq10, ...; :func:`.fit.register`), the least-squares driver and
  its covariance;
* :mod:`.invert`: beta of each impact from K through the universal curve (Fig. 2), the law
  beta = (T/t_i)^q, G_i from Eq. (14), C and H from Eq. (10);
* :mod:`.dataset`: the results as an xarray Dataset beside the paper's BR law;
* :mod:`.bootstrap`: pairs bootstrap of T, q, C;
* :mod:`.synthetic`: the forward model and the shipped synthetic example.

The names below are imported on first use, so that importing one submodule (what a rule
declares) does not import the others.
"""

from importlib import import_module

API = {
    "MeasurementsError": "read", "Impacts": "read", "read_impacts": "read",
    "check_entries": "entries", "REQUIRED_COLUMNS": "read", "BR_SYNTHETIC_CSV": "read",
    "BetaFit": "invert", "fit_beta_law": "invert", "fit_constant": "invert",
    "Inversion": "invert", "invert_impacts": "invert", "modulus_from_duration": "invert",
    "paper_br_law": "invert",
    "spectrum_dataset": "dataset", "spectrum_fit": "dataset", "time_grid": "dataset",
    "FitResult": "fit", "Parametrisation": "fit", "ForwardModel": "fit",
    "PARAMETRISATIONS": "fit", "FORWARD_MODELS": "fit", "register": "fit",
    "bootstrap": "bootstrap", "bootstrap_dataset": "bootstrap",
    "forward_impacts": "synthetic", "write_impacts_csv": "synthetic",
    "br_synthetic_rows": "synthetic", "regenerate_br_synthetic_csv": "synthetic",
}
__all__ = list(API)


def __getattr__(name: str):
    module = API.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{module}", __name__), name)


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
