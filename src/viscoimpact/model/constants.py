"""The constants of the impact solver (:mod:`viscoimpact.model`): read by the numba kernels
at compile time, by the native loader and by the Python front, without importing numba."""

#: Taylor order of the integrator (fewest operations per solve at double precision, measured).
ORDER = 24
#: Default local relative tolerance of a Taylor step (the global error it yields is measured
#: against an independent 30-digit reference in the tests: <= 1e-12 relative in K and tau_i).
DEFAULT_RTOL = 1e-15
#: Largest s = g2/g1^{3/5} accepted (K ~ s^{-10/3} < 1e-100 beyond; Eq. 12 is exact there).
S_MAX = 1e30
#: Bound on the number of Taylor steps per stage: no input can hang the solver.
MAX_STEPS = 20000


_OK, _MAXSTEPS, _BADROOT, _NOSTEP = 0, 1, 2, 3
_STATUS = {
    _OK: "ok",
    _MAXSTEPS: f"more than MAX_STEPS = {MAX_STEPS} steps in a stage",
    _BADROOT: "no event root",
    _NOSTEP: "no step size: the Taylor series overflow at every scale tried",
}


#: lanes of the SIMD kernel for large batches, and for batches smaller than _SMALL_BATCH
NL, NL_SMALL = 16, 4
_SMALL_BATCH = 2 * NL
#: points per parallel chunk (at least; each chunk has its own lanes)
_CHUNK = 256
#: consecutive rescalings of H without a step before a point is given up (_NOSTEP)
_MAX_RETRIES = 60


#: per-lane float and integer state of ``kernels._lanes_ws`` (its ``lf``, ``li`` hold nl of each)
LANE_FLOATS, LANE_INTS = 10, 5
