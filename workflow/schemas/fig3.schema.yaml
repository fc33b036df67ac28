$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Fig. 3, specific dissipated energy E_d(U0) of PMMA and PS: the low-viscosity law (13), the
  fits and the full-solver prediction.  The Snakefile also checks u0_min < u0_max.
type: object
additionalProperties: false
required: [u0_min, u0_max, n_u0, tolerance]
properties:
  u0_min:
    description: Smallest impact speed U0 (m/s) of the log-spaced grid of the lines.
    type: number
    x-quantity: speed
    minimum: 1.0e-9
    maximum: 1.0e+4
  u0_max:
    description: >
      Largest impact speed U0 (m/s); must exceed u0_min.  The quasi-static theory needs
      rho U0^2/(2G) << 1 (about 0.02 at 200 m/s for these polymers).
    type: number
    x-quantity: speed
    minimum: 1.0e-9
    maximum: 1.0e+4
  n_u0:
    description: Number of grid speeds (log-spaced, both ends included).
    type: integer
    minimum: 2
    maximum: 100000
  tolerance:
    description: >
      Relative error allowed in E_d of the full-solver prediction E_d = (1-K) U0^2/2 (K is
      then asked for to tolerance (1-K)/K times smaller, at the point nearest K = 1); each
      point is served by the cheapest model meeting it (viscoimpact.universal.k_to_tolerance),
      and the model and its error bounds are recorded.  Where the K tolerance falls below 1e-11
      (the interpolant's certified error) the points go to the solver.
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
