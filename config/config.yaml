# Scientific settings of the pipeline; the schema is workflow/schemas/config.schema.yaml.
# Write floats with a decimal point (1.0e-4, not 1e-4): YAML 1.1 reads "1e-4" as a string.

fig1:
  # s = g2/g1^(3/5) of the contact-radius curves a(t) (0: elastic Hertz impact)
  s_values: [0.0, 0.1, 1.0, 10.0]
  n_t: 401
  rtol: 1.0e-15

fig2:
  # grid of beta = eta_i/(G_i t_i), log-spaced, on which K(beta) is computed (paper, Fig. 2)
  beta_min: 1.0e-4
  beta_max: 1.0e+3
  n_beta: 121
  # local relative tolerance of the Taylor-series solver (viscoimpact.model.DEFAULT_RTOL)
  rtol: 1.0e-15
  # relative deviation of an asymptote, Eq. (11) or (12), from the solver's K within which it
  # counts as valid; the paper: "with an accuracy of the order of 10%" (also the bound of the
  # low-viscosity law (13) in Fig. 3c and its caption)
  validity_tolerance: 0.1
  # relative error in K of the curve served by the cheapest adequate model (Eq. 11, Eq. 12,
  # interpolant or solver), stored beside the solver's K in k_beta.nc
  served_tolerance: 1.0e-3

materials:
  # data files: viscoimpact:NAME is shipped in data/; any other relative path
  # is relative to the working directory (docs/paths.md)
  data_file: viscoimpact:materials.yaml          # every quantity the paper quotes, with its sentence
  ed_table: viscoimpact:okuda_choi_1979_Ed.csv   # E_d(U0) of PMMA and PS (Fig. 3; reconstructed)
  # quantities the paper does not give; the reasons are in workflow/schemas/materials.schema.yaml
  poisson_ratio_glassy: 0.5   # PMMA, PS in Eq. (13); 0.5 reproduces the paper's PMMA eta_i
  poisson_ratio_rubber: 0.5   # NR, BR: incompressible; minute shear modulus G_e = E/(2(1+nu))
  density_steel: 7.8e+3       # kg/m^3, the balls of Southern & Thomas (Fig. 4)
  nr_duration_for_H: 2.0e-3   # s, the t_i of the NR estimate H ~ eta_i/t_i

fig3:
  # speeds U0 (m/s, log-spaced) of the Fig. 3 lines; below the data (35-200 m/s) to show where
  # the low-viscosity law (13) approaches the full solution
  u0_min: 1.0e-3
  u0_max: 300.0
  n_u0: 97
  # relative error allowed in E_d of the full-solver line: each point is served by the cheapest
  # of Eq. (11), Eq. (12), the interpolant, the solver that meets it (universal.k_to_tolerance)
  tolerance: 1.0e-6

fig4:
  # impact durations t_i (s, log-spaced) of the Fig. 4 curves
  t_min: 5.0e-4
  t_max: 5.0e-2
  n_t: 81
  # as fig3.tolerance, for K(beta(t_i)) of butyl rubber in Fig. 4b
  tolerance: 1.0e-6

replication:
  # each number printed in the paper that the pipeline recomputes, with its sentence
  paper_numbers: viscoimpact:paper_numbers.yaml

# Bring your own impact data (docs/own-data.md): a list of CSV files of
# ball-drop measurements to invert, e.g.
#   measurements:
#     - name: br_synthetic                      # results/measurements/br_synthetic/
#       file: viscoimpact:examples/br_synthetic.csv  # yours: relative to the working directory
#       poisson_ratio: 0.5
measurements: []

models:
  # Beyond the paper: the paper's model against the Kelvin-Voigt Hertz impact of DEM codes on a
  # log-spaced grid of s = g2/g1^(3/5) (K depends on s only)
  s_min: 1.0e-4
  s_max: 1.0e+4
  n_s: 161
  # local relative tolerance of both Taylor-series solvers
  rtol: 1.0e-15
  # relative differences in K whose first crossings (equal s, equal beta) are tabulated
  thresholds: [0.01, 0.1, 0.5]
  # the contact laws of DEM and multibody codes against the paper's model for the paper's
  # materials with their balls and speeds (results/models/contact_laws.nc): materials, speeds
  # per material, and the tolerances of the adequacy table
  laws_materials: [BR, NR, PMMA, PS]
  laws_n_speeds: 17
  laws_tolerances: [0.01, 0.1]

hereditary:
  # Beyond the paper: full hereditary impact, Eqs. (1)-(6), against approximation (7); balls,
  # speed range and BR constants come from data/materials.yaml
  # ball diameters (m), or fig4b: the six of Fig. 4b (data/materials.yaml)
  diameters: fig4b
  n_speeds: 6
  # Prony series of the BR spectrum: relaxation times (s), modes per decade
  lam_min: 1.0e-9
  lam_max: 1.0e+3
  per_decade: 3
  # keep the Newtonian part C T that Eq. (10) implies (eta_i -> C T as t -> 0)
  dashpot: true
  # local tolerance of the fast solver (viscoimpact.solve_hereditary_fast): 1e-8 gives K, t_i
  # within ~3e-10 of Radau at rtol 1e-11 in ~0.5 ms an impact (make bench: results/bench/
  # hereditary.nc); 1e-6 is ~3e-8 in ~0.3 ms.  Far below the (7)-vs-full differences (>= 1e-2)
  # and the 1e-6 of Fig. 4b, for a cost that is no longer what limits the grid
  rtol: 1.0e-8
  # relative difference within which (7) "agrees" in the table verdicts
  tolerance: 0.1
  # one-mode solids G_inf + G_1 exp(-t/lambda): G_1/G_inf and lambda/t0 grid
  one_mode_g1: [0.3, 1.0, 3.0]
  one_mode_lam_min: 1.0e-3
  one_mode_lam_max: 1.0e+3
  one_mode_n_lam: 25

br_full:
  # Beyond the paper: the BR (T, q, C) of Eq. (10) fitted through the full hereditary model,
  # Eqs. (1)-(6), to the paper's Fig. 4 curves (STAND-IN DATA, not the measurements) at the six
  # balls of Fig. 4b and n_speeds log-spaced speeds over 0.03-1.7 m/s (materials.yaml)
  n_speeds: 6
  # t_i grid (s, log-spaced) on which the paper's and the fitted G_i/G_e, eta_i, H are drawn
  t_min: 1.0e-4
  t_max: 1.0e-1
  n_t: 61
  # local tolerance of the fast hereditary solver inside the fit: 1e-6 gives K, t_i within
  # ~1e-7 of rtol 1e-9 (well below the fit's residuals and standard errors)
  rtol: 1.0e-6
  # relative difference within which a fitted T, q, C/G_e "agrees" with the paper's (table)
  tolerance: 0.1

material:
  # Beyond the paper (issue 22): steel balls on a material from a DMA master curve (pyvisco's
  # CSV; docs/your-material.md).  Default: the SYNTHETIC master curve of the BR law of Eq. (10)
  # shipped in the package (not a measurement); e.g. ../shared/data/dma/freq_user_master.csv
  # for pyvisco's real example (tensile E, MPa)
  file: viscoimpact:br_eq10_master_synthetic.csv
  poisson_ratio: 0.5
  diameters_mm: [2.0, 10.0, 50.0]
  speed_min: 0.03
  speed_max: 3.0
  n_speeds: 8
  # relative error in K and t_i allowed to the ladder: which rung serves
  tolerance: 1.0e-2
  # recompute the loss-tangent rung's calibration set for panel (f) (~5 s)
  calibration: true

bench:
  # Speed against accuracy (`make bench`, not part of `make results`).  Every method of
  # viscoimpact.bench at every setting on the same points, against the 30-digit reference.
  # digits of the mpmath reference (viscoimpact.reference), computed once per run
  reference_dps: 30
  # seed of the random points (work-precision batch, timing batch, fresh process)
  seed: 20240611
  # a result is 'inaccurate' when its error exceeds this many times what its setting asks:
  # rtol (scipy, taylor), dt^2 (rk2), INTERP_RTOL (interpolant); 0.1 for the asymptotes
  tolerance_factor: 100.0
  # bounds of one solve: fixed steps (rk2), right-hand-side evaluations and wall time
  # (scipy); a solve that hits one is recorded as 'dnf' (did not finish).  The counts bind
  # first (reproducible); the wall-time bound is a safety net on a loaded machine
  limits:
    max_steps: 100000000
    max_nfev: 60000
    max_seconds: 10.0
  work_precision:
    # points: one log-uniform draw of s in each of n_s equal intervals of log s
    n_s: 32
    s_min: 1.0e-4
    s_max: 1.0e+4
    # timing: fastest of `repeats` passes (one pass when it takes >= repeat_below seconds);
    # vectorised methods are called on the points tiled to >= vector_n
    repeats: 5
    repeat_below: 1.0
    vector_n: 10000
    # equal-accuracy level of the speed ratios: max relative error in K
    target_error: 1.0e-10
    # the peers beside scipy (skipped and named when their package is missing:
    # `pip install .[bench]`, which `make bench` does)
    peers: [heyoka, heyoka_batch, numbalsoda_lsoda, numbalsoda_dop853]
    # settings of each method, loose to tight: dt for rk2, rtol otherwise
    settings:
      rk2: [0.1, 0.03, 0.01, 3.0e-3, 1.0e-3, 3.0e-4, 1.0e-4, 3.0e-5, 1.0e-5]
      rk45: [1.0e-3, 1.0e-5, 1.0e-7, 1.0e-9, 1.0e-11, 1.0e-13]
      dop853: [1.0e-3, 1.0e-5, 1.0e-7, 1.0e-9, 1.0e-11, 1.0e-13]
      radau: [1.0e-3, 1.0e-5, 1.0e-7, 1.0e-9, 1.0e-11]
      lsoda: [1.0e-3, 1.0e-5, 1.0e-7, 1.0e-9, 1.0e-11, 1.0e-13]
      taylor: [1.0e-4, 1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12, 1.0e-14, 1.0e-15]
      # the peers' tolerances (see `peers` below); tightest:
      # heyoka 2.22e-16, numbalsoda LSODA 5e-14 (it refuses less), DOP853 1e-16
      heyoka: [1.0e-6, 1.0e-9, 1.0e-12, 1.0e-14, 2.3e-16]
      heyoka_batch: [1.0e-6, 1.0e-9, 1.0e-12, 1.0e-14, 2.3e-16]
      numbalsoda_lsoda: [1.0e-6, 1.0e-9, 1.0e-12, 5.0e-14]
      numbalsoda_dop853: [1.0e-6, 1.0e-9, 1.0e-12, 1.0e-14, 1.0e-16]
  speed:
    # warm solve_impact on batch_n pairs (g1 + g2 = 1, s log-uniform in [s_min, s_max]),
    # fastest of `repeats`; scipy DOP853 on dop853_n of the same points; fresh_runs fresh
    # processes that import the package and solve fresh_n points
    batch_n: 10000
    s_min: 1.0e-4
    s_max: 1.0e+4
    repeats: 15
    dop853_n: 100
    fresh_n: 1000
    fresh_runs: 3
  stability:
    # log-spaced s grid, both ends included
    n_s: 33
    s_min: 1.0e-8
    s_max: 1.0e+8
    # one Snakemake job per method; <method>_nan is <method> with sqrt(y) -> NaN at y < 0
    methods: [rk2, rk2_nan, rk45, rk45_nan, dop853, dop853_nan, radau, radau_nan, lsoda,
              lsoda_nan, taylor, interpolant, eq11, eq12]
    # settings per base method (the _nan variants share them); none for the interpolant and
    # the asymptotes
    settings:
      rk2: [0.1, 0.01, 1.0e-3, 1.0e-4]
      rk45: [1.0e-3, 1.0e-6, 1.0e-9, 1.0e-12]
      dop853: [1.0e-3, 1.0e-6, 1.0e-9, 1.0e-12]
      radau: [1.0e-3, 1.0e-6, 1.0e-9, 1.0e-12]
      lsoda: [1.0e-3, 1.0e-6, 1.0e-9, 1.0e-12]
      taylor: [1.0e-4, 1.0e-8, 1.0e-12, 1.0e-15]
  hereditary:
    # the fast hereditary solver on the BR Prony series (config hereditary, Newtonian mode
    # kept) with these modes per decade, at these rtols (fastest of `repeats`), beside Radau at
    # the pipeline settings (rtol 1e-8, `radau_repeats` timings), against Radau at rtol 1e-11
    per_decade: [1, 3, 5]
    rtols: [1.0e-4, 1.0e-6, 1.0e-8, 1.0e-10]
    repeats: 5
    radau_repeats: 1
  peers:
    # ours against heyoka (scalar, batch) and numbalsoda (LSODA, DOP853), one thread each, on
    # the same points, interleaved rotated rounds, errors against the 30-digit reference on
    # n_ref of them (results/bench/peers.nc, peers.txt)
    n: 2000
    s_min: 1.0e-6
    s_max: 1.0e+6
    rounds: 11
    n_ref: 64
