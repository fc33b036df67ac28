$schema: "https://json-schema.org/draft/2020-12/schema"
description: Fig. 2, the restitution coefficient K(beta) and the validity of Eqs. (11), (12).
type: object
additionalProperties: false
required: [beta_min, beta_max, n_beta, rtol, validity_tolerance, served_tolerance]
properties:
  beta_min:
    description: >
      Smallest beta of the log-spaced grid.  The solver is verified for s = g2/g1^(3/5) in
      [1e-6, 1e6], i.e. beta in about [3e-7, 2e6].
    type: number
    minimum: 1.0e-6
    maximum: 1.0e+6
  beta_max:
    description: Largest beta of the grid; must exceed beta_min.
    type: number
    minimum: 1.0e-6
    maximum: 1.0e+6
  n_beta:
    description: Number of grid points (log-spaced, both ends included).
    type: integer
    minimum: 2
    maximum: 100000
  rtol:
    description: >
      Local relative tolerance of a Taylor step; viscoimpact.model.solve_impact accepts
      [1e-16, 1e-2) and defaults to 1e-15.
    type: number
    minimum: 1.0e-16
    exclusiveMaximum: 1.0e-2
  validity_tolerance:
    description: >
      Relative deviation |K_asymptote - K| / K within which an asymptote counts as valid
      (the paper: "with an accuracy of the order of 10%").  Also the bound for the
      low-viscosity law (13) in E_d drawn in Fig. 3c and quoted in its caption (fig3_plot
      only: changing it does not solve again).
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
  served_tolerance:
    description: >
      Relative error in K allowed for the curve served by the cheapest model that meets it
      (Eq. 11, Eq. 12, the universal-curve interpolant or the solver; viscoimpact.universal.
      k_to_tolerance), stored beside the solver's K with the model and bound of each point.
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
