"""Dimensional scales of Eqs. (8)-(9) and the impact duration of Eq. (14).

Scales (paper, after Eq. 9)::

    omega = [pi kappa (1-nu) rho U0^2 / (2 G0)]^{2/5},   t0 = omega R / U0,   h0 = omega R,
    a0 = omega^{1/2} R,   F0 = 8 G0 R^2 omega^{3/2} / (3 (1-nu)),
    g1 = G_i / G0,   g2 = eta_i / (G0 t0),

with ``kappa = 3 M / (4 pi rho R^3)`` (1 for a homogeneous sphere of radius R).  Only the
product ``pi kappa rho = 3 M / (4 R^3)`` enters, so a rigid ball of mass M on a polymer barrier
(Southern & Thomas [11]) is covered by passing ``M`` instead of ``rho``.

The scaling of Eqs. (8)-(9) gives ``t_i = t0 g1^{-2/5} tau_i(1, s)``, ``s = g2/g1^{3/5}``, i.e.
(the formula printed before Eq. (11) has ``U0`` where ``U0^2`` is needed for a time)::

    t_i = [pi kappa (1-nu) rho U0^2 / (2 G_i)]^{2/5} (R/U0) tau_i(1, s)
        = tau_i(1, s) [3 (1-nu) / (8 G_i)]^{2/5} (M^2 / (R U0))^{1/5},          Eq. (14)

since ``g1^{3/5} beta / g2 = 1 / tau_i(1, s)``.

:func:`impact` is the dimensional API: SI in (R the ball's radius of curvature), t_i, t_m, h_m,
K, e = sqrt(K), beta, s out, every argument checked by name before the solver runs, and a
warning beyond the small-strain bound ``rho U0^2 / (2 G_i) <= SMALL_STRAIN_BOUND``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, fields

import numpy as np
from scipy.special import beta as _B

from .checks import bounded
from .model import S_MAX, solve_impact

#: tau_i(1, 0) = (4/5)^{3/5} B(2/5, 1/2), Hertz's elastic impact (text before Eq. 11)
HERTZ_TAU_I = (4 / 5) ** (3 / 5) * float(_B(2 / 5, 1 / 2))


def sphere_mass(R, rho) -> np.ndarray:
    """Mass of a homogeneous sphere of radius R and density rho."""
    return 4.0 / 3.0 * np.pi * np.asarray(rho, float) * np.asarray(R, float) ** 3


def shape_factor(M, R, rho) -> np.ndarray:
    """kappa = 3 M / (4 pi rho R^3) of the omega scale (1 for a sphere)."""
    R = np.asarray(R, float)
    return 3.0 * np.asarray(M, float) / (4.0 * np.pi * np.asarray(rho, float) * R**3)


def _pi_kappa_rho(R, rho, M) -> np.ndarray:
    if (rho is None) == (M is None):
        raise ValueError("give exactly one of rho (homogeneous sphere) or M (particle mass)")
    if M is not None:
        return 3.0 * np.asarray(M, float) / (4.0 * np.asarray(R, float) ** 3)
    return np.pi * np.asarray(rho, float)


def omega(U0, G0, R, nu, *, rho=None, M=None) -> np.ndarray:
    """omega = [pi kappa (1-nu) rho U0^2 / (2 G0)]^{2/5} (after Eq. 9)."""
    pkr = _pi_kappa_rho(R, rho, M)
    return (pkr * (1.0 - np.asarray(nu, float)) * np.asarray(U0, float) ** 2
            / (2.0 * np.asarray(G0, float))) ** 0.4


@dataclass(frozen=True)
class Scales:
    """Scales t0, h0, a0, F0 and the small parameter omega for a modulus scale G0 (Eq. 8)."""

    G0: np.ndarray
    omega: np.ndarray
    t0: np.ndarray
    h0: np.ndarray
    a0: np.ndarray
    F0: np.ndarray


def scales(G0, R, U0, nu, *, rho=None, M=None) -> Scales:
    """The dimensional scales of Eqs. (8)-(9) for modulus scale ``G0``."""
    R = np.asarray(R, float)
    w = omega(U0, G0, R, nu, rho=rho, M=M)
    G0 = np.asarray(G0, float)
    return Scales(
        G0=G0, omega=w, t0=w * R / np.asarray(U0, float), h0=w * R, a0=np.sqrt(w) * R,
        F0=8.0 * G0 * R**2 * w**1.5 / (3.0 * (1.0 - np.asarray(nu, float))),
    )


def dimensionless_moduli(G_i, eta_i, sc: Scales) -> tuple[np.ndarray, np.ndarray]:
    """g1 = G_i/G0, g2 = eta_i/(G0 t0) (after Eq. 9)."""
    return np.asarray(G_i, float) / sc.G0, np.asarray(eta_i, float) / (sc.G0 * sc.t0)


def similarity_parameter(G_i, eta_i, R, U0, nu, *, rho=None, M=None) -> np.ndarray:
    """s = g2/g1^{3/5}, free of G0 (Eqs. 8-9 scaling):
    s = eta_i U0^{1/5} [2/(pi kappa (1-nu) rho)]^{2/5} / (R G_i^{3/5})."""
    pkr = _pi_kappa_rho(R, rho, M)
    return (np.asarray(eta_i, float) * np.asarray(U0, float) ** 0.2
            * (2.0 / (pkr * (1.0 - np.asarray(nu, float)))) ** 0.4
            / (np.asarray(R, float) * np.asarray(G_i, float) ** 0.6))


def paper_modulus_scale(G_i, eta_i, R, U0, nu, *, rho=None, M=None) -> np.ndarray:
    """The paper's scale G0 = G_i + eta_i/t0 (so g1 + g2 = 1), for G_i > 0.

    With g2 = 1 - g1 and s = g2/g1^{3/5} fixed by the data, g1 solves (1 - g1) = s g1^{3/5};
    Newton from g1 = (1+s)^{-5/3} (where the convex residual is >= 0) converges monotonically.
    """
    s = np.asarray(similarity_parameter(G_i, eta_i, R, U0, nu, rho=rho, M=M), float)
    g1 = (1.0 + s) ** (-5.0 / 3.0)
    for _ in range(100):
        h = 1.0 - g1 - s * g1**0.6
        step = h / (1.0 + 0.6 * s * g1**-0.4)
        g1 = g1 + step
        if np.all(np.abs(step) <= 1e-16 * g1):
            break
    return np.asarray(G_i, float) / g1


#: Largest dynamic head ``rho U0^2 / (2 G_i)`` that :func:`impact` treats as small strain.
#: The paper's model (quasistatic contact, linear viscoelasticity) needs ``rho U0^2 <= G(t_i)``
#: (introduction, and after Eq. 6); the experiments it compares with had ``rho U0^2 / 2G <=
#: 0.02`` (Okuda & Choi [10]) and ``<= 0.03`` (Southern & Thomas [11]).  The bound is the larger
#: of the two: the model is confirmed up to there, not beyond.
SMALL_STRAIN_BOUND = 0.03

#: what each argument of :func:`impact` is, for its error messages
_ARGUMENTS = {
    "G_i": "effective shear modulus G_i of the polymer, Pa",
    "eta_i": "effective viscosity eta_i of the polymer, Pa s",
    "R": "radius of curvature R of the ball, m",
    "U0": "impact speed U0, m/s",
    "nu": "Poisson ratio nu of the polymer",
    "rho": "density rho of the ball, kg/m^3",
    "M": "mass M of the ball, kg",
    "G0": "modulus scale G0, Pa",
}


def _check_scales(args: dict, shape: tuple, sc: Scales, g1, g2, s) -> None:
    """The scales of Eqs. (8)-(9) and g1, g2 normal floats: ValueError naming the arguments
    in the user's terms where the non-dimensionalisation overflows or underflows (a speed of
    1e-300 m/s, a density of 1e290 kg/m^3), instead of an error about g1, g2 or a result of
    1e111 s."""
    tiny = np.finfo(float).tiny
    for label, v in (("s", s), ("t0", sc.t0), ("h0", sc.h0), ("g1", g1), ("g2", g2)):
        a = np.broadcast_to(np.asarray(v, float), shape)
        bad = ~np.isfinite(a) | ((a != 0) & (np.abs(a) < tiny))
        if label in ("t0", "h0"):
            bad |= a == 0
        if np.any(bad):
            j = int(np.flatnonzero(bad.ravel())[0])
            raise ValueError(
                f"these values are out of the floating-point range of the solver (its scale "
                f"{label} = {float(a.ravel()[j])!r}): {_values_at(args, shape, j)}; the "
                "physical range of each quantity is in viscoimpact.checks.PHYSICAL_RANGES")


def _values_at(args: dict, shape: tuple, j: int, keys=None) -> str:
    """``name = value`` of the arguments (``keys`` of them) at flat index ``j`` of ``shape``."""
    return ", ".join(f"{k} = {float(np.broadcast_to(args[k], shape).ravel()[j])!r}"
                     for k in (args if keys is None else keys))


def _impact_arguments(G_i, eta_i, R, U0, nu, rho, M, G0) -> tuple[dict, tuple]:
    """The arguments of :func:`impact` given, each real, finite and in range (ValueError
    naming it and the offending value, before any work), and their broadcast shape."""
    if (rho is None) == (M is None):
        raise ValueError("give exactly one of rho (homogeneous sphere) or M (particle mass)")
    given = {"G_i": G_i, "eta_i": eta_i, "R": R, "U0": U0, "nu": nu}
    given.update((k, v) for k, v in (("rho", rho), ("M", M), ("G0", G0)) if v is not None)
    args = {k: bounded(k, v, 0.0, 0.5 if k == "nu" else math.inf,
                       low_open=k not in ("eta_i", "nu"), what=_ARGUMENTS[k])
            for k, v in given.items()}
    try:
        return args, np.broadcast_shapes(*(a.shape for a in args.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {a.shape}" for k, a in args.items())
        raise ValueError(f"the arguments do not broadcast together: shapes {shapes}") from None


def _check_similarity(args: dict, shape: tuple, s) -> None:
    """ValueError where s is beyond ``S_MAX`` (a non-finite s: :func:`_check_scales`)."""
    ok = ~np.isfinite(s) | (s <= S_MAX)
    if not np.all(ok):
        j = int(np.flatnonzero(~ok.ravel())[0])
        raise ValueError(
            f"eta_i too large for G_i, R, U0 and the ball: the similarity parameter s = eta_i "
            f"U0^(1/5) [2/(pi kappa (1-nu) rho)]^(2/5)/(R G_i^(3/5)) = {s.ravel()[j]:.3g} "
            f"exceeds {S_MAX:g} (K < 1e-100; Eq. 12 is exact there), at "
            f"{_values_at(args, shape, j)}")


def _warn_dynamic_head(args: dict, shape: tuple, head) -> np.ndarray:
    """``head <= SMALL_STRAIN_BOUND``; a UserWarning (to impact's caller) where it is not."""
    small = head <= SMALL_STRAIN_BOUND
    if not np.all(small):
        j = int(np.argmax(np.broadcast_to(head, shape).ravel()))
        warnings.warn(
            f"dynamic head rho U0^2/(2 G_i) = {np.max(head):.3g} (at "
            f"{_values_at(args, shape, j, ('G_i', 'U0'))}) exceeds "
            f"SMALL_STRAIN_BOUND = {SMALL_STRAIN_BOUND:g}: the paper's model assumes "
            f"rho U0^2 <= G(t_i) and was confirmed only up to 0.02-0.03; t_i and K are "
            f"outside its small-strain range", UserWarning, stacklevel=3,
        )
    return small


def _shaped(x, shape: tuple[int, ...], scalar: bool):
    """A float (bool) for scalar input, else an array of the broadcast ``shape``."""
    a = np.asarray(x)
    if scalar:
        return a.item()
    return a if a.shape == shape else np.broadcast_to(a, shape).copy()


@dataclass(frozen=True)
class DimensionalImpact:
    """One impact in physical units (SI), from the solver of Eqs. (8)-(9) at the physical
    ``(g1, g2)``.  Every field is a float for scalar input, an array of the arguments'
    broadcast shape otherwise (``scales`` likewise).

    Attributes
    ----------
    t_i : float or ndarray
        Duration of the impact t_i = t0 tau_i, s.
    t_m : float or ndarray
        Instant of maximal deformation t_m = t0 tau_m, s.
    h_m : float or ndarray
        Maximal displacement of the centre of mass h_m = h0 y_m, m.
    K : float or ndarray
        Restitution coefficient of the paper: ratio of the kinetic energies after and before
        the impact.
    beta : float or ndarray
        beta = eta_i / (G_i t_i), the abscissa of the universal curve K(beta) (Fig. 2).
    s : float or ndarray
        Similarity parameter s = g2 / g1^{3/5}, on which alone K depends.
    g1, g2 : float or ndarray
        Dimensionless moduli G_i/G0 and eta_i/(G0 t0) (after Eq. 9).
    scales : Scales
        The scales t0, h0, a0, F0, omega of Eqs. (8)-(9) for the modulus scale G0 used.
    e : float or ndarray
        Coefficient of restitution of velocities e = sqrt(K) = U_rebound/U0 (what DEM codes
        call the restitution coefficient).
    dynamic_head : float or ndarray
        rho U0^2 / (2 G_i), with rho the ball's density (3 M / (4 pi R^3) when M is given).
    small_strain : bool or ndarray of bool
        ``dynamic_head <= SMALL_STRAIN_BOUND``: inside the range in which the paper's model is
        confirmed by experiment.
    """

    t_i: np.ndarray | float
    t_m: np.ndarray | float
    h_m: np.ndarray | float
    K: np.ndarray | float
    beta: np.ndarray | float
    s: np.ndarray | float
    g1: np.ndarray | float
    g2: np.ndarray | float
    scales: Scales
    e: np.ndarray | float
    dynamic_head: np.ndarray | float
    small_strain: np.ndarray | bool


def impact(G_i, eta_i, R, U0, nu, *, rho=None, M=None, G0=None) -> DimensionalImpact:
    """Impact of a ball on a viscoelastic polymer in physical units, by Eqs. (8)-(9).

    The material is approximation (7), G(t) = eta_i delta(t) + G_i; the ball is a sphere of
    radius of curvature ``R`` at the contact (for a homogeneous ball, half its diameter) and
    either density ``rho`` or mass ``M`` (a rigid ball on a polymer barrier, as in Southern &
    Thomas [11], or a polymer particle on a rigid barrier: the equations are the same).  The
    solver runs at g1 = G_i/G0, g2 = eta_i/(G0 t0) and t_i = t0 tau_i etc. are returned; any
    ``G0`` gives the same physical answer up to rounding (the scaling after Eq. 9), the default
    being the paper's G0 = G_i + eta_i/t0 (g1 + g2 = 1).  t_i obeys Eq. (14).

    Parameters
    ----------
    G_i : float or array_like
        Effective shear modulus G_i = G(t_i) of the polymer, Pa; > 0.
    eta_i : float or array_like
        Effective viscosity eta_i of the polymer, Pa s; >= 0 (0 is Hertz's elastic impact).
    R : float or array_like
        Radius of curvature of the ball at the contact, m (the radius, not the diameter); > 0.
    U0 : float or array_like
        Impact speed, m/s; > 0.
    nu : float or array_like
        Poisson ratio of the polymer, in [0, 0.5] (0.5: incompressible rubber).
    rho : float or array_like, optional
        Density of the (homogeneous, spherical) ball, kg/m^3; > 0.  Give exactly one of
        ``rho`` and ``M``.
    M : float or array_like, optional
        Mass of the ball, kg; > 0 (for a ball that is not a homogeneous sphere of radius R).
    G0 : float or array_like, optional
        Modulus scale of the non-dimensionalisation, Pa; > 0.  Default: the paper's
        G_i + eta_i/t0.

    Returns
    -------
    DimensionalImpact
        t_i (s), t_m (s), h_m (m), K, e = sqrt(K), beta, s, g1, g2, the scales, the dynamic
        head rho U0^2/(2 G_i) and the flag ``small_strain``.  Floats for scalar input, arrays
        of the broadcast shape for array input.

    Raises
    ------
    ValueError
        Before any work, naming the argument and its value: a string, bool, complex or
        non-numeric argument; a NaN or infinite one; G_i, R, U0, rho, M or G0 <= 0; eta_i < 0;
        nu outside [0, 0.5]; neither or both of rho and M; arguments that do not broadcast
        together; or an s beyond the solver's range ``model.S_MAX`` (K < 1e-100).

    Warns
    -----
    UserWarning
        When the dynamic head exceeds ``SMALL_STRAIN_BOUND`` (0.03): the paper's model needs
        rho U0^2 <= G(t_i) and was confirmed only up to rho U0^2/2G = 0.02-0.03.
    """
    args, shape = _impact_arguments(G_i, eta_i, R, U0, nu, rho, M, G0)
    scalar = shape == ()
    G_i, eta_i, R, U0, nu = (args[k] for k in ("G_i", "eta_i", "R", "U0", "nu"))
    rho, M, G0 = args.get("rho"), args.get("M"), args.get("G0")
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        s = np.broadcast_to(similarity_parameter(G_i, eta_i, R, U0, nu, rho=rho, M=M), shape)
        if G0 is None:
            G0 = paper_modulus_scale(G_i, eta_i, R, U0, nu, rho=rho, M=M)
        sc = scales(G0, R, U0, nu, rho=rho, M=M)
        g1, g2 = dimensionless_moduli(G_i, eta_i, sc)
    _check_similarity(args, shape, s)
    _check_scales(args, shape, sc, g1, g2, s)
    rho_eff = rho if M is None else 3.0 * M / (4.0 * np.pi * R**3)
    head = dynamic_head(rho_eff, U0, G_i)
    small = _warn_dynamic_head(args, shape, head)
    r = solve_impact(g1, g2)
    beta = np.asarray(eta_i, float) / (np.asarray(G_i, float) * sc.t0 * r.tau_i)
    if scalar:
        sc = Scales(**{f.name: float(getattr(sc, f.name)) for f in fields(Scales)})
    return DimensionalImpact(
        **{k: _shaped(v, shape, scalar) for k, v in (
            ("t_i", sc.t0 * r.tau_i), ("t_m", sc.t0 * r.tau_m), ("h_m", sc.h0 * r.y_m),
            ("K", r.K), ("beta", beta), ("s", r.s), ("g1", g1), ("g2", g2),
            ("e", np.sqrt(r.K)), ("dynamic_head", head), ("small_strain", small))},
        scales=sc,
    )


def mass_speed_variable(M, R, U0) -> np.ndarray:
    """X = (M^2/(R U0))^{1/5}, the abscissa of Fig. 4a, in (kg^2 s/m^2)^{1/5}."""
    return (np.asarray(M, float) ** 2 / (np.asarray(R, float) * np.asarray(U0, float))) ** 0.2


def eq14_duration(tau_i_1s, G_i, X, nu) -> np.ndarray:
    """Eq. (14) solved for t_i: tau_i(1, s) [3(1-nu)/(8 G_i)]^{2/5} X."""
    return (np.asarray(tau_i_1s, float)
            * (3.0 * (1.0 - np.asarray(nu, float)) / (8.0 * np.asarray(G_i, float))) ** 0.4
            * np.asarray(X, float))


def eq14_mass_speed(tau_i_1s, G_i, t_i, nu) -> np.ndarray:
    """Eq. (14) solved for X = (M^2/(R U0))^{1/5}: [8 G_i/(3(1-nu))]^{2/5} t_i / tau_i(1, s)."""
    return (np.asarray(t_i, float) / np.asarray(tau_i_1s, float)
            * (8.0 * np.asarray(G_i, float) / (3.0 * (1.0 - np.asarray(nu, float)))) ** 0.4)


def impact_duration(G_i, eta_i, R, U0, nu, *, rho=None, M=None) -> np.ndarray:
    """t_i by Eq. (14): tau_i(1, s) from the solver at the similarity parameter s."""
    if (rho is None) == (M is None):
        raise ValueError("give exactly one of rho (homogeneous sphere) or M (particle mass)")
    if M is None:
        M = sphere_mass(R, rho)
    s = similarity_parameter(G_i, eta_i, R, U0, nu, M=M)
    return eq14_duration(solve_impact(1.0, s).tau_i, G_i, mass_speed_variable(M, R, U0), nu)


def hertz_duration(G, X, nu) -> np.ndarray:
    """Elastic (Hertz) duration: Eq. (14) with tau_i(1, 0), the straight line of Fig. 4a."""
    return eq14_duration(HERTZ_TAU_I, G, X, nu)


def dynamic_head(rho, U0, G) -> np.ndarray:
    """rho U0^2 / (2 G), the smallness condition quoted for both experiment series."""
    return np.asarray(rho, float) * np.asarray(U0, float) ** 2 / (2.0 * np.asarray(G, float))
