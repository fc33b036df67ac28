$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Fig. 4 and Eq. (10): butyl rubber G_i, eta_i, H from beta(t_i) = (T/t_i)^q, the impact
  duration against (M^2/(R U0))^(1/5) (Eq. 14) and K against t_i.  The Snakefile also checks
  t_min < t_max.
type: object
additionalProperties: false
required: [t_min, t_max, n_t, tolerance]
properties:
  t_min:
    description: Shortest impact duration t_i (s) of the log-spaced grid.
    type: number
    x-quantity: time
    minimum: 1.0e-7
    maximum: 10.0
  t_max:
    description: Longest impact duration t_i (s); must exceed t_min.
    type: number
    x-quantity: time
    minimum: 1.0e-7
    maximum: 10.0
  n_t:
    description: Number of grid durations (log-spaced, both ends included).
    type: integer
    minimum: 2
    maximum: 100000
  tolerance:
    description: >
      Relative error allowed in K of the BR curve K(beta(t_i)) of Fig. 4b (cheapest model
      meeting it, viscoimpact.universal.k_to_tolerance; model and bound are recorded).
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
