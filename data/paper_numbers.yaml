# Every number printed in the paper that the pipeline recomputes (results/replication.csv).
# Loader and validator: viscoimpact.replication.load_paper_numbers; the rules are explained
# there and in results/replication.md.
#
# Each entry (key = the row id):
#   quantity  what the number is
#   rule      how the verdict is judged: digits | order | upper_bound | formula | misprint
#   printed   the number (or formula) exactly as printed, a substring of `source`; its
#             significant digits set the precision of the comparison (decimal comma allowed)
#   from      a viscoimpact/data/materials.yaml key whose value is the number (its `source` is used), with
#             `index` for a list entry or a fit coefficient; otherwise `source` is given here
#   formula   (rule formula) the printed closed form in Python syntax (B = Euler beta, pi, tan)
#   printed_formula, corrected_formula, symbols
#             (rule misprint) the printed and the corrected expression; `symbols` maps names in
#             them to materials.yaml keys
#   unit      unit of the value ('1' for dimensionless)
#   note      words the computed note cannot say (readings, disagreements inside the paper);
#             numbers in a row's note are computed, never typed here

tau_i_elastic:
  quantity: Hertz impact duration tau_i(1, 0) (the solver at g2 = 0)
  rule: formula
  printed: '\tau_1(1,0) = (4/5)^{3/5} B(2/5, 1/2)'
  formula: '(4/5)**(3/5) * B(2/5, 1/2)'
  unit: '1'
  source: 'Then  $\tau_1 \approx \tau_1(1,0) = (4/5)^{3/5} B(2/5, 1/2)$  [1], and for calculating
    K it suffices to calculate the work of the viscous forces along the path of motion of the
    elastic particle.'
  note: the text writes tau_1 for the duration tau_i here

coeff_3460:
  quantity: small-s slope c1 of 1 - K = c1 g2/g1^(3/5), from the solver
  rule: digits
  printed: '3,460'
  from: constants.small_s_slope
  unit: '1'

coeff_3460_closed_form:
  quantity: the same slope c1 against the printed closed form
  rule: formula
  printed: '3 \left( \frac{4}{5} \right)^{2/5} B \left( \frac{3}{2}, \frac{3}{5} \right)'
  formula: '3 * (4/5)**(2/5) * B(3/2, 3/5)'
  unit: '1'
  source: 'K \approx 1 - 3 \left( \frac{4}{5} \right)^{2/5} B \left( \frac{3}{2}, \frac{3}{5}
    \right) \frac{g_2}{g_1^{3/5}} \approx 1 - 3,460 \frac{g_2}{g_1^{3/5}}.'

slope_11136:
  quantity: slope of Eq. (11), K = 1 - c beta, as c1 tau_i(1, 0) from the solver
  rule: digits
  printed: '11,136'
  from: constants.eq11_coefficient
  unit: '1'

slope_11136_closed_form:
  quantity: the same slope against the printed closed form (120 pi/11) tg(pi/10)
  rule: formula
  printed: '\frac{120\pi}{11} \operatorname{tg} \frac{\pi}{10}'
  formula: '120 * pi / 11 * tan(pi / 10)'
  unit: '1'
  source: 'K = 1 - \beta \frac{120\pi}{11} \operatorname{tg} \frac{\pi}{10} = 1 - 11,136 \beta.
    \quad (11)'

coeff_1444:
  quantity: coefficient of Eq. (13), (c1/2)(2/pi)^(2/5) with c1 from the solver
  rule: digits
  printed: '1,444'
  from: constants.eq13_coefficient
  unit: '1'

small_beta_validity_K:
  quantity: smallest K at which Eq. (11) is within the validity tolerance of the solver
  rule: digits
  printed: '0.7'
  unit: '1'
  source: 'the asymptotic formulas shows that with an accuracy of the order of 10%, the
    approximation of small  $\beta$  is applicable with  $K \geq 0.7$  and of large  $\beta$
    with  $K \leq 0.02$ .'

large_beta_validity_K:
  quantity: largest K at which Eq. (12) is within the validity tolerance of the solver
  rule: digits
  printed: '0.02'
  unit: '1'
  source: 'the asymptotic formulas shows that with an accuracy of the order of 10%, the
    approximation of small  $\beta$  is applicable with  $K \geq 0.7$  and of large  $\beta$
    with  $K \leq 0.02$ .'
  note: the BR curve of Fig. 4b lies below K = 0.02 for the shortest impacts, where by this
    claim Eq. (12) would hold

dynamic_head_okuda:
  quantity: largest rho U0^2/(2G) of the PMMA and PS spheres (static shear modulus, 35-200 m/s)
  rule: upper_bound
  printed: '0.02'
  from: experiments.okuda_choi_1979.dynamic_head_max
  unit: '1'
  note: the PS density is taken as printed, 1.46e3 kg/m^3 (handbook PS is about 1.05e3)

dynamic_head_southern:
  quantity: largest rho U0^2/(2G) of the steel balls on rubber (rho of steel, U0 = 1.7 m/s, G
    the shear minute modulus)
  rule: upper_bound
  printed: '0.03'
  from: experiments.southern_thomas_1972.dynamic_head_max
  unit: '1'
  note: rho is the ball's (steel) density, as in the paper's scaling (pi kappa rho = 3M/(4R^3));
    the paper does not say which rubber or modulus it took; steel density from config

okuda_t_i_min:
  quantity: shortest impact duration of the PMMA/PS spheres, Eq. (14) at the eta_i of Fig. 3
  rule: digits
  printed: '2 \cdot 10^{-5}'
  from: experiments.okuda_choi_1979.duration_range
  index: 0
  unit: s

okuda_t_i_max:
  quantity: longest impact duration of the PMMA/PS spheres, Eq. (14) at the eta_i of Fig. 3
  rule: order
  printed: '10^{-4}'
  from: experiments.okuda_choi_1979.duration_range
  index: 1
  unit: s
  note: the durations scale as G^(-2/5); the elastic (Hertz) durations are almost the same

eta_PMMA:
  quantity: PMMA eta_i by inverting Eq. (13) with the static shear modulus and law III
  rule: digits
  printed: '1.1 \cdot 10^3'
  from: materials.PMMA.eta_i_reported
  unit: Pa s
  note: the paper takes law III (E_d = 0.0831 U0^2.2, printed "F_d" in the text) for PMMA; the
    Poisson ratio is not given (config materials.poisson_ratio_glassy)

eta_PS:
  quantity: PS eta_i by inverting Eq. (13) with the static shear modulus (fixed-exponent fit)
  rule: order
  printed: '10^3'
  from: materials.PS.eta_i_reported
  unit: Pa s
  note: an order-of-magnitude claim (printed as a bare power of ten)

law_III_coeff:
  quantity: c of E_d = c U0^2.2 fitted to the PMMA E_d table (line III of Fig. 3)
  rule: digits
  printed: '0.0831'
  from: materials.PMMA.Ed_fit_law_III
  index: c
  unit: J kg-1 (m/s)^-2.2
  note: the table samples fit I at 8 log-spaced speeds over 35-200 m/s (the measurements are not
    available), so c depends on that choice; the text prints F_d, the Fig. 3 caption E_d

H_glassy:
  quantity: H(t_i) ~ eta_i/t_i of PMMA and PS at the durations of Eq. (14)
  rule: order
  printed: '10^8'
  from: materials.PMMA.H_reported
  unit: Pa
  note: the paper prints the unit Pa·sec; eta_i/t_i is in Pa

BR_G_ratio_2ms:
  quantity: BR G_i(t_i)/G_e at t_i = 2e-3 s, Eq. (10) with C = 0.87 G_e
  rule: digits
  printed: '2.7'
  from: materials.BR.G_over_Ge_reported
  index: 0
  unit: '1'
  note: G_e is the shear minute modulus E/3 of the printed tensile modulus 1.4e6 Pa

BR_G_ratio_20ms:
  quantity: BR G_i(t_i)/G_e at t_i = 2e-2 s
  rule: digits
  printed: '1.6'
  from: materials.BR.G_over_Ge_reported
  index: 1
  unit: '1'

BR_eta_2ms:
  quantity: BR eta_i(t_i) at t_i = 2e-3 s, Eq. (10)
  rule: digits
  printed: '2.3 \cdot 10^3'
  from: materials.BR.eta_i_reported
  index: 0
  unit: Pa s
  note: reproduced only with G_e the shear modulus E/3, not the tensile modulus

BR_eta_20ms:
  quantity: BR eta_i(t_i) at t_i = 2e-2 s, Eq. (10)
  rule: digits
  printed: '5.7 \cdot 10^3'
  from: materials.BR.eta_i_reported
  index: 1
  unit: Pa s

BR_H_slope:
  quantity: negative log-log slope of the BR spectrum H, mean over 2e-3..2e-2 s
  rule: digits
  printed: '0.47'
  from: materials.BR.H_log_slope_reported
  unit: '1'
  note: the local slope is not constant; the paper does not say where it is evaluated, the chord
    over its quoted interval reproduces it

NR_eta:
  quantity: NR eta_i = (eta_i/G_i) G_i with the printed eta_i/G_i range, Eq. (11)
  rule: digits
  printed: '50'
  from: materials.NR.eta_i_reported
  unit: Pa s
  note: G_i is the shear minute modulus E/3 of the NR with the denser network (the larger
    printed tensile modulus), the rubber of Fig. 4b

NR_H:
  quantity: NR H(t_i) ~ eta_i/t_i
  rule: digits
  printed: '2.5 \cdot 10^4'
  from: materials.NR.H_reported
  unit: Pa
  note: the paper does not say at which t_i (config materials.nr_duration_for_H)

eq10_exponent:
  quantity: exponent of [1 + (T/t_i)^q] in G_i of Eq. (10), from the numerical integration of
    the printed differential relation
  rule: misprint
  printed: '[1 + (T/t_i)^q]^{1-q}'
  printed_formula: '1 - q'
  corrected_formula: '(1 - q) / q'
  symbols: {q: materials.BR.beta_q}
  unit: '1'
  source: 'G_i = C [1 + (T/t_i)^q]^{1-q}, \quad \eta_i = CT [1 + (t_i/T)^q]^{1-q},'
  note: the printed exponent 1-q satisfies neither the differential relation nor eta_i = beta
    G_i t_i, and misses the paper's own BR numbers; H of Eq. (10) is printed right

t_i_U0_exponent:
  quantity: exponent of U0 in t_i of an elastic sphere, d ln t_i/d ln U0 of the dimensional solve
  rule: misprint
  printed: '\rho U_0}{2G_i} \right]^{2/5} \frac{R}{U_0}'
  printed_formula: '2/5 * 1 - 1'
  corrected_formula: '2/5 * 2 - 1'
  symbols: {}
  unit: '1'
  source: 't_i = \left[ \frac{\pi \kappa (1-\nu) \rho U_0}{2G_i} \right]^{2/5} \frac{R}{U_0}
    \tau_i \left( 1, \frac{g_2}{g_1^{3/5}} \right), \quad K = K \left( 1,
    \frac{g_2}{g_1^{3/5}} \right)'
  note: the paper's own scales after Eq. (9) (omega with rho U0^2, t0 = omega R/U0) need U0^2 in
    the bracket; with U0 the formula is not a time (its unit is s^(7/5) m^(-2/5))

southern_t_i_min:
  quantity: shortest t_i on the BR curve of Fig. 4a over the (M^2/(R U0))^(1/5) of the balls
  rule: order
  printed: '10^{-3}'
  from: experiments.southern_thomas_1972.duration_range
  index: 0
  unit: s
  note: the ends of the X range (smallest ball fastest, largest slowest) need not have been
    measured; the NR durations (Hertz, minute moduli) are similar; the text gives the balls as
    0.625 to 5 cm, the legends of Fig. 4 as 0.64 to 5.08 cm (the legends' are used)

southern_t_i_max:
  quantity: longest t_i on the BR curve of Fig. 4a over the (M^2/(R U0))^(1/5) of the balls
  rule: digits
  printed: '2 \cdot 10^{-2}'
  from: experiments.southern_thomas_1972.duration_range
  index: 1
  unit: s
