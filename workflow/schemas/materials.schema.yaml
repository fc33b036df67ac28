$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Material data files and the quantities the paper does not give (Figs. 3, 4 and the
  replication table).  A path is viscoimpact:NAME (shipped in data/),
  absolute, or relative to the working directory (docs/paths.md); a missing file stops the
  run before any job, naming the key, the path and the folder it was looked for in.
type: object
additionalProperties: false
required: [data_file, ed_table, poisson_ratio_glassy, poisson_ratio_rubber, density_steel,
           nr_duration_for_H]
properties:
  data_file:
    description: >
      YAML file of every material quantity the paper quotes, each with the sentence it comes
      from (viscoimpact.materials.load_materials).
    type: string
    minLength: 1
    x-data-file: true
  ed_table:
    description: >
      CSV of the specific dissipated energy E_d(U0) of PMMA and PS spheres (Fig. 3; columns
      material, diameter_mm, speed_m_s, Ed_J_kg, reconstructed).  The shipped table is sampled
      from the published fits of Okuda & Choi (their measurements are not available).
    type: string
    minLength: 1
    x-data-file: true
  poisson_ratio_glassy:
    description: >
      Poisson ratio of glassy PMMA and PS in Eq. (13) (not given by the paper).  Default 0.5:
      with Eq. (13), the static shear modulus, R = d/2 and law III (c = 0.0831) the paper's
      PMMA eta_i ~ 1.1e3 Pa s is reproduced only for 0.46 <= nu <= 0.5 (0.5 gives 1.11e3); a
      handbook glassy value 0.35-0.40 gives 1.2e3-1.24e3.  Set 0.35 for the physical polymer.
    type: number
    minimum: 0.0
    maximum: 0.5
  poisson_ratio_rubber:
    description: >
      Poisson ratio of NR and BR (not given).  Default 0.5: rubber is practically
      incompressible; it makes the minute shear modulus G_e = E/(2(1+nu)) = E/3 of the printed
      tensile moduli, the reading that reproduces the BR viscosities 2.3e3 and 5.7e3 Pa s.
    type: number
    minimum: 0.0
    maximum: 0.5
  density_steel:
    description: >
      Density of the steel balls of Southern & Thomas, kg/m^3 (not given); needed for the ball
      mass M in (M^2/(R U0))^(1/5) of Fig. 4a and Eq. (14).  Default 7.8e3, typical carbon and
      bearing steel (7.8e3-7.85e3).
    type: number
    x-quantity: density
    minimum: 1.0e+3
    maximum: 2.0e+4
  nr_duration_for_H:
    description: >
      Impact duration t_i (s) at which the NR estimate H(t_i) ~ eta_i/t_i is evaluated (the
      paper does not say).  Default 2e-3 s: the paper's two numbers, eta_i ~ 50 Pa s and
      H ~ 2.5e4 Pa, imply t_i = 2e-3 s, inside the quoted durations 1e-3..2e-2 s.
    type: number
    x-quantity: time
    minimum: 1.0e-15
    maximum: 1.0
