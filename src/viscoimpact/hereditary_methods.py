"""``viscoimpact.solve_hereditary``: the full hereditary impact, Eqs. (1)-(6), by one of its
solvers (issue 21: the public name is the fast solver, the Radau one its explicit reference).

:data:`METHODS` maps each ``method`` to its solver: ``"fast"``, the exponential collocation of
:mod:`viscoimpact.hereditary_fast` compiled with numba (~0.3 ms an impact; also public as
``solve_hereditary_fast``), and ``"radau"``, scipy's Radau IIA of :mod:`viscoimpact.hereditary`
(0.5-3 s an impact; also public as ``solve_hereditary_reference``), the tests' independent
reference.
"""

from __future__ import annotations

from .hereditary import HereditaryResult, Prony, solve_hereditary_reference
from .hereditary_fast import solve_hereditary_fast

#: method -> (solver, its default local tolerance); the fast one accepts rtol in
#: [1e-12, 1e-2], Radau in [1e-13, 1e-3)
METHODS = {"fast": (solve_hereditary_fast, 1e-8), "radau": (solve_hereditary_reference, 1e-9)}


def solve_hereditary(prony: Prony, M: float, R: float, U0: float, nu: float,
                     rtol: float | None = None, n_steps: int | None = None, *,
                     method: str = "fast", reduce: bool | None = None) -> HereditaryResult:
    """Full hereditary impact, Eqs. (1)-(6), of a rigid ball on a viscoelastic half-space.

    Parameters
    ----------
    prony : Prony
        Shear relaxation modulus G(t) (Pa, s); an empty series is Hertz's elastic impact.
    M, R, U0 : float
        Ball mass (kg), radius (m) and impact speed (m/s), scalars (many balls at once:
        :func:`viscoimpact.hereditary_fast.solve_hereditary_fast_batch`).
    nu : float
        Poisson ratio of the solid, in [0, 1).
    rtol : float, optional
        Local tolerance of the method (default 1e-8 fast, 1e-9 Radau: :data:`METHODS`;
        accepted [1e-12, 1e-2] fast, [1e-13, 1e-3) Radau).
    n_steps : int, optional
        Radau only: its stage-1 steps are at most 1/n_steps of the Hertz loading in sigma
        (default 400); the fast solver chooses its steps by ``rtol`` and refuses it.
    method : {"fast", "radau"}
        ``"fast"`` (default): exponential collocation compiled with numba, ~0.3 ms an impact
        (37 BR modes, rtol 1e-6); ``"radau"``: scipy's Radau IIA, 0.5-3 s an impact, the
        independent reference.
    reduce : bool, optional
        Fast only: solve on the series reduced to the modes the impact can tell apart
        (:mod:`viscoimpact.prony_reduce`; default True, K and t_i within ~0.1 rtol of every
        mode); False solves on every mode.

    Returns
    -------
    HereditaryResult
        t_i, t_m (s), h_m, a_m, h_end (m), K, u_end, constraint, steps, t0 (s), tau_i.

    Notes
    -----
    Before issue 21 this name was the Radau solver, ``solve_hereditary(prony, M, R, U0, nu,
    rtol=1e-9, n_steps=400)``; that call is now ``solve_hereditary_reference`` (or
    ``method="radau"``).  The fast solver's former name ``solve_hereditary_fast(prony, M, R,
    U0, nu, rtol=1e-8)`` is the same as this function's default.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {tuple(METHODS)}; got {method!r}")
    solver, default = METHODS[method]
    options = {"rtol": default if rtol is None else rtol}
    if n_steps is not None:
        if method != "radau":
            raise ValueError("n_steps is an option of method='radau' only (the fast solver "
                             f"controls its steps by rtol); got n_steps={n_steps!r}")
        options["n_steps"] = n_steps
    if reduce is not None:
        if method != "fast":
            raise ValueError("reduce is an option of method='fast' only (the Radau reference "
                             f"solves on every mode); got reduce={reduce!r}")
        options["reduce"] = bool(reduce)
    return solver(prony, M, R, U0, nu, **options)
