"""The readable report page from a made-up Snakemake report (the real one, in Chromium:
tests/integration/test_report_page.py): each figure once with its PDF as a link, each CSV as a
full table whose rows are the CSV's (read back with the standard library's HTML parser), the
verdict filter, and the Benchmarks line."""

from __future__ import annotations

import base64
import json
from html.parser import HTMLParser

import pandas as pd

from viscoimpact.reportpage import NO_BENCH, build_page


class _Rows(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self.boxes: list[str] = []
        self._table = self._row = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self._table = self.tables.setdefault(a.get("id", ""), [])
        elif tag == "tr" and self._table is not None:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._row.append("")
        elif tag == "input" and a.get("type") == "checkbox":
            self.boxes.append(a["value"])

    def handle_endtag(self, tag):
        if tag == "tr" and self._row is not None:
            self._table.append(self._row)
            self._row = None
        elif tag == "table":
            self._table = None

    def handle_data(self, data):
        if self._row:
            self._row[-1] += data


def _report(tmp_path, results: dict) -> object:
    cats = {"Fig. 2": {"Other": [k for k in results if "fig2" in k]},
            "Replication": {"Other": [k for k in results if "replication" in k]}}
    page = "".join(f'<script id="{n}">\nvar {n} = {json.dumps(v)};\n</script>' for n, v in
                   (("results", results), ("categories", cats), ("workflow_desc", "front")))
    path = tmp_path / "results/report.html"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"<html>{page}</html>")
    return path


def _entry(mime, data=b"", caption="<p>caption</p>"):
    return {"mime_type": mime, "caption": caption, "size": "1 KB",
            "data_uri": f"data:{mime};base64," + base64.b64encode(data).decode()}


def test_page_shows_each_result_once_and_tables_in_full(tmp_path):
    df = pd.DataFrame({"id": ["a", "b", "c"], "paper_value": [0.7, 3.46, 1e-4],
                       "verdict": ["agrees", "differs", "agrees"],
                       "note": ["x" * 300, "y", "z"]})
    (tmp_path / "results/fig2").mkdir(parents=True)
    (tmp_path / "results/fig2/k.pdf").write_bytes(b"%PDF")
    report = _report(tmp_path, {
        "results/fig2/k.png": _entry("image/png"),
        "results/fig2/k.pdf": _entry("application/pdf"),
        "results/replication.csv": _entry("text/csv", df.to_csv(index=False).encode(),
                                          "<p>rules</p><table><tr><td>old</td></tr></table>"),
    })
    page = build_page(report, tmp_path / "results/index.html").read_text()
    assert page.count('<img src="fig2/k.png"') == 1
    assert page.count('href="fig2/k.pdf">PDF</a>') == 1 and "<img src=\"fig2/k.pdf\"" not in page
    assert NO_BENCH in page and 'href="report.html"' in page
    parsed = _Rows()
    parsed.feed(page)
    rows = parsed.tables["t-results-replication-csv"]
    assert rows[0] == list(df.columns)
    assert [r[0] for r in rows[1:]] == list(df["id"]) and rows[1][3] == "x" * 300
    assert [float(r[1]) for r in rows[1:]] == list(df["paper_value"])
    assert sorted(parsed.boxes) == ["agrees", "differs"]
    assert "<td>old</td>" not in page  # the caption's 4-digit copy of the table is dropped
