$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Beyond the paper: the paper's two-stage model (Eqs. 8-9) against the Kelvin-Voigt Hertz
  impact (no attraction, and attraction to y = 0) on a grid of s = g2/g1^(3/5).
type: object
additionalProperties: false
required: [s_min, s_max, n_s, rtol, thresholds, laws_materials, laws_n_speeds, laws_tolerances]
properties:
  s_min:
    description: Smallest s of the log-spaced grid (solvers verified for s >= 1e-6).
    type: number
    minimum: 1.0e-6
    maximum: 1.0e+6
  s_max:
    description: >
      Largest s; must exceed s_min.  The Kelvin-Voigt variant with attraction is computed up to
      s = 300 only (NaN beyond, where K < 1e-25).
    type: number
    minimum: 1.0e-6
    maximum: 1.0e+6
  n_s:
    description: Number of grid points (log-spaced, both ends included).
    type: integer
    minimum: 2
    maximum: 100000
  rtol:
    description: Local relative tolerance of the Taylor steps (both solvers accept [1e-16, 1e-2)).
    type: number
    minimum: 1.0e-16
    exclusiveMaximum: 1.0e-2
  thresholds:
    description: >
      Relative differences in K at which to report where the Kelvin-Voigt K first departs
      from the paper's, at equal s and at equal beta.
    type: array
    minItems: 1
    items:
      type: number
      exclusiveMinimum: 0
      exclusiveMaximum: 1
  laws_materials:
    description: >
      The paper's materials whose impacts (their balls and speeds, data/materials.yaml) the
      contact laws of DEM and multibody codes are compared on (results/models/contact_laws.nc).
    type: array
    minItems: 1
    uniqueItems: true
    items:
      type: string
      enum: [BR, NR, PMMA, PS]
  laws_n_speeds:
    description: Number of log-spaced speeds over each material's experimental range.
    type: integer
    minimum: 3
    maximum: 1000
  laws_tolerances:
    description: >
      Relative errors in e and t_c for which the adequacy table gives the speed range where
      each law is within them (results/models/contact_laws_adequacy.csv).
    type: array
    minItems: 1
    items:
      type: number
      exclusiveMinimum: 0
      exclusiveMaximum: 1
