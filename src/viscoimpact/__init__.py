"""viscoimpact: replication of 'Collision of polymer particle with rigid barrier' (1986)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("viscoimpact")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0+unknown"

__all__ = ["ImpactResult", "__version__", "solve_impact"]


def __getattr__(name: str):
    """``viscoimpact.solve_impact`` and ``ImpactResult``, imported on first use: a job that
    only plots or writes files does not pay for numba and the solver (0.3 s a process)."""
    if name in ("ImpactResult", "solve_impact"):
        from .model import ImpactResult, solve_impact

        return {"ImpactResult": ImpactResult, "solve_impact": solve_impact}[name]
    raise AttributeError(f"module 'viscoimpact' has no attribute {name!r}")
