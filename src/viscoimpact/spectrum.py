"""Relaxation characteristics from beta(t_i), Eq. (10), and the data of Fig. 4.

From ``eta_i = G_i t_i beta`` and ``-t_i dG_i/dt_i = H(t_i) = d eta_i/dt_i`` the paper derives::

    d ln G_i / dt_i = -(1 + d ln beta / d ln t_i) beta / ((1 + beta) t_i).

For ``beta = (T/t_i)^q`` this integrates (with ``G_i -> C`` as ``t_i -> inf``) to::

    G_i   = C (1 + beta)^{(1-q)/q},
    eta_i = C T [1 + (t_i/T)^q]^{(1-q)/q},
    H     = (1-q) G_i / (1 + (t_i/T)^q),                                         Eq. (10)

The print has the exponent ``1 - q`` in G_i and eta_i; that does not satisfy the relation above
(nor eta_i = beta G_i t_i) and misses the paper's own BR numbers (see the tests).  H as printed
is right.  The local log-log slope of H is ``-((1-q) beta + q)/(1 + beta)``.

Which modulus: the paper's BR numbers (G/G_e 2.7 -> 1.6, eta_i 2.3e3 -> 5.7e3 Pa s over
2e-3..2e-2 s) follow with C = 0.87 G_e only if G_e is the *shear* minute modulus E/3 of the
incompressible rubber (E = 1.4e6 Pa tensile); the Fig. 4a legend "G = 1.4e6 Pa" is that tensile
modulus: as a shear modulus its Hertz line would cross the viscoelastic curve near 5 ms, against
the text ("calculated values are higher than the experimental ones").

NR (linear law, Eq. 11): ``K = 1 - c11 beta`` with ``beta = (eta_i/G_i)/t_i``.
Fig. 4a: t_i against X = (M^2/(R U0))^{1/5} (Eq. 14); Fig. 4b: K against t_i.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.integrate import quad, solve_ivp

from .energy import eq11_coefficient
from .scales import eq14_mass_speed
from .universal import k_of_beta, s_of_beta, tau_i_of_s


def beta_power_law(t, T, q) -> np.ndarray:
    """beta(t_i) = (T/t_i)^q, the BR fit of Fig. 4b."""
    return (np.asarray(T, float) / np.asarray(t, float)) ** np.asarray(q, float)


def relaxation_modulus(t, T, q, C) -> np.ndarray:
    """G_i(t_i) = C (1 + (T/t_i)^q)^{(1-q)/q}, Eq. (10) with the derived exponent."""
    return C * (1.0 + beta_power_law(t, T, q)) ** ((1.0 - q) / q)


def effective_viscosity(t, T, q, C) -> np.ndarray:
    """eta_i(t_i) = C T (1 + (t_i/T)^q)^{(1-q)/q}, Eq. (10) with the derived exponent."""
    return C * T * (1.0 + (np.asarray(t, float) / T) ** q) ** ((1.0 - q) / q)


def spectrum(t, T, q, C) -> np.ndarray:
    """H(t_i) = (1-q) G_i / (1 + (t_i/T)^q), Eq. (10) (as printed)."""
    return (1.0 - q) * relaxation_modulus(t, T, q, C) / (1.0 + (np.asarray(t, float) / T) ** q)


def relaxation_modulus_printed(t, T, q, C) -> np.ndarray:
    """G_i exactly as printed in Eq. (10): C (1 + (T/t_i)^q)^{1-q} (misprinted exponent)."""
    return C * (1.0 + beta_power_law(t, T, q)) ** (1.0 - q)


def effective_viscosity_printed(t, T, q, C) -> np.ndarray:
    """eta_i exactly as printed in Eq. (10): C T (1 + (t_i/T)^q)^{1-q} (misprinted exponent)."""
    return C * T * (1.0 + (np.asarray(t, float) / T) ** q) ** (1.0 - q)


_CHUNK = 8.0
_X_MAX = 600.0


def _dlog(f: Callable[[float], float], x: float, h: float = 1e-5) -> float:
    return (np.log(f(np.exp(x + h))) - np.log(f(np.exp(x - h)))) / (2.0 * h)


def _dlnG_dlnt(x: float, beta, dlnbeta) -> float:
    b = float(beta(np.exp(x)))
    d = float(dlnbeta(np.exp(x))) if dlnbeta is not None else _dlog(beta, x)
    return -(1.0 + d) * b / (1.0 + b)


def modulus_by_quadrature(t, beta: Callable, C: float,
                          dlnbeta: Callable | None = None) -> np.ndarray:
    """G_i(t_i) by integrating the differential relation before Eq. (10) in ln t from t_i to
    infinity, with G_i(inf) = C; ``beta(t)`` any beta(t_i), ``dlnbeta(t)`` its log-derivative
    (central differences in ln t if omitted)."""
    t = np.atleast_1d(np.asarray(t, float))
    out = np.empty_like(t)

    def integrand(x: float) -> float:
        return -_dlnG_dlnt(x, beta, dlnbeta)

    for k, tk in enumerate(t):
        a = np.log(tk)
        total = 0.0
        while a < _X_MAX:
            piece, _ = quad(integrand, a, a + _CHUNK, epsabs=1e-16, epsrel=1e-13, limit=200)
            total += piece
            a += _CHUNK
            if abs(piece) <= 1e-17 * max(abs(total), 1e-300):
                break
        else:
            raise RuntimeError("beta(t) does not decay: G_i(inf) = C is not reached")
        out[k] = C * np.exp(total)
    return out


def modulus_by_ode(t, beta: Callable, G_ref: float, t_ref: float,
                   dlnbeta: Callable | None = None) -> np.ndarray:
    """G_i(t_i) by solve_ivp (DOP853, rtol 1e-12) of the relation before Eq. (10) in ln t,
    from G_i(t_ref) = G_ref."""
    t = np.atleast_1d(np.asarray(t, float))
    x = np.log(t)
    x0 = np.log(t_ref)
    out = np.empty_like(t)
    for sign in (1.0, -1.0):
        sel = (x - x0) * sign >= 0
        if not np.any(sel):
            continue
        xs = x[sel]
        order = np.argsort(sign * xs)
        span = (x0, float(xs[order][-1]))
        if span[0] == span[1]:
            out[sel] = G_ref
            continue
        sol = solve_ivp(lambda xx, y: [_dlnG_dlnt(xx, beta, dlnbeta)], span, [np.log(G_ref)],
                        method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True)
        out[sel] = np.exp(sol.sol(xs)[0])
    return out


def spectrum_from_modulus(t, G, beta: Callable, dlnbeta: Callable | None = None) -> np.ndarray:
    """H = -t dG/dt = G (1 + d ln beta/d ln t) beta/(1 + beta), the relation before Eq. (10)."""
    t = np.atleast_1d(np.asarray(t, float))
    return np.asarray(G, float) * np.array([-_dlnG_dlnt(np.log(tk), beta, dlnbeta) for tk in t])


def spectrum_local_log_slope(t, T, q) -> np.ndarray:
    """d ln H / d ln t_i of Eq. (10): -((1-q) beta + q)/(1 + beta)."""
    b = beta_power_law(t, T, q)
    return -((1.0 - q) * b + q) / (1.0 + b)


def spectrum_chord_log_slope(t1, t2, T, q) -> np.ndarray:
    """ln(H(t2)/H(t1)) / ln(t2/t1), the mean log-log slope of H over [t1, t2]."""
    return np.log(spectrum(t2, T, q, 1.0) / spectrum(t1, T, q, 1.0)) / np.log(
        np.asarray(t2, float) / np.asarray(t1, float))


def time_of_local_slope(m, T, q) -> np.ndarray:
    """t_i where the negative local slope of ln H equals m (q < m < 1): beta = (m-q)/(1-q-m)."""
    m = np.asarray(m, float)
    b = (m - q) / (1.0 - q - m)
    return T * b ** (-1.0 / q)


def linear_law_restitution(t, eta_over_G) -> np.ndarray:
    """NR line of Fig. 4b, Eq. (11): K = 1 - c11 (eta_i/G_i)/t_i, c11 = 11.136 from the solver."""
    return 1.0 - eq11_coefficient() * np.asarray(eta_over_G, float) / np.asarray(t, float)


def linear_law_ratio(K, t) -> np.ndarray:
    """eta_i/G_i from a measured (t_i, K) by Eq. (11): (1 - K) t_i / c11."""
    return (1.0 - np.asarray(K, float)) * np.asarray(t, float) / eq11_coefficient()


def linear_law_estimates(eta_over_G, G_i, t_i) -> tuple[np.ndarray, np.ndarray]:
    """NR estimates after Eq. (11): eta_i = (eta_i/G_i) G_i and H(t_i) ~ eta_i / t_i."""
    eta = np.asarray(eta_over_G, float) * np.asarray(G_i, float)
    return eta, eta / np.asarray(t_i, float)


def fig4a_viscoelastic(t, T, q, C, nu) -> np.ndarray:
    """X = (M^2/(R U0))^{1/5} giving duration t_i on the BR curve of Fig. 4a (Eq. 14):
    [8 G_i(t_i)/(3(1-nu))]^{2/5} t_i / tau_i(1, s(beta(t_i)))."""
    s = s_of_beta(beta_power_law(t, T, q))
    return eq14_mass_speed(tau_i_of_s(s), relaxation_modulus(t, T, q, C), t, nu)


def fig4b_viscoelastic(t, T, q) -> np.ndarray:
    """K(beta(t_i)) for beta = (T/t_i)^q, the BR curve of Fig. 4b."""
    return k_of_beta(beta_power_law(t, T, q))
