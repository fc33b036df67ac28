# A benchmark small enough for a test (tests/integration/test_report.py: the report after
# `snakemake bench`): a few points, one setting per method, low reference digits.
bench:
  reference_dps: 20
  limits: {max_steps: 1000000, max_nfev: 20000, max_seconds: 5.0}
  work_precision:
    n_s: 3
    repeats: 1
    repeat_below: 0.0
    vector_n: 10
    target_error: 1.0e-4
    # heyoka alone (its row where it is installed, the skip note where not)
    peers: [heyoka]
    settings: {rk2: [0.03], rk45: [1.0e-6], dop853: [1.0e-6], radau: [1.0e-6], lsoda: [1.0e-6],
               taylor: [1.0e-8], heyoka: [1.0e-8]}
  speed: {batch_n: 10, repeats: 1, dop853_n: 2, fresh_n: 5, fresh_runs: 1}
  stability:
    n_s: 3
    methods: [taylor]
    settings: {rk2: [0.03], rk45: [1.0e-6], dop853: [1.0e-6], radau: [1.0e-6], lsoda: [1.0e-6],
               taylor: [1.0e-8]}
  hereditary: {per_decade: [1], rtols: [1.0e-4], repeats: 1, radau_repeats: 1}
  peers: {n: 8, s_min: 1.0e-2, s_max: 1.0e+2, rounds: 1, n_ref: 2}
