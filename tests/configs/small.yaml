# Small settings of the shared test pipeline run (tests/conftest.py: the `pipeline` fixture),
# merged over config/config.yaml; a stage that is expensive at its shipped settings adds a
# small section here.
fig2: {beta_min: 1.0e-3, beta_max: 1.0e+2, n_beta: 9, rtol: 1.0e-15, validity_tolerance: 0.2,
       served_tolerance: 1.0e-3}
fig3: {u0_min: 1.0e-2, u0_max: 300.0, n_u0: 13, tolerance: 1.0e-2}
fig4: {t_min: 5.0e-4, t_max: 5.0e-2, n_t: 9, tolerance: 1.0e-2}
models: {n_s: 9, laws_n_speeds: 5}
hereditary: {diameters: [0.0254], n_speeds: 2, one_mode_g1: [1.0], one_mode_n_lam: 3}
br_full: {n_speeds: 2, n_t: 9, rtol: 1.0e-5}
material: {n_speeds: 3, calibration: false}
