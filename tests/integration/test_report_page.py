"""The readable report page (results/index.html, viscoimpact.reportpage) in a real browser.

Built from `snakemake --report` of the shared small run and opened in Debian's Chromium through
playwright (`make browser` installs both; without them the test skips and says why), at a
1280 px wide window: no table is wider than the page, every image loads, every link resolves
(a file beside the page, or an anchor on it), the console shows no error, and the verdict
filter of the replication table hides exactly the rows of the verdicts unticked (against the
CSV, read with pandas).  The screenshots stay in the test's output (printed path; set
VISCOIMPACT_SCREENSHOTS to keep them in a folder of your choice).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from urllib.parse import unquote, urlparse

import pandas as pd
import pytest
from conftest import proc_output, run_snakemake

from viscoimpact.reportpage import NO_BENCH, build_page, read_report

pytestmark = [pytest.mark.slow, pytest.mark.release]

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
WIDTH = 1280
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-dev-shm-usage", "--disable-extensions", "--no-first-run"]


@pytest.fixture(scope="module")
def page_files(pipeline, tmp_path_factory):
    """The shared run's results with Snakemake's report and the page built beside them."""
    work = pipeline["work"]
    report = work / "results/report.html"
    proc = run_snakemake(pipeline["snakefile"], work, "--report", str(report),
                         configfile=pipeline["config"])
    assert proc.returncode == 0, proc_output(proc)
    page = build_page(report, work / "results/index.html")
    yield report, page
    report.unlink(missing_ok=True)  # the shared run's results as they were
    page.unlink(missing_ok=True)


def test_page_without_browser_lists_each_result_once(page_files):
    report, page = page_files
    results, _, front = read_report(report)
    text = page.read_text(encoding="utf-8")
    assert 'href="index.html"' in front  # the report links the page
    pngs = [k for k in results if k.endswith(".png")]
    for png in pngs:
        rel = png.removeprefix("results/")
        assert text.count(f'<img src="{rel}"') == 1, png
        assert text.count(f'href="{rel.removesuffix(".png")}.pdf">PDF</a>') == 1, png
    assert "<img" not in text.split('id="benchmarks"')[1].split("</h2>")[0]
    if not any(k.startswith("results/bench/") for k in results):
        assert NO_BENCH in text


def _screenshot_dir(tmp_path: Path) -> Path:
    out = Path(os.environ.get("VISCOIMPACT_SCREENSHOTS", tmp_path / "screenshots"))
    out.mkdir(parents=True, exist_ok=True)
    return out


def test_page_in_chromium(page_files, tmp_path):
    sync_api = pytest.importorskip("playwright.sync_api",
                                   reason="playwright not installed: make browser")
    if not Path(CHROMIUM).is_file():
        pytest.skip("no Chromium at /usr/bin/chromium: make browser")
    report, page_path = page_files
    replication = pd.read_csv(page_path.parent / "replication.csv")
    errors: list[str] = []
    shots = _screenshot_dir(tmp_path)
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page(viewport={"width": WIDTH, "height": 900})
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(page_path.as_uri(), wait_until="load")
            page.evaluate("() => Promise.all([...document.images].map(i => { i.loading = "
                          "'eager'; return i.decode().catch(() => null); }))")
            # no table wider than the page, nor the page wider than the window
            widths = page.evaluate("""() => [...document.querySelectorAll('table')].map(t => ({
                id: t.id || t.closest('section')?.id, right: t.getBoundingClientRect().right,
                scroll: t.scrollWidth, client: t.clientWidth}))""")
            page_width = page.evaluate("() => document.documentElement.clientWidth")
            assert page.evaluate("() => document.documentElement.scrollWidth") <= page_width
            assert widths, "no table on the page"
            too_wide = [w for w in widths if w["right"] > page_width + 0.5
                        or w["scroll"] > w["client"] + 1]
            assert not too_wide, too_wide
            spilled = page.evaluate("() => [...document.querySelectorAll('td, th')].filter(c =>"
                                    " c.scrollWidth > c.clientWidth + 1).map(c => c.textContent)")
            assert not spilled, spilled  # no cell's content runs into its neighbour
            # every image loaded
            images = page.evaluate("() => [...document.images].map(i => [i.getAttribute('src'),"
                                   " i.complete && i.naturalWidth > 0])")
            assert images and all(ok for _, ok in images), [s for s, ok in images if not ok]
            # every link resolves: an anchor of the page or a file beside it
            links = page.evaluate("() => [...document.querySelectorAll('a[href]')].map(a => "
                                  "[a.getAttribute('href'), a.href])")
            ids = set(page.evaluate("() => [...document.querySelectorAll('[id]')].map(e => "
                                    "e.id)"))
            broken = []
            for raw, absolute in links:
                if raw.startswith("#"):
                    ok = raw[1:] in ids
                else:
                    url = urlparse(absolute)
                    ok = url.scheme == "file" and Path(unquote(url.path)).is_file()
                if not ok:
                    broken.append(raw)
            assert not broken, broken
            page.screenshot(path=str(shots / "report_top.png"))
            page.screenshot(path=str(shots / "report_full.png"), full_page=True)
            # the verdict filter: untick "agrees", the other verdicts' rows stay
            table_id = "t-results-replication-csv"
            page.locator(f'.filter input[data-table="{table_id}"][value="agrees"]').uncheck()
            visible = page.evaluate(f"""() => [...document.querySelectorAll(
                '#{table_id} tbody tr')].filter(r => !r.hidden).map(r => r.dataset.verdict)""")
            expected = replication.loc[replication["verdict"] != "agrees", "verdict"].tolist()
            assert sorted(visible) == sorted(expected)
            shown = page.locator(f"#{table_id}-count").inner_text()
            assert int(shown) == len(expected)
            page.locator(f"#{table_id}").scroll_into_view_if_needed()
            page.screenshot(path=str(shots / "report_replication_filtered.png"))
        finally:
            browser.close()
    assert not errors, errors
    sizes = {f.name: f.stat().st_size for f in sorted(shots.glob("*.png"))}
    print(f"screenshots in {shots}: {sizes}")
    assert all(s > 10_000 for s in sizes.values())
