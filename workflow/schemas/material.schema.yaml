$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Beyond the paper (issue 22): steel balls on a material given by a DMA master curve
  (viscoimpact.material_files; docs/your-material.md), through the full model, (7), the
  loss-tangent rule and a fitted Kelvin-Voigt solid.
type: object
additionalProperties: false
required: [file, poisson_ratio, diameters_mm, speed_min, speed_max, n_speeds, tolerance,
           calibration]
properties:
  file:
    description: >
      The master curve (pyvisco's CSV: names row, units row; f in Hz or omega in rad/s;
      E_stor/E_loss or G_stor/G_loss in Pa, kPa, MPa or GPa).  viscoimpact:NAME is shipped in
      the package (default: the SYNTHETIC BR master curve of Eq. 10), any other path is relative
      to the working directory.
    type: string
    minLength: 1
  poisson_ratio:
    description: Poisson ratio of the material (tensile to shear, and the impact), in [0, 0.5].
    type: number
    minimum: 0
    maximum: 0.5
  diameters_mm:
    description: Steel ball diameters, mm (one line colour each in the figure).
    type: array
    items: {type: number, exclusiveMinimum: 0, maximum: 1000}
    minItems: 1
    maxItems: 5
  speed_min:
    description: Lowest impact speed (m/s) of the log-spaced speeds.
    type: number
    x-quantity: speed
    minimum: 1.0e-9
    maximum: 1.0e+4
  speed_max:
    description: Highest impact speed (m/s); must exceed speed_min.
    type: number
    x-quantity: speed
    minimum: 1.0e-9
    maximum: 1.0e+4
  n_speeds:
    description: Speeds per ball, log-spaced; each costs about 50 ms for the four models.
    type: integer
    minimum: 2
    maximum: 100
  tolerance:
    description: >
      Relative error in K and t_i allowed to the ladder (viscoimpact.restitution), in
      [1e-4, 0.3] (viscoimpact.ladder.TOL_RANGE): which rung serves.
    type: number
    minimum: 1.0e-4
    maximum: 0.3
  calibration:
    description: >
      Recompute the loss-tangent rung's calibration set (90 scenes, ~5 s) for panel (f).
    type: boolean
