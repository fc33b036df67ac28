$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Bring your own impact data (docs/own-data.md): each entry names a CSV of
  ball-drop or impact measurements (columns ball_diameter_m, ball_density_kg_m3, speed_m_s,
  contact_time_s and K or e) that the pipeline inverts for beta(t_i), G_i, eta_i and H (Eq. 10)
  into results/measurements/<name>/.  Empty by default.  The Snakefile also checks that names
  are unique and that every file exists and is well-formed (viscoimpact.measurements).
type: array
items:
  type: object
  additionalProperties: false
  required: [name, file, poisson_ratio]
  properties:
    name:
      description: >
        Safe identifier (letter first, then letters, digits, _), unique; the results go to
        results/measurements/<name>/.
      type: string
      pattern: "^[A-Za-z][A-Za-z0-9_]*$"
      maxLength: 64
    file:
      description: >
        Path of the CSV: relative to the working directory, absolute, or viscoimpact:NAME for
        a shipped example (viscoimpact:examples/br_synthetic.csv; docs/paths.md).
      type: string
      minLength: 1
    poisson_ratio:
      description: >
        Poisson ratio nu of the impacted polymer (enters Eq. 14 through 3(1-nu)/8); 0.5 for
        incompressible rubber.
      type: number
      minimum: 0
      maximum: 0.5
    bootstrap_resamples:
      description: >
        Number of pairs-bootstrap resamples of the fit (0: no bootstrap, no bootstrap.nc).
      type: integer
      minimum: 0
      maximum: 100000
      default: 2000
    seed:
      description: Seed of numpy.random.default_rng for the bootstrap (results are reproducible).
      type: integer
      minimum: 0
      maximum: 4294967295
      default: 1
    grid_points:
      description: Number of log-spaced t_i at which the fitted and the paper's laws are tabulated.
      type: integer
      minimum: 10
      maximum: 10000
      default: 200
    law:
      description: >
        Material law of the restitution-only fit (rows without contact_time_s, or a given
        modulus): spectrum = Eq. (10)'s beta = (T/t_i)^q, G_i = C (1 + beta)^((1-q)/q);
        constant = the paper's two-parameter model with constant G_i, eta_i (docs/own-data.md).
        A file with a contact time on every row and law spectrum is inverted as the paper does.
        prony = no family: a regularised Prony spectrum through the full hereditary model
        (every row with a contact time, or modulus_Pa as the equilibrium modulus G_inf;
        results/measurements/<name>/spectrum_prony.nc, docs/beyond-the-paper.md).
      type: string
      enum: [spectrum, constant, prony]
      default: spectrum
    modulus_Pa:
      description: >
        A known modulus of the polymer (Pa): G_i for law constant, the relaxed modulus C
        (G_i as t_i -> infinity) for law spectrum.  Optional; makes the restitution-only fit
        separate the parameters that K alone cannot.
      type: number
      x-quantity: modulus
      minimum: 1.0e-3
      maximum: 1.0e+12
    modulus_kind:
      description: shear (G) or young (E, G = E/(2(1+nu)) with this entry's poisson_ratio).
      type: string
      enum: [shear, young]
      default: shear
    gravity_m_s2:
      description: >
        g (m/s^2) for drop/rebound heights (U0 = sqrt(2 g h0)) and bounce intervals
        (U = g dt/2); no air drag.
      type: number
      x-quantity: acceleration
      minimum: 1.0
      maximum: 30.0
      default: 9.80665
    model:
      description: >
        How the law of Eq. (10) is fitted (docs/own-data.md): approx7 = the paper's inversion
        through approximation (7) and the universal curve; full = through the full hereditary
        model, Eqs. (1)-(6), with the spectrum as a Prony series (a few seconds for 36 impacts);
        auto = approx7, then the full model where the ladder bounds the error of (7) at an
        impact of the fitted material above model_tolerance.  Default auto ((7) is the paper's
        approximation: it serves where the ladder bounds its error within model_tolerance, the
        full model elsewhere; an approx7 inversion where the ladder bounds (7)'s error above
        model_tolerance carries a warning in the log and the dataset).
      type: string
      enum: [approx7, full, auto]
      default: auto
    model_tolerance:
      description: >
        Relative error of (7) in K and t_i that the ladder allows (viscoimpact.ladder:
        bound SAFETY A7 I^P7 of the indicator I): auto switches to the full model above it, and
        an approx7 inversion above it is flagged.  Within the range the ladder can meet.
      type: number
      minimum: 1.0e-4
      maximum: 0.3
      default: 0.01
