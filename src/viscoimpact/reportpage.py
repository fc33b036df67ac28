"""The readable report: one HTML page (results/index.html) built from Snakemake's report.

Why a page of our own beside ``snakemake --report``: Snakemake's report shows a caption, and so
every table, in a narrow sidebar (the replication table is 1170 px wide there, in a 765 px
panel), offers a CSV only as a download, and lists each figure's PNG and PDF as two results.
Its layout cannot be changed from a workflow.  It stays the record of the run (rules, code,
run times, configuration, each result with its caption); this page, linked from its front page,
is for reading: every table full width and in full (the replication table filterable by
verdict), every figure once with its PDF as a link, a Benchmarks section, all on one page that
needs no network.

The page takes everything from the report (captions as Snakemake rendered them, results and
categories) and from the results files beside it, so it says nothing the report does not.
``python -m viscoimpact.reportpage results/report.html results/index.html`` (``make report``).
"""

from __future__ import annotations

import base64
import html
import io
import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from .io import write_text
from .replication.captions import number

#: the category of the benchmark's results (workflow/rules/bench.smk)
BENCH_PREFIX = "results/bench/"
#: what the Benchmarks section says when `make bench` has not run
NO_BENCH = ("No benchmark in this run. <code>make bench</code> (about 16 minutes here; the "
            "whole machine for the timing job) measures speed against accuracy; then "
            "<code>make report</code> shows its charts here.")
VERDICT_COLUMN = "verdict"

_CSS = """
*{box-sizing:border-box}
body{font:15px/1.45 system-ui,sans-serif;margin:0;color:#1d1d1d;background:#fff}
header,main{padding:0 24px}
header{border-bottom:1px solid #ddd;padding-bottom:8px}
nav ul{columns:3 16em;padding-left:1.2em}
h2{border-bottom:2px solid #446;padding-bottom:2px;margin-top:2.2em}
section.item{margin:1.2em 0 2em}
img{max-width:100%;height:auto;border:1px solid #eee}
table{border-collapse:collapse;width:100%;max-width:100%;table-layout:auto;margin:.6em 0}
th,td{border:1px solid #ccc;padding:3px 6px;vertical-align:top;text-align:left;
overflow-wrap:anywhere;word-break:break-word}
th{background:#f0f0f4;position:sticky;top:0}
tr.agrees td.verdict{background:#e3f4e3}tr.differs td.verdict{background:#fbe3e3}
tr.corrected td.verdict{background:#fff3d6}
.caption{max-width:100%;overflow-wrap:anywhere}
.filter{margin:.4em 0}.filter label{margin-right:1.2em}
.files a{margin-right:1em}
td.num,td.verdict,td.short{white-space:nowrap;overflow-wrap:normal;word-break:normal}
td.num{text-align:right;font-variant-numeric:tabular-nums}
"""

_FILTER_JS = """
document.querySelectorAll('.filter input').forEach(function (box) {
  box.addEventListener('change', function () {
    var table = document.getElementById(box.dataset.table);
    var shown = {};
    document.querySelectorAll('.filter input[data-table="' + box.dataset.table + '"]')
      .forEach(function (b) { shown[b.value] = b.checked; });
    var n = 0;
    table.querySelectorAll('tbody tr').forEach(function (row) {
      var on = shown[row.dataset.verdict] !== false;
      row.hidden = !on;
      if (on) { n += 1; }
    });
    document.getElementById(box.dataset.table + '-count').textContent = n;
  });
});
"""


def _script_json(page: str, name: str):
    m = re.search(rf'<script id="[^"]*">\s*var {name} = (.*?);\s*</script>', page, re.S)
    if not m:
        raise ValueError(f"not a Snakemake report: no `var {name}` in it")
    return json.loads(m.group(1))


def read_report(path: str | Path) -> tuple[dict, dict, str]:
    """(results, categories, front page HTML) of a ``snakemake --report`` HTML file."""
    page = Path(path).read_text(encoding="utf-8")
    return (_script_json(page, "results"), _script_json(page, "categories"),
            _script_json(page, "workflow_desc"))


def _without_tables(caption: str) -> str:
    """A caption without its tables (the page draws the CSV itself, in full)."""
    return re.sub(r"<table\b.*?</table>", "", caption, flags=re.S)


def _anchor(path: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", path).strip("-")


def _cell(x) -> tuple[str, bool]:
    """A CSV cell as shown (numbers to 4 significant digits, as the report's tables) and
    whether it is a number."""
    if isinstance(x, bool):
        return ("yes" if x else "no"), False
    if isinstance(x, int | float) and not isinstance(x, bool):
        return ("" if pd.isna(x) else number(float(x), 4)), True
    return ("" if pd.isna(x) else str(x)), False


def _width(header: str, cells: list[str]) -> float:
    """Relative width of a column: its longest cell if all are short (numbers, a verdict: never
    broken), else its median cell but at least 20 characters or its longest (text wraps), at
    most 80; +2 for padding."""
    lengths = [len(t) for t in cells] or [0]
    longest = max(lengths)
    body = longest if longest <= 16 else max(float(np.median(lengths)), min(longest, 20))
    return min(max(body, 0.6 * len(header), 3.0), 80.0) + 2.0


def csv_table(df: pd.DataFrame, table_id: str) -> str:
    """``df`` as a full-width HTML table; with a verdict column, rows carry their verdict
    (``data-verdict``, class) and check boxes above filter them."""
    parts = []
    has_verdict = VERDICT_COLUMN in df.columns
    counts = df[VERDICT_COLUMN].value_counts() if has_verdict else None
    if counts is not None and len(counts) > 1:
        boxes = "".join(
            f'<label><input type="checkbox" checked value="{html.escape(v)}" '
            f'data-table="{table_id}"> {html.escape(v)} ({counts[v]})</label>'
            for v in counts.index)
        parts.append(f'<div class="filter">Show verdicts: {boxes} — '
                     f'<span id="{table_id}-count">{len(df)}</span> rows shown</div>')
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    raw = [list(col) for _, col in df.items()]
    cells = [[_cell(x.item() if hasattr(x, "item") else x) for x in col] for col in raw]
    # column widths in proportion to what they hold (a long note wide, a verdict narrow)
    weights = [_width(str(c), [t for t, _ in col]) for c, col in zip(df.columns, cells,
                                                                      strict=True)]
    cols = "".join(f'<col style="width:{100 * w / sum(weights):.1f}%">' for w in weights)
    short = [max([len(t) for t, _ in col] or [0]) <= 16 for col in cells]  # units, codes
    rows = []
    for i in range(len(df)):
        tds = []
        for c, col, is_short in zip(df.columns, cells, short, strict=True):
            text, numeric = col[i]
            cls = "verdict" if c == VERDICT_COLUMN else (
                "num" if numeric else ("short" if is_short else ""))
            tds.append(f'<td class="{cls}">{html.escape(text)}</td>' if cls
                       else f"<td>{html.escape(text)}</td>")
        attrs = ""
        if has_verdict:
            v = html.escape(str(raw[list(df.columns).index(VERDICT_COLUMN)][i]))
            attrs = f' class="{v}" data-verdict="{v}"'
        rows.append(f"<tr{attrs}>{''.join(tds)}</tr>")
    parts.append(f'<table id="{table_id}"><colgroup>{cols}</colgroup><thead><tr>{head}</tr></thead>'
                 f"<tbody>{''.join(rows)}</tbody></table>")
    return "\n".join(parts)


def _csv_frame(entry: dict, path: Path) -> pd.DataFrame:
    if path.is_file():
        return pd.read_csv(path)
    raw = base64.b64decode(entry["data_uri"].split("base64,", 1)[1])
    return pd.read_csv(io.BytesIO(raw))


class _Results:
    """The report's results as the page shows them: in the report's order, each figure's PDF
    as a link beside its PNG, grouped into tables, figures, benchmarks and other files."""

    def __init__(self, results: dict, categories: dict, work: Path):
        self.results, self.work = results, work
        order = [key for cat in categories.values() for files in cat.values() for key in files]
        order += [k for k in results if k not in order]
        self.cat_of = {key: (cat, sub) for cat, subs in categories.items()
                       for sub, files in subs.items() for key in files}
        self.pdf_of = {}
        for key in results:
            if key.endswith(".png"):
                pdf = key.removesuffix(".png") + ".pdf"
                if pdf in results or (work / pdf).is_file():
                    self.pdf_of[key] = pdf
        shown_as_link = set(self.pdf_of.values())
        self.groups: dict[str, list[str]] = {"table": [], "figure": [], "bench": [], "file": []}
        for key in order:
            if key not in shown_as_link:
                group = "bench" if key.startswith(BENCH_PREFIX) else self.kind(key)
                self.groups[group].append(key)

    def kind(self, key: str) -> str:
        mime = self.results[key]["mime_type"]
        return "table" if mime == "text/csv" else ("figure" if mime.startswith("image/")
                                                   else "file")

    def title(self, key: str) -> str:
        cat, sub = self.cat_of.get(key, ("", ""))
        label = " / ".join(x for x in (cat, sub) if x and x != "Other")
        return f"{html.escape(label)}: {html.escape(Path(key).name)}" if label \
            else html.escape(Path(key).name)

    def render(self, key: str) -> str:
        """One result: a table in full, a figure with its PDF linked, or a file's link."""
        entry, k = self.results[key], self.kind(key)
        caption = entry["caption"] if k == "figure" else _without_tables(entry["caption"])
        if k == "table":
            df = _csv_frame(entry, self.work / key)
            inner = (f'<div class="caption">{caption}</div><p class="files">{_link(key)} '
                     f"(every digit; {len(df)} rows)</p>{csv_table(df, 't-' + _anchor(key))}")
        elif k == "figure":
            links = ([_link(self.pdf_of[key], "PDF")] if key in self.pdf_of else []) \
                + [_link(key, "PNG")]
            inner = (f'<img src="{html.escape(_rel(key))}" alt="{html.escape(key)}">'
                     f'<p class="files">{" ".join(links)}</p><div class="caption">{caption}'
                     "</div>")
        else:
            inner = (f'<p class="files">{_link(key)} ({html.escape(entry["size"])})</p>'
                     f'<div class="caption">{caption}</div>')
        return (f'<section class="item" id="{_anchor(key)}"><h3>{self.title(key)}</h3>{inner}'
                "</section>")

    def toc(self, group: str) -> str:
        return "".join(f'<li><a href="#{_anchor(k)}">{self.title(k)}</a></li>'
                       for k in self.groups[group])


def _rel(key: str) -> str:
    """A result's link from the page in results/ (the report's keys are relative to the
    run's folder)."""
    return Path(key).relative_to("results").as_posix() if key.startswith("results/") \
        else Path("..", key).as_posix()


def _link(key: str, text: str | None = None) -> str:
    return f'<a href="{html.escape(_rel(key))}">{html.escape(text or key)}</a>'


def build_page(report_html: str | Path, dest: str | Path) -> Path:
    """Write the readable page at ``dest`` from the Snakemake report ``report_html`` (both
    in results/; the links are relative to ``dest``'s folder, the report's keys to its
    parent's)."""
    report_html, dest = Path(report_html), Path(dest)
    results, categories, _front = read_report(report_html)
    # the report's keys (results/...) are relative to the run's folder
    res = _Results(results, categories, dest.parent.resolve().parent)
    groups = res.groups
    blocks = [
        ("tables", "Tables", "".join(map(res.render, groups["table"]))),
        ("figures", "Figures", "".join(map(res.render, groups["figure"]))),
        ("benchmarks", "Benchmarks",
         "".join(map(res.render, groups["bench"])) or f'<p id="no-bench">{NO_BENCH}</p>'),
    ]
    if groups["file"]:
        blocks.append(("files", "Other results", "".join(map(res.render, groups["file"]))))
    nav = "".join(f'<li><a href="#{bid}">{name}</a></li>' for bid, name, _ in blocks)
    body = "".join(f'<h2 id="{bid}">{name}</h2>{content}' for bid, name, content in blocks)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>viscoimpact: replication of "Collision of polymer particle with rigid barrier"</title>
<style>{_CSS}</style></head>
<body><header>
<h1>Collision of polymer particle with rigid barrier (1986): the replication</h1>
<p>The results of this run of the viscoimpact workflow: every table in full, every figure with
its caption and PDF, the benchmarks. The record of the run (rules, code, run times,
configuration) is Snakemake's report, <a href="{html.escape(report_html.name)}">{
html.escape(report_html.name)}</a>.</p>
<nav><ul>{nav}</ul><ul>{res.toc("table")}</ul><ul>{res.toc("figure")}</ul></nav>
</header><main>{body}</main>
<script>{_FILTER_JS}</script></body></html>
"""
    return write_text(page, dest)


if __name__ == "__main__":  # pragma: no cover - python -m viscoimpact.reportpage REPORT DEST
    if len(sys.argv) != 3:
        sys.exit("usage: python -m viscoimpact.reportpage results/report.html "
                 "results/index.html")
    print(build_page(sys.argv[1], sys.argv[2]))
