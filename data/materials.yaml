# Every material quantity quoted in the paper, as printed (value in the printed unit).
# Each entry: value (number, list of numbers, or mapping of numbers), unit, source (verbatim
# quote of the sentence or display it comes from, as in the paper's text file; LaTeX kept).
# Optional keys: note, form, at (the times/arguments a list of values refers to).
# Quantities the paper does not give (Poisson ratios, steel density, ...) are pipeline settings:
# config/config.yaml, section materials (reasons in workflow/schemas/materials.schema.yaml).
# Loader and validator: viscoimpact.materials.load_materials.

paper: >-
  "Collision of polymer particle with rigid barrier", Belorussian Polytechnic Institute, Minsk;
  Inzh.-Fiz. Zh. 51(6), 909-916 (1986)

materials:
  PMMA:
    sphere_diameter:
      value: 9.8
      unit: mm
      source: 'The diameter of the spheres of PMMA was 9.8 mm, of PS 9.85, 8.09 mm, the speed
        was 35 to 200 m/sec, duration of impact from  $2 \cdot 10^{-5}$  to  $10^{-4}$  sec.'
    shear_modulus_static:
      value: 1.39e+9
      unit: Pa
      source: 'The static shear modulus and density of PMMA were  $1.39 \cdot 10^9$  Pa,  $1.2
        \cdot 10^3$  kg/m<sup>3</sup>; of PS  $1.26 \cdot 10^9$  Pa,  $1.46 \cdot 10^3$
        kg/m<sup>3</sup>, respectively.'
    density:
      value: 1.2e+3
      unit: kg/m^3
      source: 'The static shear modulus and density of PMMA were  $1.39 \cdot 10^9$  Pa,  $1.2
        \cdot 10^3$  kg/m<sup>3</sup>; of PS  $1.26 \cdot 10^9$  Pa,  $1.46 \cdot 10^3$
        kg/m<sup>3</sup>, respectively.'
    Ed_fit_okuda_choi:
      value: {c: 0.0439, n: 2.35}
      unit: J/kg
      form: E_d = c U0^n, U0 in m/s (empirical formula I of Fig. 3)
      source: 'The experimental data of [10] are described by the formulas  $E_d =
        0.0439U_0^{2.35}$  for PMMA and  $E_d = 0.146U_0^{2.18}$  for PS.'
    Ed_fit_law_III:
      value: {c: 0.0831, n: 2.2}
      unit: J/kg
      form: E_d = c U0^n, U0 in m/s (line III of Fig. 3)
      note: the text prints F_d for E_d; the Fig. 3 caption prints E_d = 0.0831U_0^{2.2}
      source: 'However, it can be seen from Fig. 3 that the data for PMMA are also fully
        described by the expression  $F_d = 0.0831U_0^{2.2}$  which is in agreement with (13).'
    eta_i_reported:
      value: 1.1e+3
      unit: Pa s
      source: 'For PMMA  $\eta_i \approx 1.1 \cdot 10^3$  Pa·sec, for PS  $\eta_i \approx 10^3$
        Pa·sec.'
    H_reported:
      value: 1.0e+8
      unit: Pa
      note: printed unit Pa·sec; eta_i/t_i is a modulus (Pa), so the unit is a misprint
      source: 'Then  $H(t_i) \sim \eta_i / t_i \sim 10^8$  Pa·sec; this corresponds to the
        values of the relaxation spectrum [5] for the  $\beta$ -process of PMMA and PS'

  PS:
    sphere_diameter:
      value: [9.85, 8.09]
      unit: mm
      note: Fig. 3 curves 2 (9.85 mm) and 3 (8.09 mm); one pooled fit for both
      source: 'The diameter of the spheres of PMMA was 9.8 mm, of PS 9.85, 8.09 mm, the speed
        was 35 to 200 m/sec, duration of impact from  $2 \cdot 10^{-5}$  to  $10^{-4}$  sec.'
    shear_modulus_static:
      value: 1.26e+9
      unit: Pa
      source: 'The static shear modulus and density of PMMA were  $1.39 \cdot 10^9$  Pa,  $1.2
        \cdot 10^3$  kg/m<sup>3</sup>; of PS  $1.26 \cdot 10^9$  Pa,  $1.46 \cdot 10^3$
        kg/m<sup>3</sup>, respectively.'
    density:
      value: 1.46e+3
      unit: kg/m^3
      note: as printed; handbook PS is ~1.05e3 kg/m^3, and with 1.46e3 rho U0^2/2G reaches
        0.023 at 200 m/s, above the printed bound 0.02
      source: 'The static shear modulus and density of PMMA were  $1.39 \cdot 10^9$  Pa,  $1.2
        \cdot 10^3$  kg/m<sup>3</sup>; of PS  $1.26 \cdot 10^9$  Pa,  $1.46 \cdot 10^3$
        kg/m<sup>3</sup>, respectively.'
    Ed_fit_okuda_choi:
      value: {c: 0.146, n: 2.18}
      unit: J/kg
      form: E_d = c U0^n, U0 in m/s (empirical formula II of Fig. 3)
      source: 'The experimental data of [10] are described by the formulas  $E_d =
        0.0439U_0^{2.35}$  for PMMA and  $E_d = 0.146U_0^{2.18}$  for PS.'
    eta_i_reported:
      value: 1.0e+3
      unit: Pa s
      source: 'For PMMA  $\eta_i \approx 1.1 \cdot 10^3$  Pa·sec, for PS  $\eta_i \approx 10^3$
        Pa·sec.'

  NR:
    tensile_modulus_minute:
      value: [0.9e+6, 2.9e+6]
      unit: Pa
      note: vulcanized with 1 and 6 wt% dicumyl (in that order, read as "respectively"); the
        2.9e6 Pa rubber is the denser network whose K(t_i) is shown in Fig. 4b
      source: 'The tensile moduli of elasticity measured in the course of several minutes are
        $0.9 \cdot 10^6$  and  $2.9 \cdot 10^6$  Pa for NR, and  $1.4 \cdot 10^6$  Pa for BR.'
    eta_over_G:
      value: [4.3e-5, 4.9e-5]
      unit: s
      source: 'This makes it possible to estimate  $\eta_i / G_i \sim (4.3-4.9) \cdot 10^{-5}$
        sec, then  $\eta_i \sim 50$  Pa·sec,  $H(t_i) \sim 2.5 \cdot 10^4$  Pa, which in order
        of magnitude is in agreement with the values for NR [5].'
    eta_i_reported:
      value: 50
      unit: Pa s
      source: 'This makes it possible to estimate  $\eta_i / G_i \sim (4.3-4.9) \cdot 10^{-5}$
        sec, then  $\eta_i \sim 50$  Pa·sec,  $H(t_i) \sim 2.5 \cdot 10^4$  Pa, which in order
        of magnitude is in agreement with the values for NR [5].'
    H_reported:
      value: 2.5e+4
      unit: Pa
      source: 'This makes it possible to estimate  $\eta_i / G_i \sim (4.3-4.9) \cdot 10^{-5}$
        sec, then  $\eta_i \sim 50$  Pa·sec,  $H(t_i) \sim 2.5 \cdot 10^4$  Pa, which in order
        of magnitude is in agreement with the values for NR [5].'

  BR:
    tensile_modulus_minute:
      value: 1.4e+6
      unit: Pa
      source: 'The tensile moduli of elasticity measured in the course of several minutes are
        $0.9 \cdot 10^6$  and  $2.9 \cdot 10^6$  Pa for NR, and  $1.4 \cdot 10^6$  Pa for BR.'
    fig4a_elastic_modulus_legend:
      value: 1.4e+6
      unit: Pa
      note: labelled G (shear) in the legend but equal to the BR tensile minute modulus
      source: 'Fig. 4. Dependences: a) elastic medium  $G = 1.4 \cdot 10^6$  Pa (1);'
    beta_T:
      value: 1.517e-3
      unit: s
      form: beta = (T/t_i)^q
      source: 'A comparison of the values of the restitution coefficient with the results of
        numerical calculations of the dependence  $K(\beta)$  shows that for BR  $\beta =
        (T/t_i)^q$  for  $T = 1.517 \cdot 10^{-3}$  sec,  $q = 0.362$  (Fig. 4b).'
    beta_q:
      value: 0.362
      unit: '1'
      form: beta = (T/t_i)^q
      source: 'A comparison of the values of the restitution coefficient with the results of
        numerical calculations of the dependence  $K(\beta)$  shows that for BR  $\beta =
        (T/t_i)^q$  for  $T = 1.517 \cdot 10^{-3}$  sec,  $q = 0.362$  (Fig. 4b).'
    C_over_Ge:
      value: 0.87
      unit: '1'
      form: integration constant C of Eq. (10) in units of the minute modulus G_e
      source: 'With its value equal to  $0.87 G_e$  ( $G_e$  is the "minute" modulus), the
        calculated values of the duration of the collision correspond to the experimental data
        for BR (Fig. 4a).'
    G_over_Ge_reported:
      value: [2.7, 1.6]
      unit: '1'
      at: [2.0e-3, 2.0e-2]
      source: 'In the range from  $2 \cdot 10^{-3}$  to  $2 \cdot 10^{-2}$  sec the ratio
        $G(t_i) / G_e$  drops from 2.7 to 1.6, viscosity increases from  $2.3 \cdot 10^3$  to
        $5.7 \cdot 10^3$  Pa·sec, the negative slope of the relaxation spectrum  $H(\lambda)$
        in logarithmic coordinates is 0.47.'
    eta_i_reported:
      value: [2.3e+3, 5.7e+3]
      unit: Pa s
      at: [2.0e-3, 2.0e-2]
      source: 'In the range from  $2 \cdot 10^{-3}$  to  $2 \cdot 10^{-2}$  sec the ratio
        $G(t_i) / G_e$  drops from 2.7 to 1.6, viscosity increases from  $2.3 \cdot 10^3$  to
        $5.7 \cdot 10^3$  Pa·sec, the negative slope of the relaxation spectrum  $H(\lambda)$
        in logarithmic coordinates is 0.47.'
    H_log_slope_reported:
      value: 0.47
      unit: '1'
      form: -d ln H / d ln lambda over 2e-3..2e-2 s
      source: 'In the range from  $2 \cdot 10^{-3}$  to  $2 \cdot 10^{-2}$  sec the ratio
        $G(t_i) / G_e$  drops from 2.7 to 1.6, viscosity increases from  $2.3 \cdot 10^3$  to
        $5.7 \cdot 10^3$  Pa·sec, the negative slope of the relaxation spectrum  $H(\lambda)$
        in logarithmic coordinates is 0.47.'

experiments:
  okuda_choi_1979:
    speed_range:
      value: [35, 200]
      unit: m/s
      source: 'The diameter of the spheres of PMMA was 9.8 mm, of PS 9.85, 8.09 mm, the speed
        was 35 to 200 m/sec, duration of impact from  $2 \cdot 10^{-5}$  to  $10^{-4}$  sec.'
    duration_range:
      value: [2.0e-5, 1.0e-4]
      unit: s
      source: 'The diameter of the spheres of PMMA was 9.8 mm, of PS 9.85, 8.09 mm, the speed
        was 35 to 200 m/sec, duration of impact from  $2 \cdot 10^{-5}$  to  $10^{-4}$  sec.'
    dynamic_head_max:
      value: 0.02
      unit: '1'
      form: rho U0^2 / (2 G)
      source: 'For these experiments  $\rho U_0^2 / 2G \leq 0.02$ .'
  southern_thomas_1972:
    ball_diameter_range:
      value: [0.625, 5]
      unit: cm
      source: 'Southern and Thomas [11] investigated the collision of steel balls with
        diameters from 0.625 to 5 cm with rubber at room temperature and at speeds from 0.03 to
        1.7 m/sec, duration of the impact from  $10^{-3}$  to  $2 \cdot 10^{-2}$  sec.'
    ball_diameters_fig4b:
      value: [0.64, 0.87, 1.27, 2.54, 3.81, 5.08]
      unit: cm
      source: 'b) spheres with diameter 0.64 (1); 0.87 (2); 1.27 (3); 2.54 (4); 3.81 (5); 5.08
        (6) [11]; calculation for viscoelastic medium (7, 8, 9).'
    ball_diameters_fig4a:
      value: [0.87, 2.54, 5.08]
      unit: cm
      source: 'spheres with diameter (cm) 0.87 (2); 2.54 (3); 5.08 (4) [11]; calculation for
        viscoelastic medium (5);'
    speed_range:
      value: [0.03, 1.7]
      unit: m/s
      source: 'Southern and Thomas [11] investigated the collision of steel balls with
        diameters from 0.625 to 5 cm with rubber at room temperature and at speeds from 0.03 to
        1.7 m/sec, duration of the impact from  $10^{-3}$  to  $2 \cdot 10^{-2}$  sec.'
    duration_range:
      value: [1.0e-3, 2.0e-2]
      unit: s
      source: 'Southern and Thomas [11] investigated the collision of steel balls with
        diameters from 0.625 to 5 cm with rubber at room temperature and at speeds from 0.03 to
        1.7 m/sec, duration of the impact from  $10^{-3}$  to  $2 \cdot 10^{-2}$  sec.'
    dynamic_head_max:
      value: 0.03
      unit: '1'
      form: rho U0^2 / (2 G)
      source: 'For experiments [11]  $\rho U_0^2 / 2G \leq 0.03$ .'

constants:
  eq13_coefficient:
    value: 1.444
    unit: '1'
    form: E_d = coeff eta_i U0^2.2 / (rho^0.4 G_i^0.6 (1-nu)^0.4 R), SI units
    source: 'E_d = 1,444\eta_i U_0^{2.2} / \rho^{0.4} G_i^{0.6} (1-\nu)^{0.4} R. \quad (13)'
  small_s_slope:
    value: 3.460
    unit: '1'
    form: 1 - K = c1 g2/g1^{3/5}, c1 = 3 (4/5)^{2/5} B(3/2, 3/5)
    source: 'K \approx 1 - 3 \left( \frac{4}{5} \right)^{2/5} B \left( \frac{3}{2},
      \frac{3}{5} \right) \frac{g_2}{g_1^{3/5}} \approx 1 - 3,460 \frac{g_2}{g_1^{3/5}}.'
  eq11_coefficient:
    value: 11.136
    unit: '1'
    form: K = 1 - (120 pi / 11) tan(pi/10) beta
    source: 'K = 1 - \beta \frac{120\pi}{11} \operatorname{tg} \frac{\pi}{10} = 1 - 11,136
      \beta. \quad (11)'
