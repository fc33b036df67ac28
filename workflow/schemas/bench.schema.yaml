$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The benchmark (`make bench`): work-precision chart, speed measurements and stability map of
  the methods in viscoimpact.bench.  Not part of `make results`.
type: object
additionalProperties: false
required: [reference_dps, seed, tolerance_factor, limits, work_precision, speed, stability,
           hereditary, peers]
$defs:
  s_bound:
    type: number
    minimum: 1.0e-12
    maximum: 1.0e+12
  dt_list:
    description: Fixed step sizes in tau of the paper's RK2, loose to tight.
    type: array
    minItems: 1
    maxItems: 20
    items: {type: number, exclusiveMinimum: 0, maximum: 1.0}
  rtol_list:
    description: Relative tolerances of a scipy method, loose to tight.
    type: array
    minItems: 1
    maxItems: 20
    items: {type: number, minimum: 1.0e-14, maximum: 0.1}
  taylor_list:
    description: >
      Local relative tolerances of viscoimpact.model.solve_impact, loose to tight (it accepts
      [1e-16, 1e-2)).
    type: array
    minItems: 1
    maxItems: 20
    items: {type: number, minimum: 1.0e-16, exclusiveMaximum: 1.0e-2}
  settings:
    type: object
    additionalProperties: false
    required: [rk2, rk45, dop853, radau, lsoda, taylor]
    properties:
      rk2: {$ref: "#/$defs/dt_list"}
      rk45: {$ref: "#/$defs/rtol_list"}
      dop853: {$ref: "#/$defs/rtol_list"}
      radau: {$ref: "#/$defs/rtol_list"}
      lsoda: {$ref: "#/$defs/rtol_list"}
      taylor: {$ref: "#/$defs/taylor_list"}
  peer_list:
    description: >
      Tolerances of a peer (heyoka's tol; numbalsoda's rtol, atol = 1e-12 rtol), loose to
      tight, each at least the peer's tightest (viscoimpact.bench.peers.TIGHTEST: heyoka
      2.22e-16, numbalsoda LSODA 5e-14, DOP853 1e-16; checked by the job).
    type: array
    minItems: 1
    maxItems: 20
    items: {type: number, minimum: 1.0e-16, maximum: 0.1}
  wp_settings:
    description: >
      The settings of the work-precision chart: those of the stability map, and the optional
      peers (benchmark-only packages, `pip install .[bench]`; a peer whose package is missing
      is skipped and named in the log and the dataset).
    type: object
    additionalProperties: false
    required: [rk2, rk45, dop853, radau, lsoda, taylor]
    properties:
      rk2: {$ref: "#/$defs/dt_list"}
      rk45: {$ref: "#/$defs/rtol_list"}
      dop853: {$ref: "#/$defs/rtol_list"}
      radau: {$ref: "#/$defs/rtol_list"}
      lsoda: {$ref: "#/$defs/rtol_list"}
      taylor: {$ref: "#/$defs/taylor_list"}
      heyoka: {$ref: "#/$defs/peer_list"}
      heyoka_batch: {$ref: "#/$defs/peer_list"}
      numbalsoda_lsoda: {$ref: "#/$defs/peer_list"}
      numbalsoda_dop853: {$ref: "#/$defs/peer_list"}
properties:
  reference_dps:
    description: Digits of the mpmath reference (the tests check 30 against 40).
    type: integer
    minimum: 20
    maximum: 60
  seed:
    description: Seed of the random points.
    type: integer
    minimum: 0
  tolerance_factor:
    description: >
      A result is 'inaccurate' when its relative error exceeds this factor times what its
      setting asks (rtol; dt^2 for rk2; INTERP_RTOL for the interpolant).
    type: number
    minimum: 1.0
    maximum: 1.0e+6
  limits:
    type: object
    additionalProperties: false
    required: [max_steps, max_nfev, max_seconds]
    properties:
      max_steps:
        description: Fixed steps of one rk2 solve before it counts as 'dnf'.
        type: integer
        minimum: 1000
        maximum: 10000000000
      max_nfev:
        description: Right-hand-side evaluations of one scipy solve before 'dnf'.
        type: integer
        minimum: 100
        maximum: 100000000
      max_seconds:
        description: Wall time of one scipy solve before 'dnf'.
        type: number
        exclusiveMinimum: 0
        maximum: 600
  work_precision:
    type: object
    additionalProperties: false
    required: [n_s, s_min, s_max, repeats, repeat_below, vector_n, target_error, peers,
               settings]
    properties:
      n_s:
        description: Points of the batch (each costs 0.1-1 s of reference).
        type: integer
        minimum: 2
        maximum: 2000
      s_min: {$ref: "#/$defs/s_bound", description: "Smallest s = g2/g1^(3/5) of the points."}
      s_max: {$ref: "#/$defs/s_bound", description: "Largest s of the points; must exceed s_min."}
      repeats:
        description: Timing passes (the fastest counts).
        type: integer
        minimum: 1
        maximum: 100
      repeat_below:
        description: Seconds; a pass that takes longer is not repeated.
        type: number
        minimum: 0
        maximum: 600
      vector_n:
        description: Vectorised methods are timed on the batch tiled to at least this size.
        type: integer
        minimum: 1
        maximum: 10000000
      target_error:
        description: Max relative error in K defining 'equal accuracy' for the speed ratios.
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
      peers:
        description: >
          The peers to run (each needs its settings); a peer whose package is missing is
          skipped and named.
        type: array
        uniqueItems: true
        maxItems: 4
        items: {enum: [heyoka, heyoka_batch, numbalsoda_lsoda, numbalsoda_dop853]}
      settings: {$ref: "#/$defs/wp_settings"}
  speed:
    type: object
    additionalProperties: false
    required: [batch_n, s_min, s_max, repeats, dop853_n, fresh_n, fresh_runs]
    properties:
      batch_n:
        description: Pairs of the warm batch timing of solve_impact.
        type: integer
        minimum: 1
        maximum: 100000000
      s_min: {$ref: "#/$defs/s_bound", description: "Smallest s = g2/g1^(3/5) of the points."}
      s_max: {$ref: "#/$defs/s_bound", description: "Largest s of the points; must exceed s_min."}
      repeats:
        description: Timing passes of the warm batch (the fastest counts).
        type: integer
        minimum: 1
        maximum: 100
      dop853_n:
        description: Points of the batch solved with scipy DOP853 for the speed ratio.
        type: integer
        minimum: 1
        maximum: 100000
      fresh_n:
        description: Points solved by each fresh process.
        type: integer
        minimum: 1
        maximum: 10000000
      fresh_runs:
        description: Fresh processes timed (each imports the package and solves fresh_n points).
        type: integer
        minimum: 1
        maximum: 20
  stability:
    type: object
    additionalProperties: false
    required: [n_s, s_min, s_max, methods, settings]
    properties:
      n_s:
        description: Points of the log-spaced s grid (each costs 0.1-1.2 s of reference).
        type: integer
        minimum: 2
        maximum: 2000
      s_min: {$ref: "#/$defs/s_bound", description: "Smallest s = g2/g1^(3/5) of the points."}
      s_max: {$ref: "#/$defs/s_bound", description: "Largest s of the points; must exceed s_min."}
      methods:
        description: Methods of the sweep, one Snakemake job each.
        type: array
        minItems: 1
        uniqueItems: true
        items:
          enum: [rk2, rk2_nan, rk45, rk45_nan, dop853, dop853_nan, radau, radau_nan, lsoda,
                 lsoda_nan, taylor, interpolant, eq11, eq12]
      settings: {$ref: "#/$defs/settings"}
  hereditary:
    description: >
      Work-precision of the fast hereditary solver (viscoimpact.bench.hereditary) on the BR
      Prony series, Radau at rtol 1e-8 timed alongside.
    type: object
    additionalProperties: false
    required: [per_decade, rtols, repeats, radau_repeats]
    properties:
      per_decade:
        description: Prony modes per decade of relaxation time of each series (each costs
          3 Radau references at rtol 1e-11, 1-5 s each).
        type: array
        minItems: 1
        maxItems: 10
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 10}
      rtols:
        description: Local tolerances of solve_hereditary_fast (it accepts [1e-12, 1e-2]).
        type: array
        minItems: 1
        maxItems: 12
        items: {type: number, minimum: 1.0e-12, maximum: 1.0e-2}
      repeats:
        description: Timing passes of the fast solver (the fastest counts).
        type: integer
        minimum: 1
        maximum: 100
      radau_repeats:
        description: Timing passes of the Radau solver (0.5-2 s an impact each).
        type: integer
        minimum: 1
        maximum: 20
  peers:
    description: >
      ours against the strongest peers (viscoimpact.bench.peers): heyoka scalar and batch,
      numbalsoda LSODA and DOP853, one thread each, interleaved rotated rounds; a peer whose
      package is missing is skipped and named (make bench installs the [bench] extra).
    type: object
    additionalProperties: false
    required: [n, s_min, s_max, rounds, n_ref]
    properties:
      n:
        description: Points (g1 = 1, s log-uniform) timed per round.
        type: integer
        minimum: 1
        maximum: 1000000
      s_min: {$ref: "#/$defs/s_bound", description: "Smallest s = g2/g1^(3/5) of the points."}
      s_max: {$ref: "#/$defs/s_bound", description: "Largest s of the points; must exceed s_min."}
      rounds:
        description: Rotated timing rounds (the minimum counts).
        type: integer
        minimum: 1
        maximum: 101
      n_ref:
        description: Points of the 30-digit reference the errors are measured on.
        type: integer
        minimum: 1
        maximum: 10000
