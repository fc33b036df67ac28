$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Beyond the paper: the BR (T, q, C) of Eq. (10) fitted through the full hereditary model,
  Eqs. (1)-(6), to the paper's Fig. 4 curves (stand-in data: the Southern-Thomas measurements
  are not available), at the balls of Fig. 4b (data/materials.yaml).
type: object
additionalProperties: false
required: [n_speeds, t_min, t_max, n_t, rtol, tolerance]
properties:
  n_speeds:
    description: >
      Impact speeds per ball, log-spaced over the experiments' range (0.03-1.7 m/s); each fit
      costs about 0.1 s per model evaluation for 36 impacts.
    type: integer
    minimum: 2
    maximum: 20
  t_min:
    description: Shortest t_i (s) of the spectrum grid of the figure.
    type: number
    x-quantity: time
    minimum: 1.0e-6
    maximum: 1.0
  t_max:
    description: Longest t_i (s) of the spectrum grid; must exceed t_min.
    type: number
    x-quantity: time
    minimum: 1.0e-6
    maximum: 1.0
  n_t:
    description: Number of t_i values (log-spaced) of the spectrum grid.
    type: integer
    minimum: 2
    maximum: 1000
  rtol:
    description: >
      Local tolerance of the fast hereditary solver inside the fit
      (viscoimpact.solve_hereditary_fast accepts [1e-12, 1e-2]); at 1e-4 and looser the error
      in K, t_i (~1e-5 to 1e-4) approaches the fit's sensitivity.
    type: number
    minimum: 1.0e-10
    maximum: 1.0e-4
  tolerance:
    description: >
      Relative difference within which a fitted T, q or C/G_e counts as agreeing with the
      paper's (replication table, rule tolerance).
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
