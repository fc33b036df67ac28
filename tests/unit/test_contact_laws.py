"""Contact laws of DEM and multibody codes (viscoimpact.contact_laws).

Checks against independent results: each law integrated numerically (integrate_law, an ODE
solver) against what it was calibrated to return and against the closed forms and quadratures
the module uses; the damped oscillator's closed form; Hertz's contact time from the Beta
function; Eq. (11) of the paper at low speed; the exported parameters run through the codes'
force formulas as transcribed from their sources.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from scipy.special import beta as beta_fn

from viscoimpact.kelvin_voigt import solve_kelvin_voigt
from viscoimpact.replication import contact_laws as cl
from viscoimpact.scales import scales

M, R, NU = 4.0e-3, 5.0e-3, 0.5          # a 1 cm sphere of 4 g
G = 1.0e9
E_STAR = 2 * G / (1 - NU)
K_H = 4.0 / 3.0 * E_STAR * np.sqrt(R)
#: Hertz: tau_i(1, 0) = (4/5)^{3/5} B(2/5, 1/2) (paper, text before Eq. 11)
TAU_HERTZ = (4 / 5) ** 0.6 * beta_fn(0.4, 0.5)


@pytest.fixture(scope="module")
def pmma():
    c = cl.paper_case("PMMA", n_speeds=9)
    return c, cl.compare_laws(c["material"], c["M"], c["R"], c["speeds"], c["U_ref"], c["nu"])


def test_hertz_stiffness_is_the_papers_force_scale():
    # F0/h0^{3/2} of Eqs. (8)-(9) for any speed, and (4/3) E* sqrt(R) with E* = E/(1 - nu^2)
    for nu in (0.3, 0.5):
        sc = scales(G, R, 10.0, nu, M=M)
        k = cl.hertz_stiffness(G, R, nu)
        assert k == pytest.approx(float(sc.F0 / sc.h0**1.5), rel=1e-13)
        E = 2 * G * (1 + nu)
        assert k == pytest.approx(4 / 3 * E / (1 - nu**2) * np.sqrt(R), rel=1e-13)


def test_kelvin_voigt_without_damping_is_hertz():
    # t_c = (4/5)^{3/5} B(2/5,1/2) (3/4)^{2/5} (M^2/(R E*^2 U))^{1/5} = 2.868... (.)^{1/5}
    coef = TAU_HERTZ * 0.75**0.4
    assert coef == pytest.approx(2.868, abs=1e-3)
    for U in (0.1, 30.0):
        e, tc = cl.integrate_law(cl.kelvin_voigt_law(M, K_H, 0.0), U)
        assert e == pytest.approx(1.0, abs=1e-9)
        assert tc == pytest.approx(coef * (M**2 / (R * E_STAR**2 * U)) ** 0.2, rel=1e-9)


@pytest.mark.parametrize("end,no_tension", [("contact", False), ("force", True)])
def test_kelvin_voigt_solver_agrees_with_integration(end, no_tension):
    A, U = 2e-6, 50.0
    e, tc = cl.integrate_law(cl.kelvin_voigt_law(M, K_H, A), U, no_tension)
    s = A * (K_H / M) ** 0.4 * U**0.2
    r = solve_kelvin_voigt(1.0, s, end=end)
    assert float(r.eps) == pytest.approx(e, rel=1e-8)
    assert float(r.tau_c) * (M / K_H) ** 0.4 * U**-0.2 == pytest.approx(tc, rel=1e-8)


@pytest.mark.parametrize("e", [0.2, 0.6, 0.95])
def test_linear_constant_e_is_exact_at_every_speed(e):
    # damped oscillator: e = exp(-zeta pi/sqrt(1 - zeta^2)), t_c = pi/(omega0 sqrt(1 - zeta^2))
    z = cl.damping_ratio(e)
    assert np.exp(-z * np.pi / np.sqrt(1 - z * z)) == pytest.approx(e, rel=1e-14)
    k = 1e6
    w0 = np.sqrt(k / M)
    law = cl.linear_law(M, k, 2 * z * np.sqrt(M * k))
    for U in (1e-3, 1.0, 300.0):
        er, tc = cl.integrate_law(law, U)
        assert er == pytest.approx(e, rel=1e-9)
        assert tc == pytest.approx(np.pi / (w0 * np.sqrt(1 - z * z)), rel=1e-9)
        # clipped force: Schwager & Poschel's closed form
        ec, tcc = cl.integrate_law(law, U, no_tension=True)
        e2, t2 = cl.linear_response(z, w0, no_tension=True)
        assert ec == pytest.approx(e2, rel=1e-8) and tcc == pytest.approx(t2, rel=1e-8)
        assert ec > e


def test_hertz_constant_e_is_speed_independent_and_exact_with_tension():
    for e in (0.3, 0.8):
        law = cl.hertz_tsuji_law(M, K_H, e)
        e1, t1 = cl.integrate_law(law, 0.5)
        e2, t2 = cl.integrate_law(law, 50.0)
        assert e1 == pytest.approx(e, rel=1e-8) and e2 == pytest.approx(e, rel=1e-8)
        assert t2 / t1 == pytest.approx(100.0**-0.2, rel=1e-8)   # Hertz scaling U^(-1/5)
        # clipped: the damped linear oscillator's e with the same damping ratio (closed form)
        ec = cl.integrate_law(law, 5.0, no_tension=True)[0]
        assert ec > e + 0.005
        assert ec == pytest.approx(cl.linear_response(cl.damping_ratio(e), 1.0, True)[0],
                                   rel=1e-8)
        assert cl.hertz_const_e_restitution(e, True) == pytest.approx(ec, rel=1e-8)


@pytest.mark.parametrize("x0", [1e-3, 0.04, 0.3, 1.0, 5.0])
@pytest.mark.parametrize("n", [1.0, 1.5])
def test_hunt_crossley_closed_forms_against_integration(x0, n):
    # F = k d^n (1 + a v) at U = 1, k = M = 1: x0 = a
    i = int(4 * n)
    law = cl.ForceLaw(1.0, ((1.0, i, 0), (x0, i, 1)))
    e, tc = cl.integrate_law(law, 1.0, rtol=1e-11)
    assert cl.hc_restitution(x0) == pytest.approx(e, rel=1e-9)
    assert cl.hc_contact_time(x0, n) == pytest.approx(tc, rel=1e-9)
    # the force never pulls: clipping changes nothing
    assert cl.integrate_law(law, 1.0, no_tension=True, rtol=1e-11)[0] == pytest.approx(e,
                                                                                      rel=1e-9)


def test_hunt_crossley_limits():
    assert cl.hc_contact_time(0.0, 1.5) == pytest.approx(TAU_HERTZ, rel=1e-12)
    assert cl.hc_contact_time(0.0, 1.0) == pytest.approx(np.pi, rel=1e-12)
    # sticking limit: e -> 1/x0 from below
    assert cl.hc_restitution(200.0) == pytest.approx(1 / 200.0, rel=1e-12)
    assert cl.hc_contact_time(200.0) == np.inf


def _realised(law: str, e: float) -> float:
    """e of the multibody law calibrated at v0 = 1 and integrated at v0."""
    chi = cl.CHI[law](e)
    return cl.integrate_law(cl.hertz_hc_law(M, K_H, chi * K_H / 1.0), 1.0)[0]


def test_multibody_laws_return_their_e_to_the_accuracy_of_their_chi():
    # Hunt-Crossley and Lankarani-Nikravesh: energy balances along the elastic path, exact as
    # e -> 1 with an error O((1-e)^2) (they dissipate too little)
    for e in (0.9, 0.99, 0.999):
        d_hc = _realised("hunt_crossley", e) - e
        d_ln = _realised("lankarani_nikravesh", e) - e
        assert 0 < d_hc <= (1 - e) ** 2
        assert 0 < d_ln <= 2 * (1 - e) ** 2
    # Flores et al.: within 7 % in 1 - e over the whole range (not exact as e -> 1: 1.066)
    for e in (0.1, 0.5, 0.9, 0.999):
        assert abs((1 - _realised("flores", e)) / (1 - e) - 1) < 0.07
    # Gonthier et al.: exact as e -> 0, a third too dissipative in 1 - e as e -> 1
    for e in (0.05, 0.1):
        assert abs((1 - _realised("gonthier", e)) / (1 - e) - 1) < 2e-3
    assert (1 - _realised("gonthier", 0.999)) / (1 - 0.999) == pytest.approx(4 / 3, rel=3e-3)
    # the exact inverse returns e
    for e in (0.05, 0.5, 0.97):
        x = cl.chi_exact(e)
        assert cl.integrate_law(cl.hertz_hc_law(M, K_H, x * K_H), 1.0)[0] == pytest.approx(
            e, rel=1e-9)
    assert cl.chi_exact(0.9999) / (1.5 * 1e-4) == pytest.approx(1.0, rel=1e-3)


def test_model_tends_to_eq11_at_low_speed():
    # K = 1 - (120 pi/11) tan(pi/10) beta as beta -> 0 (Eq. 11), NR ball at creeping speeds
    c11 = 120 * np.pi / 11 * np.tan(np.pi / 10)
    assert c11 == pytest.approx(11.136, abs=1e-3)
    c = cl.paper_case("NR", n_speeds=3)
    U = np.array([1e-12, 1e-10, 1e-8])
    ds = cl.compare_laws(c["material"], c["M"], c["R"], U, 1e-10, c["nu"],
                         laws=("hertz_const_e",))
    ratio = (1 - ds["e_model"].values ** 2) / ds["beta_model"].values
    err = np.abs(ratio / c11 - 1)
    assert err[0] < 2e-3 and np.all(np.diff(err) > 0)


def test_dataset_metadata_and_calibration(pmma):
    c, ds = pmma
    for v in list(ds.data_vars) + list(ds.coords):
        assert ds[v].attrs.get("long_name") and "units" in ds[v].attrs, v
    assert list(ds["law"].values) == list(cl.LAWS)
    assert np.any(ds["speed"].values == c["U_ref"])
    ref = ds.sel(speed=c["U_ref"])
    for law in ("linear_const_e", "hertz_const_e", "drake_point"):
        assert abs(float(ref["rel_err_e"].sel(law=law))) < 1e-8
    for law in ("linear_const_e", "drake_point"):
        assert abs(float(ref["rel_err_t"].sel(law=law))) < 1e-8
    assert np.all(np.isfinite(ds["e_law"].values))
    # duration-matched stiffness: every law's t_c equals t_i at U_ref
    dd = cl.compare_laws(c["material"], c["M"], c["R"], c["speeds"], c["U_ref"], c["nu"],
                         stiffness="duration", laws=("hertz_const_e", "flores", "kelvin_voigt"))
    assert np.all(np.abs(dd["rel_err_t"].sel(speed=c["U_ref"]).values) < 1e-9)


def test_adequacy_table_on_known_errors():
    U = np.geomspace(1.0, 100.0, 21)
    err = 0.05 * np.log10(U / 10.0)          # 0 at U_ref = 10, +-0.1 at the ends
    law = xr.DataArray(np.vstack([err, np.full_like(U, 0.5)]), dims=("law", "speed"),
                       coords={"law": ["a", "b"], "speed": U})
    ds = xr.Dataset({"rel_err_e": law, "rel_err_t": 0 * law},
                    attrs={"U_ref_m_s": 10.0, "material": "X"})
    t = cl.adequacy_table(ds, tolerances=(0.012, 0.2))
    row = t[(t.law == "a") & (t.quantity == "e") & (t.tolerance == 0.012)].iloc[0]
    # |err| <= 0.012 for |log10(U/10)| <= 0.24: grid points (step 0.1) 10^0.8 .. 10^1.2
    assert row.U_low == pytest.approx(10**0.8) and row.U_high == pytest.approx(10**1.2)
    assert not row.whole_low and not row.whole_high
    row = t[(t.law == "a") & (t.quantity == "e") & (t.tolerance == 0.2)].iloc[0]
    assert row.whole_low and row.whole_high
    row = t[(t.law == "b") & (t.quantity == "e") & (t.tolerance == 0.2)].iloc[0]
    assert np.isnan(row.U_low) and np.isnan(row.U_high)


def _yeff(E1, nu1, E2, nu2):
    return 1.0 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)


def test_exports_reproduce_the_model_through_the_codes_formulas(tmp_path):
    # the codes' normal forces as written in their sources (CODE_SOURCES), fed the exported
    # values, must give the model's e (and t_i where matched) at U_ref
    c = cl.paper_case("NR", n_speeds=3)
    mat, m, r, U = c["material"], c["M"], c["R"], c["U_ref"]
    ex = {code: cl.export_parameters(mat, m, r, U, code, nu=c["nu"]) for code in cl.CODES}
    e0, t0 = ex["lammps"]["target"]["e"], ex["lammps"]["target"]["t_i_s"]
    beta = np.log(e0) / np.sqrt(np.log(e0) ** 2 + np.pi**2)

    def p(code, variant, name):
        return ex[code]["variants"][variant]["parameters"][name]["value"]

    # LAMMPS fix wall/gran hertz/material: E_eff = E/(2(1-nu^2)); coeff_restitution damping
    E_eff = p("lammps", 0, "E") / (2 * (1 - c["nu"] ** 2))
    k = 4 / 3 * E_eff * np.sqrt(r)
    damp = -np.sqrt(1.5) * 2 * np.sqrt(5 / 6) * np.log(e0) / np.sqrt(np.pi**2 + np.log(e0) ** 2)
    law = cl.ForceLaw(m, ((k, 6, 0), (damp * np.sqrt(m * k), 1, 1)))   # damp sqrt(m F/d)
    assert cl.integrate_law(law, U)[0] == pytest.approx(e0, rel=1e-8)
    # LIGGGHTS model hertz: gamman = -2 sqrt(5/6) betaeff sqrt(Sn meff), Sn = 2 Yeff sqrt(R d)
    Y = _yeff(p("liggghts", 0, "youngsModulus"), c["nu"], 1e6 * p("liggghts", 0,
                                                                   "youngsModulus"), c["nu"])
    law = cl.ForceLaw(m, ((4 / 3 * Y * np.sqrt(r), 6, 0),
                          (2 * np.sqrt(5 / 6) * abs(beta) * np.sqrt(2 * Y * np.sqrt(r) * m), 1,
                           1)))
    assert cl.integrate_law(law, U)[0] == pytest.approx(e0, rel=1e-6)
    # MercuryDPM linear species: stiffness = mass/2 (pi^2/tc^2 + (disp/mass)^2),
    # disp = -mass ln(e)/tc, with mass = the exported 2/(1/m1 + 1/m2)
    ms, tc, ee = (p("mercurydpm", 1, "mass"), p("mercurydpm", 1, "tc"),
                  p("mercurydpm", 1, "e"))
    disp = -ms / tc * np.log(ee)
    law = cl.linear_law(m, 0.5 * ms * ((np.pi / tc) ** 2 + (disp / ms) ** 2), disp)
    er, tr = cl.integrate_law(law, U)
    assert er == pytest.approx(e0, rel=1e-8) and tr == pytest.approx(t0, rel=1e-8)
    # Yade ViscElMat on a massless wall: massR = M/2, clipped force
    tc, en = p("yade", 0, "tc"), p("yade", 0, "en")
    mR = m / 2
    law = cl.linear_law(m, mR * (np.pi**2 + np.log(en) ** 2) / tc**2, -2 * mR * np.log(en) / tc)
    er, tr = cl.integrate_law(law, U, no_tension=True)
    assert er == pytest.approx(e0, rel=1e-8) and tr == pytest.approx(t0, rel=1e-8)
    # Chrono (clips): the corrected restitution input realises e0
    law = cl.hertz_tsuji_law(m, ex["chrono"]["target"]["k_hertz_N_m1.5"],
                             p("chrono", 0, "e_for_exact_match"))
    assert cl.integrate_law(law, U, no_tension=True)[0] == pytest.approx(e0, rel=1e-7)
    # Drake: fn = k x (1 + d v)
    law = cl.linear_hc_law(m, p("drake", 0, "point_contact_stiffness"),
                           p("drake", 0, "hunt_crossley_dissipation"))
    er, tr = cl.integrate_law(law, U)
    assert er == pytest.approx(e0, rel=1e-8) and tr == pytest.approx(t0, rel=1e-8)
    # Simbody (HuntCrossleyForce.h): k = (4/3) sqrt(R) E with E the stiffness (plane-strain
    # modulus, Pa), f = k x^(3/2) (1 + 3/2 c xdot); e and t_c as exported
    ks, cs = p("simbody", 0, "stiffness"), p("simbody", 0, "dissipation")
    kk = 4 / 3 * ks * np.sqrt(r)
    er, tr = cl.integrate_law(cl.hertz_hc_law(m, kk, 1.5 * cs * kk), U)
    assert er == pytest.approx(e0, rel=1e-8)
    assert tr == pytest.approx(ex["simbody"]["variants"][0]["realised_at_U_ref"]["t_c_s"],
                               rel=1e-8)
    # LAMMPS damping tsuji (pair_granular.rst): eta_n = alpha(e) sqrt(m k_n a), the
    # polynomial alpha(e) of the entered e; hertz: F = k_n a d, a = sqrt(R d)
    et = p("lammps", 4, "e_tsuji")
    alpha = np.polyval([4.8218, -18.022, 27.467, -22.348, 11.087, -4.2783, 1.2728], et)
    kn = p("lammps", 4, "kn") * np.sqrt(r)
    assert cl.integrate_law(cl.ForceLaw(m, ((kn, 6, 0), (alpha * np.sqrt(m * kn), 1, 1))),
                            U)[0] == pytest.approx(e0, rel=1e-8)
    # LAMMPS damping viscoelastic: eta_n = eta_n0 a m_eff, against gran/hertz/history's
    # F = sqrt(d R)(Kn d - m gamma_n v): the same law
    assert p("lammps", 5, "eta_n0") == pytest.approx(p("lammps", 2, "gamma_n"), rel=1e-12)
    # LAMMPS hooke + mass_velocity: F = kn d + eta_n0 m v
    er, tr = cl.integrate_law(cl.linear_law(m, p("lammps", 6, "kn"),
                                            p("lammps", 6, "eta_n0") * m), U)
    assert er == pytest.approx(e0, rel=1e-8) and tr == pytest.approx(t0, rel=1e-8)
    # Yade Mindlin (clipped): c_n = 2 betan sqrt(m 3/2 k_no d^(1/2)), k_no = 4/3 E sqrt(R/2)
    # with E = young against a rigid wall (E_eff = young/(1 - nu^2)); and Yade 2023.02a's en
    # -> betan (Thornton 2013, B6-B7, coefficients of HertzMindlin.cpp)
    kno = 4 / 3 * p("yade", 1, "young") / (1 - c["nu"] ** 2) * np.sqrt(r / 2)
    bn = p("yade", 1, "betan")
    law = cl.ForceLaw(m, ((kno, 6, 0), (2 * bn * np.sqrt(1.5 * m * kno), 1, 1)))
    assert cl.integrate_law(law, U, no_tension=True)[0] == pytest.approx(e0, rel=1e-7)
    en = p("yade", 1, "en")
    h = [-6.918798, -16.41105, 146.8049, -796.4559, 2928.711, -7206.864, 11494.29,
         -11342.18, 6276.757, -1489.915]
    a = en * sum(hi * en**i for i, hi in enumerate(h))
    assert np.sqrt(1 / (1 - (1 + en) ** 2 * np.exp(a)) - 1) == pytest.approx(bn, rel=1e-10)
    # MUSEN PW Hertz-Mindlin: F = 2/3 d K_n + 2 sqrt(5/6) |alpha| sqrt(K_n m) v,
    # K_n = 2 E_eq sqrt(R d), alpha = ln e/sqrt(pi^2 + ln^2 e)
    Eq = _yeff(p("musen", 0, "young_modulus"), c["nu"], 1e6 * p("musen", 0, "young_modulus"),
               c["nu"])
    ee = p("musen", 0, "restitution_coefficient")
    al = abs(np.log(ee)) / np.sqrt(np.pi**2 + np.log(ee) ** 2)
    law = cl.ForceLaw(m, ((4 / 3 * Eq * np.sqrt(r), 6, 0),
                          (2 * np.sqrt(5 / 6) * al * np.sqrt(2 * Eq * np.sqrt(r) * m), 1, 1)))
    assert cl.integrate_law(law, U)[0] == pytest.approx(e0, rel=1e-6)
    # no placeholder left in a snippet, and every snippet states its units
    for code, d in ex.items():
        for v in d["variants"]:
            assert "..." not in v["input"] and "mu_s" not in v["input"], (code, v["name"])
            assert "units" in v["input"].lower(), (code, v["name"])
    # the writer: one JSON per code and the table
    paths = cl.write_exports(tmp_path, mat, m, r, U, codes=("drake", "yade"), nu=c["nu"])
    assert json.loads(paths["drake"].read_text())["code"] == "drake"
    assert ": NaN" not in paths["yade"].read_text()  # strict JSON: NaN written as null
    assert paths["table"].read_text().splitlines()[0] == "U0_m_s,e,t_i_s,K,beta"


@pytest.mark.parametrize("call,match", [
    (lambda: cl.compare_laws("PMMA", -1.0, R, [1, 2], 1.5), "M must be finite and > 0"),
    (lambda: cl.compare_laws("PMMA", M, R, [2, 1], 1.5), "strictly increasing"),
    (lambda: cl.compare_laws("PMMA", M, R, [1, 2], 3.0), "U_ref must lie within"),
    (lambda: cl.compare_laws("PMMA", M, R, [1, 2], 1.5, nu=0.7), r"nu must .*0\.7"),
    (lambda: cl.compare_laws("PVC", M, R, [1, 2], 1.5), "material must be one of"),
    (lambda: cl.compare_laws("PMMA", M, R, [1, 2], 1.5, laws=("hooke",)), "laws must be"),
    (lambda: cl.compare_laws("PMMA", M, R, [1, 2], 1.5, stiffness="E"), "stiffness must"),
    (lambda: cl.adequacy_table(xr.Dataset(), tolerances=(0.1,)), "ds must come from"),
    (lambda: cl.adequacy_table(xr.Dataset(), tolerances=(-1,)), "tolerances must be"),
    (lambda: cl.export_parameters("PMMA", M, R, 50.0, "pfc"), "code must be one of"),
    (lambda: cl.hc_restitution(-1.0), "x0 must be finite"),
    (lambda: cl.damping_ratio(1.2), r"e must be a number in \(0, 1\); got 1\.2"),
    (lambda: cl.integrate_law(cl.linear_law(M, 1.0, 0.0), 0.0), "U must be finite and > 0"),
])
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_speed_range_of_an_export_against_compare_laws():
    # the largest e error over the range of the laws as matched at U_ref, from the export's
    # speed_range, against compare_laws over the same speeds (Calibration.evaluate: another
    # route); the least-squares constant e is the mean of the model's e there
    c = cl.paper_case("NR", n_speeds=7)
    mat, m, r, U = c["material"], c["M"], c["R"], c["U_ref"]
    speeds = np.union1d(c["speeds"], [U])
    ds = cl.compare_laws(mat, m, r, speeds, U, c["nu"], laws=("linear_const_e", "drake_point"))
    for code, law in (("drake", "drake_point"), ("mercurydpm", "linear_const_e")):
        ex = cl.export_parameters(mat, m, r, U, code, nu=c["nu"], speeds=speeds)
        v = next(v for v in ex["variants"] if v["law"] == law)
        err = np.abs(ds["rel_err_e"].sel(law=law).values)
        sr = v["speed_range"]
        assert sr["match_at_U_ref"]["max_abs_rel_err_e"] == pytest.approx(err.max(), rel=1e-8)
        assert sr["match_at_U_ref"]["at_speed_m_s"] == speeds[int(np.argmax(err))]
    ls = v["speed_range"]["least_squares"]
    assert ls["e_at_U_ref"]["value"] == pytest.approx(float(ds["e_model"].mean()), rel=1e-12)
    assert ls["parameters"]["e"]["value"] == pytest.approx(ls["e_at_U_ref"]["value"])
