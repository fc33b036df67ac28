"""The material laws of the package, in one place: the relaxation moduli a half-space can have.

* :class:`ConstantLaw` (alias :data:`KelvinVoigt`): constant G_i and eta_i, G(t) = eta_i
  delta(t) + G_i, a spring beside a dashpot.  Approximation (7) is then exact: Eqs. (8)-(9) are
  its full model (and :func:`viscoimpact.solve_kelvin_voigt` the same solid with the force's
  other end condition).
* :class:`Eq10Law`: the paper's Eq. (10), beta = (T/t)^q, G_i = C (1 + beta)^((1-q)/q).
* :class:`Prony`: a discrete spectrum G(t) = g_inf + sum_k G_k exp(-t/lambda_k), what the full
  hereditary model (:func:`viscoimpact.solve_hereditary_fast`) solves;
  :func:`prony_from_spectrum` discretises a continuous spectrum H into one.

Every law answers :meth:`approx7_moduli` (G_i(t), eta_i(t) of approximation (7), callables of t
in s), which is what :func:`viscoimpact.ladder.impact_approx7` takes.  The old homes
(``viscoimpact.hereditary.Prony``, ``viscoimpact.hereditary.prony_from_spectrum``,
``viscoimpact.ladder.Eq10Law``) re-export these names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

import numpy as np
from scipy.integrate import quad

from .spectrum import effective_viscosity, relaxation_modulus, spectrum

#: Prony discretisation of an Eq. (10) law: modes per decade (viscoimpact.ladder)
PER_DECADE = 3


def _positive_finite(owner: str, name: str, v) -> None:
    if not (isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)
            and math.isfinite(v) and v > 0):
        raise ValueError(f"{owner}: {name} must be finite and > 0; got {v!r}")


@dataclass(frozen=True)
class ConstantLaw:
    """Constant moduli: G(t) = ``eta`` delta(t) + ``G`` (``G`` Pa > 0, ``eta`` Pa s >= 0), the
    Kelvin-Voigt solid of Eqs. (8)-(9)."""

    G: float
    eta: float

    def __post_init__(self):
        _positive_finite("ConstantLaw", "G", self.G)
        if not (isinstance(self.eta, (int, float, np.floating, np.integer))
                and math.isfinite(self.eta) and self.eta >= 0):
            raise ValueError(f"ConstantLaw: eta must be finite and >= 0; got {self.eta!r}")

    def G_i(self, t):
        """G_i(t) = G, Pa."""
        return np.full(np.shape(t), float(self.G)) if np.ndim(t) else float(self.G)

    def eta_i(self, t):
        """eta_i(t) = eta, Pa s."""
        return np.full(np.shape(t), float(self.eta)) if np.ndim(t) else float(self.eta)

    def approx7_moduli(self):
        return self.G_i, self.eta_i


#: the constant-moduli law is a Kelvin-Voigt solid
KelvinVoigt = ConstantLaw


@dataclass(frozen=True)
class Prony:
    """Relaxation modulus G(t) = g_inf + sum_k G[k] exp(-t/lam[k]) (Pa, s)."""

    g_inf: float
    G: np.ndarray
    lam: np.ndarray

    def __post_init__(self):
        G = np.atleast_1d(np.asarray(self.G, dtype=float))
        lam = np.atleast_1d(np.asarray(self.lam, dtype=float))
        if G.shape != lam.shape or G.ndim != 1:
            raise ValueError("Prony: G and lam must be 1-d arrays of the same length")
        if not (np.isfinite(self.g_inf) and self.g_inf > 0):
            raise ValueError(f"Prony: g_inf must be finite and > 0; got {self.g_inf!r}")
        if np.any(~np.isfinite(G) | (G < 0)) or np.any(~np.isfinite(lam) | (lam <= 0)):
            raise ValueError("Prony: G must be >= 0 and lam > 0, all finite")
        object.__setattr__(self, "G", G)
        object.__setattr__(self, "lam", lam)

    def modulus(self, t) -> np.ndarray:
        """G(t)."""
        t = np.asarray(t, dtype=float)
        return self.g_inf + np.sum(self.G * np.exp(-t[..., None] / self.lam), axis=-1)

    def approx7(self, t_i) -> tuple[np.ndarray, np.ndarray]:
        """Approximation (7) on the discrete spectrum: modes slower than t_i are elastic,
        G_i = g_inf + sum_{lam_k >= t_i} G_k; faster ones viscous, eta_i = sum G_k lam_k."""
        t = np.asarray(t_i, dtype=float)[..., None]
        slow = self.lam >= t
        return (self.g_inf + np.sum(np.where(slow, self.G, 0.0), axis=-1),
                np.sum(np.where(slow, 0.0, self.G * self.lam), axis=-1))

    def approx7_moduli(self):
        """(G_i(t), eta_i(t)) of (7) as float-valued callables of t (s)."""
        return (lambda t: float(self.approx7(t)[0])), (lambda t: float(self.approx7(t)[1]))


def prony_from_spectrum(H, lam_min: float, lam_max: float, per_decade: int, g_eq: float,
                        eta_extra: float = 0.0, lam_fast: float | None = None) -> Prony:
    """Prony series for G(t) = g_eq + eta_extra delta(t) + int H(lam) exp(-t/lam) dln lam.

    Modes at the midpoints of ``per_decade`` log intervals per decade of [lam_min, lam_max]
    with G_k = H(lam_k) dln lam (the midpoint rule in ln lam); the spectrum above lam_max is
    elastic on impact times and is added to G_inf; below lam_min it is viscous and, with
    ``eta_extra``, is lumped into one fast mode at ``lam_fast`` (default lam_min/10) with
    G lam = eta_extra + int_0^lam_min H dlam.
    """
    if not (0 < lam_min < lam_max) or int(per_decade) < 1:
        raise ValueError("need 0 < lam_min < lam_max and per_decade >= 1")
    n = int(np.ceil(np.log10(lam_max / lam_min) * per_decade))
    d = np.log(lam_max / lam_min) / n
    lam = lam_min * np.exp((np.arange(n) + 0.5) * d)
    G = np.asarray(H(lam), dtype=float) * d

    def integral(f, a, b):
        return quad(f, a, b, limit=400, epsabs=0.0, epsrel=1e-12)[0]

    g_inf = g_eq + integral(lambda x: float(H(np.exp(x))), np.log(lam_max), np.log(lam_max) + 80)
    eta = eta_extra + integral(lambda x: float(H(np.exp(x))) * np.exp(x), np.log(lam_min) - 80,
                               np.log(lam_min))
    if eta > 0:
        lf = lam_min / 10 if lam_fast is None else float(lam_fast)
        lam = np.concatenate([[lf], lam])
        G = np.concatenate([[eta / lf], G])
    return Prony(g_inf=float(g_inf), G=G, lam=lam)


@dataclass(frozen=True)
class Eq10Law:
    """The relaxation law of Eq. (10): beta(t) = (T/t)^q, G_i = C (1 + beta)^((1-q)/q),
    H = (1-q) G_i/(1 + (t/T)^q), eta_i = C T (1 + (t/T)^q)^((1-q)/q); ``T`` (s) > 0,
    0 < ``q`` < 1, ``C`` (Pa, the equilibrium modulus) > 0.  ``dashpot``: keep the Newtonian
    part eta_i(0) = C T that Eq. (10) implies (see viscoimpact.replication.approx7)."""

    T: float
    q: float
    C: float
    dashpot: bool = True

    def __post_init__(self):
        for name in ("T", "C"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v)
                    and v > 0):
                raise ValueError(f"Eq10Law: {name} must be finite and > 0; got {v!r}")
        q = self.q
        if not (isinstance(q, (int, float, np.floating)) and math.isfinite(q) and 0 < q < 1):
            raise ValueError(f"Eq10Law: q must lie in (0, 1); got {q!r}")

    def G_i(self, t):
        """G_i(t) of (7), Pa."""
        return relaxation_modulus(t, self.T, self.q, self.C)

    def eta_i(self, t):
        """eta_i(t) of (7), Pa s (without C T when the dashpot is dropped)."""
        eta = effective_viscosity(t, self.T, self.q, self.C)
        return eta if self.dashpot else eta - self.C * self.T

    def prony(self, lam_min: float, lam_max: float, per_decade: int = PER_DECADE) -> Prony:
        """Prony series of C [+ C T delta] + int H exp(-t/lambda) dln lambda on
        [lam_min, lam_max] s (tails lumped: prony_from_spectrum)."""
        H = partial(spectrum, T=self.T, q=self.q, C=self.C)
        return prony_from_spectrum(H, lam_min, lam_max, per_decade, self.C,
                                   eta_extra=self.C * self.T if self.dashpot else 0.0)

    def approx7_moduli(self):
        return self.G_i, self.eta_i
