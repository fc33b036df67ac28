"""solve_hereditary is the fast hereditary solver; Radau is its reference (issue 21 item 9).

Checked against things independent of the dispatch: Hertz's closed form for an elastic
spectrum, and the Radau reference (a different formulation and method) for a one-mode solid."""

from __future__ import annotations

import pytest

import viscoimpact
from viscoimpact.hereditary import Prony, solve_hereditary_reference
from viscoimpact.hereditary_fast import solve_hereditary_fast
from viscoimpact.hereditary_methods import solve_hereditary
from viscoimpact.scales import HERTZ_TAU_I, scales

M, R, U0, NU, GINF = 0.0343, 0.0127, 0.3, 0.5, 4.0e5  # a 2.54 cm steel ball on rubber
T0 = float(scales(GINF, R, U0, NU, M=M).t0)


def test_default_is_the_fast_solver_and_gives_hertz():
    r = solve_hereditary(Prony(GINF, [], []), M, R, U0, NU)
    assert abs(r.K - 1) < 1e-9 and abs(r.tau_i / HERTZ_TAU_I - 1) < 1e-9
    # the former name is the same solver (alias), at the same default tolerance
    assert r == solve_hereditary_fast(Prony(GINF, [], []), M, R, U0, NU)
    assert viscoimpact.solve_hereditary is solve_hereditary
    assert viscoimpact.solve_hereditary_reference is solve_hereditary_reference


@pytest.mark.slow  # one Radau solve
def test_radau_method_is_the_reference_and_agrees_with_the_fast_default():
    p = Prony(GINF, [2.0 * GINF], [0.3 * T0])  # one mode at the impact's time scale
    fast = solve_hereditary(p, M, R, U0, NU, rtol=1e-10)
    radau = solve_hereditary(p, M, R, U0, NU, rtol=1e-10, method="radau")
    assert radau == solve_hereditary_reference(p, M, R, U0, NU, rtol=1e-10)
    assert abs(fast.K / radau.K - 1) < 1e-7 and abs(fast.t_i / radau.t_i - 1) < 1e-7
    assert fast.steps != radau.steps  # two methods, not one under two names


def test_options_of_the_other_method_are_refused():
    p = Prony(GINF, [], [])
    with pytest.raises(ValueError, match="n_steps is an option of method='radau'"):
        solve_hereditary(p, M, R, U0, NU, n_steps=100)
    with pytest.raises(ValueError, match=r"method must be one of \('fast', 'radau'\)"):
        solve_hereditary(p, M, R, U0, NU, method="lsoda")
    with pytest.raises(ValueError, match="rtol"):
        solve_hereditary(p, M, R, U0, NU, rtol=0.5)
