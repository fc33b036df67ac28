"""The HTML report of `snakemake --report`, built after the shared small pipeline run.

Read back from the data the report embeds: every figure (each PNG under results/) is there, with
the file's bytes and a caption; the numbers in the captions equal those of the results files
(read here with pandas and xarray), the closed form of Hertz's impact duration and the numbers
the paper prints; nothing is left unrendered; the front page names the paper; and results of
targets outside `rule all` (REPORT_IF_PRESENT) appear once they exist, not before.
"""

from __future__ import annotations

import base64
import html
import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import CONFIGS, REPO, SMALL, copy_workflow, proc_output, run_snakemake, write_config
from scipy.special import beta as beta_fn

from viscoimpact.io import read_netcdf

pytestmark = [pytest.mark.slow, pytest.mark.release]

PAPER_TITLE = "Collision of polymer particle with rigid barrier"
#: the paper's validity claims, text after Eq. (12)
PAPER_K_SMALL, PAPER_K_LARGE = 0.7, 0.02

#: a table cell of docutils' HTML (not <thead>)
CELL = re.compile(r"<t[hd](?:\s[^>]*)?>(.*?)</t[hd]>", re.S)


def _script_json(page: str, name: str):
    m = re.search(rf'<script id="[^"]*">\s*var {name} = (.*?);\s*</script>', page, re.S)
    assert m, f"no `var {name}` in the report"
    return json.loads(m.group(1))


def build_report(pipeline, dest, *targets, snakefile=None, work=None):
    """Run `snakemake --report dest [targets]`; return (results, categories, front page)."""
    proc = run_snakemake(snakefile or pipeline["snakefile"], work or pipeline["work"],
                         "--report", str(dest), *targets, configfile=pipeline["config"])
    assert proc.returncode == 0, proc_output(proc)
    page = dest.read_text(encoding="utf-8")
    return (_script_json(page, "results"), _script_json(page, "categories"),
            _script_json(page, "workflow_desc"))


@pytest.fixture(scope="module")
def report(pipeline, tmp_path_factory):
    return build_report(pipeline, tmp_path_factory.mktemp("report") / "report.html")


def _text(caption_html: str) -> str:
    """A caption's text: tags dropped, entities decoded, white space collapsed."""
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", caption_html)).split())


def _after(text: str, prefix: str) -> float:
    m = re.search(re.escape(prefix) + r"\s*([-+0-9.eE]+|inf)", text)
    assert m, f"{prefix!r} not in caption: {text}"
    return float(m.group(1))


def _range(text: str, prefix: str) -> tuple[float, float]:
    """The range "lo-hi" (or a single number) that follows ``prefix`` in ``text``."""
    num = r"[0-9]+(?:\.[0-9]+)?(?:e-?[0-9]+)?"
    m = re.search(re.escape(prefix) + rf"\s*({num})(?:-({num}))?", text)
    assert m, f"{prefix!r} not in caption: {text}"
    lo = float(m.group(1))
    return lo, float(m.group(2)) if m.group(2) else lo


def _materials() -> dict:
    """data/materials.yaml read here with yaml, not with viscoimpact.materials."""
    return yaml.safe_load((REPO / "src/viscoimpact/data/materials.yaml").read_text())


def _table(caption_html: str) -> list[list[str]]:
    rows = re.findall(r"<tr>(.*?)</tr>", caption_html, re.S)
    return [[_text(c) for c in CELL.findall(r)] for r in rows]


def test_every_figure_is_embedded_with_a_caption(pipeline, report):
    results, _, _ = report
    work = pipeline["work"]
    pngs = sorted(p.relative_to(work).as_posix() for p in (work / "results").rglob("*.png"))
    assert pngs, "the pipeline made no figure"
    embedded = sorted(k for k, v in results.items() if v["mime_type"] == "image/png")
    assert embedded == pngs
    for path in pngs:
        entry = results[path]
        data = base64.b64decode(entry["data_uri"].split("base64,", 1)[1])
        assert data == (work / path).read_bytes(), path
        assert len(_text(entry["caption"])) > 200, path


def test_every_figure_is_listed_as_png_and_pdf(pipeline, report):
    """Each figure the same way: its PNG shown and its PDF beside it, same category."""
    results, categories, _ = report
    pngs = [k for k, v in results.items() if v["mime_type"] == "image/png"]
    for png in pngs:
        pdf = png.removesuffix(".png") + ".pdf"
        assert pdf in results, f"{png} is in the report without its PDF"
        assert (pipeline["work"] / pdf).is_file()
        cats = {c for c, subs in categories.items() for files in subs.values()
                for f in files if f in (png, pdf)}
        assert len(cats) == 1, (png, cats)
    pdfs = [k for k, v in results.items() if v["mime_type"] == "application/pdf"]
    assert len(pdfs) == len(pngs)


def _cells_match(shown: list[str], raw: list[str], path: str) -> None:
    """A row shown in the report against the CSV's: numbers to <= 4 significant digits (and
    within 5e-4 of the CSV's), yes/no for booleans, text unchanged."""
    assert len(shown) == len(raw), path
    for a, b in zip(shown, raw, strict=True):
        try:
            x = float(b)
        except ValueError:
            x = None
        if b in ("True", "False"):
            assert a == ("yes" if b == "True" else "no"), (path, a, b)
        elif x is not None and b.strip():
            if math.isnan(x):
                assert a in ("", "nan"), (path, a, b)
                continue
            digits = re.sub(r"e.*$", "", a).replace("-", "").replace(".", "").lstrip("0")
            assert len(digits.rstrip("0")) <= 4, (path, a)  # significant digits
            assert float(a) == pytest.approx(x, rel=5e-4, abs=1e-300), (path, a, b)
        else:
            assert a == b, (path, a, b)


def test_captions_are_fully_rendered(report):
    results, _, front = report
    for path, entry in results.items():
        cap = entry["caption"]
        assert cap.strip(), path
        text = _text(cap)
        assert not re.search(r"\|[a-z0-9_]+\|", text), (path, text)  # undefined substitution
        assert "{{" not in cap and "{%" not in cap, path
        assert "system-message" not in cap and "docutils error" not in text.lower(), path
    assert "system-message" not in front


def test_fig2_caption_numbers_come_from_the_results(pipeline, report):
    results, _, _ = report
    work = pipeline["work"]
    text = _text(results["results/fig2/fig2_k_beta.png"]["caption"])
    validity = pd.read_csv(work / "results/fig2/asymptote_validity.csv").set_index("asymptote")
    small, large = validity.loc["small_beta"], validity.loc["large_beta"]
    cfg = SMALL["fig2"]

    assert f"on {cfg['n_beta']} log-spaced points" in text
    assert _after(text, "points in [") == pytest.approx(cfg["beta_min"])
    assert _after(text, f"{cfg['beta_min']:g}, ") == pytest.approx(cfg["beta_max"])
    assert _after(text, "tolerance of") == pytest.approx(100 * cfg["validity_tolerance"])
    # the measured edges, to the 3 (Eq. 11) and 2 (Eq. 12) significant digits shown (twice the
    # rounding error allowed)
    assert _after(text, "Eq. (11) holds for K >=") == pytest.approx(small["K_min"], rel=1e-2)
    assert _after(text, "(beta <=") == pytest.approx(small["beta_max"], rel=1e-2)
    assert _after(text, "Eq. (12) holds for K <=") == pytest.approx(large["K_max"], rel=0.1)
    assert _after(text, "(beta >=") == pytest.approx(large["beta_min"], rel=1e-2)
    errors = [float(x) for x in re.findall(r"off by ([0-9.eE+-]+) %", text)]
    np.testing.assert_allclose(
        errors, 100 * validity["rel_err_at_paper_bound"].to_numpy(), rtol=1e-2)
    # the paper's claims, as the paper prints them
    assert f"Eq. (11) for K >= {PAPER_K_SMALL:g}" in text
    assert f"Eq. (12) for K <= {PAPER_K_LARGE:g}" in text
    verdicts = re.findall(r"\(verdict: (agrees|differs), by the digits rule", text)
    assert verdicts == list(validity["verdict"])
    table = pd.read_csv(work / "results/replication.csv").set_index("id")["verdict"]
    assert verdicts == [table["small_beta_validity_K"], table["large_beta_validity_K"]]
    # Eq. (11)'s slope (120 pi/11) tan(pi/10)
    assert _after(text, "beta = 1 -") == pytest.approx(120 * np.pi / 11 * np.tan(np.pi / 10),
                                                       rel=1e-5)
    ds = read_netcdf(work / "results/fig2/k_beta.nc")
    assert _after(text, "K falls from") == pytest.approx(100 * float(ds["K"].max()), rel=1e-3)


def _dense_log(x, y, lo, hi, n=20001):
    """y (tabulated at x) on a dense log grid over [lo, hi], linear in ln x."""
    xs = np.geomspace(lo, hi, n)
    return xs, np.interp(np.log(xs), np.log(x), y)


def test_fig3_caption_numbers_come_from_the_results(pipeline, report):
    results, _, _ = report
    work = pipeline["work"]
    text = _text(results["results/fig3/fig3_energy.png"]["caption"])
    mat = _materials()["materials"]
    # the spheres and the published laws, as data/materials.yaml has them
    d_ps = ", ".join(f"{d:g}" for d in mat["PS"]["sphere_diameter"]["value"])
    assert f"spheres of {mat['PMMA']['sphere_diameter']['value']:g} mm (PMMA) and {d_ps} mm" in text
    for key, law in (("PMMA", "I"), ("PS", "II")):
        c, n = (mat[key]["Ed_fit_okuda_choi"]["value"][k] for k in ("c", "n"))
        assert f"{law}, E_d = {c:g} U0^{n:g}" in text, key
    assert f"line III, E_d = {mat['PMMA']['Ed_fit_law_III']['value']['c']:g} U0^2.2" in text
    # the coefficient of Eq. (13), (c1/2)(2/pi)^(2/5), c1 = 3 (4/5)^(2/5) B(3/2, 3/5)
    coeff = 1.5 * (4 / 5) ** 0.4 * beta_fn(1.5, 0.6) * (2 / np.pi) ** 0.4
    assert _after(text, "Eq. (13), E_d =") == pytest.approx(coeff, rel=5e-4)
    # the speeds of the data, from the E_d table
    table = pd.read_csv(REPO / "src/viscoimpact/data/okuda_choi_1979_Ed.csv", comment="#")
    assert _range(text, "(shaded,") == (table["speed_m_s"].min(), table["speed_m_s"].max())
    # panel (c): Ed(13)/Ed(full) - 1, sampled densely over the speeds of the data and searched
    # for the first speed where it leaves the tolerance
    ds = read_netcdf(work / "results/fig3/fig3_energy.nc")
    u0 = ds["U0"].values
    err = ds["Ed_eq13"].values / ds["Ed_full"].values - 1.0
    tol = SMALL["fig2"]["validity_tolerance"]
    assert f"within {100 * tol:g} % only below about" in text
    for name in ("PMMA", "PS"):
        rows = np.flatnonzero(ds["sample_material"].values == name)
        dense = [_dense_log(u0, err[k], table["speed_m_s"].min(), table["speed_m_s"].max())[1]
                 for k in rows]
        lo, hi = min(d.min() for d in dense), max(d.max() for d in dense)
        assert lo > 0  # Eq. (13) overestimates the loss over the data
        m = re.search(rf"([0-9.]+)-([0-9.]+) % \({name}\)", text)
        assert m, (name, text)
        np.testing.assert_allclose([float(m.group(1)), float(m.group(2))],
                                   [100 * lo, 100 * hi], rtol=5e-3)
        edges = []
        for k in rows:
            xs, ys = _dense_log(u0, err[k], u0[0], u0[-1])
            edges.append(xs[np.argmax(np.abs(ys) > tol)])
        shown = re.search(rf"([0-9.e-]+) m/s \({name}\)", text)
        assert shown, (name, text)
        assert float(shown.group(1)) == pytest.approx(min(edges), rel=3e-2)
    assert "overestimates the loss by" in text


def test_fig4_caption_numbers_come_from_the_results(pipeline, report):
    results, _, _ = report
    work = pipeline["work"]
    text = _text(results["results/fig4/fig4_impact.png"]["caption"])
    assert _text(results["results/fig4/br_spectrum.png"]["caption"]) == text  # one caption
    data = _materials()
    br, nr = data["materials"]["BR"], data["materials"]["NR"]
    st = data["experiments"]["southern_thomas_1972"]
    nu = SMALL.get("materials", {}).get("poisson_ratio_rubber", 0.5)
    E = br["tensile_modulus_minute"]["value"]
    assert _after(text, "of the printed tensile modulus E =") == pytest.approx(E)
    assert _after(text, "E/(2(1+nu)) = E/") == pytest.approx(2 * (1 + nu))
    assert _after(text, f"E/{2 * (1 + nu):g} =") == pytest.approx(E / (2 * (1 + nu)), rel=2e-3)
    assert _after(text, "prints G =") == pytest.approx(br["fig4a_elastic_modulus_legend"]["value"])
    assert _after(text, "T =") == pytest.approx(br["beta_T"]["value"])
    assert _after(text, "q =") == pytest.approx(br["beta_q"]["value"])
    assert _after(text, "C =") == pytest.approx(br["C_over_Ge"]["value"])
    assert _range(text, "the paper's speeds") == tuple(st["speed_range"]["value"])
    lam = nr["eta_over_G"]["value"]
    assert _after(text, "eta_i/G_i =") == pytest.approx(lam[0])
    assert _after(text, f"eta_i/G_i = {lam[0] * 1e5:g}e-5 to") == pytest.approx(lam[1])
    t_exp = st["duration_range"]["value"]
    assert _range(text, "the durations") == pytest.approx([1e3 * t for t in t_exp])
    assert f"G_i/G_e = {', '.join(f'{v:g}' for v in br['G_over_Ge_reported']['value'])}" in text
    assert f"eta_i = {', '.join(f'{v:g}' for v in br['eta_i_reported']['value'])} Pa s" in text
    assert f"(paper -{br['H_log_slope_reported']['value']:g})" in text
    # computed: BR K at the durations, G/G_e and eta_i at 2 and 20 ms, the slope of H
    impact = read_netcdf(work / "results/fig4/fig4_impact.nc")
    spectrum = read_netcdf(work / "results/fig4/br_spectrum.nc")
    np.testing.assert_allclose(_range(text, "where BR has K ="),
                               impact["K_BR_at_t_experiments"].values, rtol=0.06)
    m = re.search(r"against ([0-9.]+), ([0-9.]+) and ([0-9.]+), ([0-9.]+) Pa s", text)
    assert m, text
    np.testing.assert_allclose([float(g) for g in m.groups()],
                               [*spectrum["G_ratio_at"].values, *spectrum["eta_closed_at"].values],
                               rtol=5e-3)
    assert _after(text, "over 2-20 ms, -") == pytest.approx(float(spectrum["H_chord_slope"]),
                                                            rel=2e-3)
    # the legend's G as a shear modulus: Hertz t_i scales as G^(-2/5), so its ratio to the
    # viscoelastic t_i at the same X is hertz_ratio (G_e/G)^(2/5); where it passes 1
    ratio = impact["hertz_ratio"].values * (float(impact["G_e"]) / E) ** 0.4
    lt, lr = np.log(impact["t"].values), np.log(ratio)
    i = np.flatnonzero(np.diff(np.sign(lr)) != 0)
    assert i.size == 1, ratio
    i = int(i[0])
    t_cross = np.exp(lt[i] - lr[i] * (lt[i + 1] - lt[i]) / (lr[i + 1] - lr[i]))
    assert "against the text" in text
    assert _after(text, "cross the viscoelastic curve near t_i =") == pytest.approx(
        1e3 * t_cross, rel=0.05)


def test_approx7_caption_numbers_come_from_the_results(pipeline, report):
    results, _, _ = report
    work = pipeline["work"]
    text = _text(results["results/models/approx7.png"]["caption"])
    cfg = SMALL["hereditary"]
    assert f"diameter {', '.join(f'{100 * d:g}' for d in cfg['diameters'])} cm" in text
    speeds = _materials()["experiments"]["southern_thomas_1972"]["speed_range"]["value"]
    assert f"at {cfg['n_speeds']} speeds in {speeds[0]:g}-{speeds[1]:g} m/s" in text
    br = read_netcdf(work / "results/models/approx7_br.nc")
    for name, var in (("K_full/K_7 =", "K"), ("t_full/t_7 =", "t")):
        r = (br[f"{var}_full"] / br[f"{var}_7"]).values
        np.testing.assert_allclose(_range(text, name), [r.min(), r.max()], rtol=5e-3)
    alt = read_netcdf(work / "results/models/approx7_br_alt.nc")
    r = (alt["K_full"] / alt["K_7"]).values
    assert f"has this Newtonian part {br.attrs['newtonian_part']} " in text
    assert f"With it {alt.attrs['newtonian_part']} (" in text
    np.testing.assert_allclose(_range(text, "approx7_br_alt.nc), K_full/K_7 ="),
                               [r.min(), r.max()], rtol=5e-3)
    one = read_netcdf(work / "results/models/approx7_one_mode.nc")
    err = np.abs(one["K_full"].values / one["K_7"].values - 1)
    k = np.unravel_index(np.argmax(err), err.shape)
    assert _after(text, "reaches") == pytest.approx(err[k], rel=5e-2)
    assert _after(text, "at lambda/t_i =") == pytest.approx(one["lam_over_ti"].values[k],
                                                             rel=5e-2)


def test_br_full_caption_numbers_come_from_the_results(pipeline, report):
    results, _, _ = report
    text = _text(results["results/models/br_full.png"]["caption"])
    assert text.count("STAND-IN DATA") == 1 and "not available" in text
    ds = read_netcdf(pipeline["work"] / "results/models/br_full.nc")
    Ge = float(ds.attrs["G_e"])
    T, q, C = ds["params"].sel(model="kept").values
    assert _after(text, "kept, T =") == pytest.approx(1e3 * T, rel=5e-3)
    assert _after(text, "ms, q =") == pytest.approx(q, rel=5e-3)
    kept = text[text.index("kept, T ="):]
    assert _after(kept, "C =") == pytest.approx(C / Ge, rel=5e-3)
    assert _after(text, "the paper's, through (7): T =") == pytest.approx(
        1e3 * float(ds["params"].sel(model="paper", param="T")), rel=5e-3)
    r = (ds["K_paper_full"].sel(reading="kept") / ds["K_data"]).values
    np.testing.assert_allclose(_range(text, "miss the stand-in K by a factor"),
                               [r.min(), r.max()], rtol=5e-3)


def test_material_caption_numbers_come_from_the_results(pipeline, report):
    results, _, _ = report
    text = _text(results["results/models/material.png"]["caption"])
    assert "SYNTHETIC" in text and "not computed (material.calibration: false)" in text
    ds = read_netcdf(pipeline["work"] / "results/models/material.nc")
    err = np.maximum(np.abs(ds["K_lt"] / ds["K_full"] - 1).values,
                     np.abs(ds["t_lt"] / ds["t_full"] - 1).values)
    assert _after(text, "the rule") == pytest.approx(100 * err.max(), rel=5e-2)
    assert _after(text, "G =") == pytest.approx(float(ds.attrs["G_kv"]), rel=5e-3)


#: the paper's numbers that the captions used to type (issue #6): they come from the results
TYPED = ["1.517e-3", "0.362", "0.87", "1.4e6", "9.8 mm", "9.85", "8.09", "0.0439", "2.35",
         "0.146", "2.18", "0.0831", "1.444", "23-55", "0.6 m/s", "0.05 m/s", "0.03-1.7",
         "4.3-4.9", "4.3e-5", "4.9e-5", "1-20 ms", "2-20 ms", "2.7", "1.6", "2.3e3",
         "5.7e3", "0.47"]


def typed_numbers(text: str, typed=TYPED) -> list[str]:
    """The entries of ``typed`` that occur in ``text`` as a number (not inside a longer one:
    "2.7" is not in "12.75"), a Jinja or reST expression included."""
    found = []
    for t in typed:
        if re.search(rf"(?<![0-9.]){re.escape(t)}(?![0-9])", text):
            found.append(t)
    return found


def test_typed_numbers_finds_what_the_captions_used_to_type():
    old = ("T = 1.517e-3 s, q = 0.362, C = 0.87 G_e. speeds 0.03-1.7 m/s, eta_i/G_i = "
           "4.3-4.9e-5 s; overestimates the loss by 23-55 %; within 10 % only below about "
           "0.6 m/s (PMMA) and 0.05 m/s (PS); numbers 2.7, 1.6, 2.3e3, 5.7e3 Pa s")
    assert set(typed_numbers(old)) >= {"1.517e-3", "0.362", "0.87", "0.03-1.7", "4.3-4.9",
                                       "23-55", "0.6 m/s", "0.05 m/s", "2.7", "1.6", "2.3e3",
                                       "5.7e3"}
    assert typed_numbers("U0 from 12.75 to 0.3625 m/s, 10.146 and 1.4e60") == []


@pytest.mark.parametrize("caption", sorted(p.name for p in (REPO / "workflow/report").glob(
    "*.rst")))
def test_no_caption_types_the_papers_numbers(caption):
    text = Path(REPO / "workflow/report" / caption).read_text(encoding="utf-8")
    assert typed_numbers(text) == [], caption


def test_fig1_caption_table_matches_the_dataset(pipeline, report):
    results, _, _ = report
    cap = results["results/fig1/fig1_contact_radius.png"]["caption"]
    ds = read_netcdf(pipeline["work"] / "results/fig1/contact_radius.nc")
    header, *rows = _table(cap)
    assert header == ["s", "K", "t_m/t_i", "tau_i(1, s)", "y_m(1, s)"]
    assert len(rows) == ds.sizes["s"]
    for i, row in enumerate(rows):
        s, k, ratio, tau_i, y_m = (float(c.rstrip(" %")) for c in row)
        assert s == pytest.approx(float(ds["s"][i]))
        assert k == pytest.approx(100 * float(ds["K"][i]), rel=1e-3)
        assert ratio == pytest.approx(float(ds["tau_m"][i] / ds["tau_i"][i]), rel=1e-3)
        assert tau_i == pytest.approx(float(ds["tau_i"][i]), rel=1e-5)
        assert y_m == pytest.approx(float(ds["y_m"][i]), rel=1e-3)
    text = _text(cap)
    if 0.0 in ds["s"].values:  # the elastic curve against Hertz's closed form
        hertz = (4 / 5) ** (3 / 5) * beta_fn(2 / 5, 1 / 2)
        assert _after(text, "Hertz's (4/5)^(3/5) B(2/5, 1/2) =") == pytest.approx(hertz, rel=1e-8)
        assert _after(text, "the solver gives tau_i =") == pytest.approx(hertz, rel=1e-8)


@pytest.mark.parametrize(("path", "category"), [
    ("results/fig2/asymptote_validity.csv", "Fig. 2"), ("results/replication.csv", "Replication")])
def test_tables_are_shown_with_the_csv_values(pipeline, report, path, category):
    """The validity and replication tables are tables in the report (not a download link),
    every cell the CSV's, numbers to 4 significant digits."""
    results, categories, _ = report
    assert path in results and results[path]["mime_type"] == "text/csv"
    assert path in categories[category]["Other"]
    header, *rows = _table(results[path]["caption"])
    raw = pd.read_csv(pipeline["work"] / path, dtype=str, keep_default_na=False)
    assert header == list(raw.columns)
    assert len(rows) == len(raw) > 0
    for shown, line in zip(rows, raw.itertuples(index=False, name=None), strict=True):
        _cells_match(shown, list(line), path)


def test_front_page_names_the_paper_and_links_every_category(report):
    _, categories, front = report
    assert PAPER_TITLE in html.unescape(front)
    for cat in categories:
        assert f">{html.escape(cat)}</a>" in front, cat


DEMO_RULE = '''
rule demo_extra:
    output:
        report("results/extra/demo.txt", caption="../report/demo.rst", category="Bench"),
    shell:
        "echo demo > {output}"


REPORT_IF_PRESENT.append("results/extra/demo.txt")
'''


def test_targets_outside_all_are_reported_once_they_exist(pipeline, tmp_path):
    """A rule outside `rule all` (like bench) that extends REPORT_IF_PRESENT: its output is in
    the report of `report_targets` once it exists, never in the default one."""
    snakefile = copy_workflow(tmp_path / "wf")
    (tmp_path / "wf/workflow/rules/demo.smk").write_text(DEMO_RULE)
    (tmp_path / "wf/workflow/report/demo.rst").write_text("A demo of an extra target.\n")
    with open(snakefile, "a") as fh:
        fh.write('\ninclude: "workflow/rules/demo.smk"\n')
    work = tmp_path / "work"
    shutil.copytree(pipeline["work"], work, symlinks=True)
    demo = "results/extra/demo.txt"
    kw = {"snakefile": snakefile, "work": work}

    before, _, _ = build_report(pipeline, tmp_path / "before.html", "report_targets", **kw)
    assert demo not in before and "results/fig2/fig2_k_beta.png" in before
    (work / demo).parent.mkdir(parents=True)
    (work / demo).write_text("demo\n")  # as `snakemake demo_extra` would (without metadata)
    after, categories, _ = build_report(pipeline, tmp_path / "after.html", "report_targets", **kw)
    assert demo in after and "Bench" in categories
    assert set(before) <= set(after)
    default, _, _ = build_report(pipeline, tmp_path / "default.html", **kw)
    assert demo not in default


BENCH_CHARTS = ("results/bench/work_precision.png", "results/bench/work_precision.pdf",
                "results/bench/stability.png", "results/bench/stability.pdf")


def test_report_after_bench_shows_the_bench_charts(pipeline, tmp_path):
    """`make report` after `make bench` (here a small bench, tests/configs/bench_small.yaml):
    the charts are in the report of report_targets, under Benchmark, with their captions."""
    work = tmp_path / "work"
    shutil.copytree(pipeline["work"], work, symlinks=True)
    bench = yaml.safe_load((CONFIGS / "bench_small.yaml").read_text())
    cfg = write_config(tmp_path / "cfg.yaml", {**SMALL, **bench})
    proc = run_snakemake(pipeline["snakefile"], work, "--cores", "2", "bench", configfile=cfg,
                         timeout=900)
    assert proc.returncode == 0, proc_output(proc)
    # `make report`: bring report_targets up to date (nothing to do), then the report
    proc = run_snakemake(pipeline["snakefile"], work, "--cores", "1", "report_targets",
                         configfile=cfg)
    assert proc.returncode == 0, proc_output(proc)
    assert "Nothing to be done" in proc.stdout + proc.stderr
    results, categories, _ = build_report({"config": cfg}, tmp_path / "report.html",
                                          "report_targets", snakefile=pipeline["snakefile"],
                                          work=work)
    for path in BENCH_CHARTS:
        assert path in results, path
        assert path in {f for subs in categories["Benchmark"].values() for f in subs}
        assert len(_text(results[path]["caption"])) > 200, path
    data = base64.b64decode(results[BENCH_CHARTS[0]]["data_uri"].split("base64,", 1)[1])
    assert data == (work / BENCH_CHARTS[0]).read_bytes()
