$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Beyond the paper: the full hereditary impact, Eqs. (1)-(6), against approximation (7), for
  steel balls on the paper's butyl rubber (ball diameters, speed range and material constants
  from data/materials.yaml) and for a one-mode solid.
type: object
additionalProperties: false
required: [diameters, n_speeds, lam_min, lam_max, per_decade, dashpot, rtol, tolerance,
           one_mode_g1, one_mode_lam_min, one_mode_lam_max, one_mode_n_lam]
properties:
  diameters:
    description: >
      Steel ball diameters (m), or "fig4b" for the six diameters of Fig. 4b
      (data/materials.yaml).
    oneOf:
      - const: fig4b
      - type: array
        minItems: 1
        items: {type: number, x-quantity: length, minimum: 1.0e-9, maximum: 1.0}
  n_speeds:
    description: Impact speeds, log-spaced over the experiments' range (0.03-1.7 m/s).
    type: integer
    minimum: 2
    maximum: 50
  lam_min:
    description: Shortest Prony relaxation time (s); the spectrum below is lumped into one mode.
    type: number
    x-quantity: time
    minimum: 1.0e-14
    maximum: 1.0e-4
  lam_max:
    description: Longest Prony relaxation time (s); the spectrum above is added to G_inf.
    type: number
    x-quantity: time
    minimum: 1.0e-1
    maximum: 1.0e+8
  per_decade:
    description: Prony modes per decade of relaxation time (midpoint rule in ln lambda).
    type: integer
    minimum: 1
    maximum: 12
  dashpot:
    description: >
      Keep the Newtonian part C T implied by Eq. (10) (eta_i -> C T as t -> 0), so that (7) on
      this material gives the paper's G_i and eta_i exactly.
    type: boolean
  rtol:
    description: >
      Local tolerance of the fast hereditary solver (viscoimpact.solve_hereditary_fast, which
      accepts [1e-12, 1e-2]) on the dimensionless u, y of both stages.
    type: number
    minimum: 1.0e-12
    exclusiveMaximum: 1.0e-3
  tolerance:
    description: Relative difference within which (7) counts as agreeing (table verdicts).
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
  one_mode_g1:
    description: G_1/G_inf of the one-mode solids.
    type: array
    minItems: 1
    items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+3}
  one_mode_lam_min:
    description: Smallest lambda/t0 of the one-mode chart (t0 the time scale of Eqs. 8-9).
    type: number
    minimum: 1.0e-5
    maximum: 1.0e+5
  one_mode_lam_max:
    description: Largest lambda/t0 of the one-mode chart; must exceed one_mode_lam_min.
    type: number
    minimum: 1.0e-5
    maximum: 1.0e+5
  one_mode_n_lam:
    description: Number of lambda values (log-spaced).
    type: integer
    minimum: 2
    maximum: 200
