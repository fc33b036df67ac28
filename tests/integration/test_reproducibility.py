"""Reproducibility of the pipeline: identical bytes from two clean runs, the provenance each
result records, and reruns triggered by exactly what changed.

Everything is checked on the outputs the shared run (conftest.pipeline) actually produced,
found by globbing results/, and on the rules Snakemake reports, so a new stage is covered
without editing this file (a new output format needs a reader in conftest.assert_readable).
"""

from __future__ import annotations

import copy
import json
import re
import struct
from pathlib import Path

import pytest
import yaml
from conftest import (
    REPO,
    SMALL,
    assert_readable,
    copy_workflow,
    digests,
    proc_output,
    result_files,
    run_snakemake,
    run_snakemake_many,
    write_config,
)
from pkg_imports import closure, script_imports

from viscoimpact import __version__
from viscoimpact.io import read_netcdf

pytestmark = [pytest.mark.slow, pytest.mark.release]

PKG = REPO / "src" / "viscoimpact"
SCHEMAS = REPO / "workflow" / "schemas"
RULE_LINE = re.compile(r"^\s*(?:local)?rule (\w+):", re.MULTILINE)


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


#: the settings the shared run used: SMALL merged over the shipped config, as --configfile does
EFFECTIVE = _merge(yaml.safe_load((REPO / "config" / "config.yaml").read_text()), SMALL)


def _outputs(pipeline, suffix: str) -> list[Path]:
    files = [pipeline["work"] / p for p in pipeline["digests"] if p.endswith(suffix)]
    return files


def test_two_clean_runs_are_byte_identical(pipeline, tmp_path):
    # another copy of the workflow, another working directory: nothing may depend on paths
    snakefile = copy_workflow(tmp_path / "elsewhere" / "wf")
    work = tmp_path / "elsewhere" / "work"
    proc = run_snakemake(snakefile, work, "--cores", "2",
                         configfile=write_config(tmp_path / "small.yaml", SMALL))
    assert proc.returncode == 0, proc_output(proc)
    assert result_files(work) == sorted(pipeline["digests"])
    assert digests(work) == pipeline["digests"]
    for p in result_files(work):
        assert_readable(work / p)
        data = (work / p).read_bytes()
        for where in (work, snakefile.parent, pipeline["work"]):
            assert str(where).encode() not in data, f"{p} embeds the path {where}"


def test_every_output_is_readable(pipeline):
    assert pipeline["digests"], "the run produced no results"
    for p in pipeline["digests"]:
        assert not Path(p).name.startswith("."), f"temporary file left: {p}"
        assert_readable(pipeline["work"] / p)


def test_netcdf_records_version_and_config(pipeline):
    files = _outputs(pipeline, ".nc")
    assert files
    for path in files:
        attrs = read_netcdf(path).attrs
        assert attrs["package_version"] == __version__, path
        recorded = json.loads(attrs["config"])
        assert recorded, path
        for section, values in recorded.items():  # the section, or the keys the rule takes
            assert values and values == {k: EFFECTIVE[section][k] for k in values}, (path,
                                                                                    section)


def _png_chunks(data: bytes):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    i = 8
    while i < len(data):
        (n,) = struct.unpack(">I", data[i:i + 4])
        yield data[i + 4:i + 8], data[i + 8:i + 8 + n]
        i += 12 + n


DATE = re.compile(rb"(19|20)\d\d-?[01]\d-?[0-3]\d|D:\d{8}")


def test_figures_carry_no_time_stamp(pipeline):
    pngs, pdfs = _outputs(pipeline, ".png"), _outputs(pipeline, ".pdf")
    assert pngs and pdfs
    for path in pngs:
        for kind, body in _png_chunks(path.read_bytes()):
            assert kind != b"tIME", path
            if kind in (b"tEXt", b"zTXt", b"iTXt"):
                assert not DATE.search(body) and b"Software" not in body, (path, body[:80])
    for path in pdfs:
        data = path.read_bytes()
        for key in (b"/CreationDate", b"/ModDate", b"/Producer"):
            assert key not in data, (path, key)
        assert not DATE.search(data), path


@pytest.fixture(scope="module")
def reports(pipeline, tmp_path_factory):
    """Snakemake's view of the finished run, asked in one batch: the detailed summary, a plain
    dry run, and a dry run for each config value changed."""
    tmp = tmp_path_factory.mktemp("changes")
    base = {"snakefile": pipeline["snakefile"], "workdir": pipeline["work"],
            "configfile": pipeline["config"]}
    # the profile (cores, rerun-incomplete) does not change what a dry run plans; not
    # looking it up saves 0.16 s of each of the ~60 runs
    quick = ("--workflow-profile", "none")
    runs = [dict(base, args=("--detailed-summary", *quick)), dict(base, args=("-n", *quick))]
    changes = config_changes()
    for i, (section, key, value) in enumerate(changes):
        over = write_config(tmp / f"change{i}.yaml", _merge(SMALL, {section: {key: value}}))
        runs.append(dict(base, configfile=over, args=("-n", *quick)))
    procs = run_snakemake_many(runs)
    for p in procs:
        assert p.returncode == 0, proc_output(p)
    summary = [line.split("\t") for line in procs[0].stdout.splitlines() if "\t" in line]
    head, rows = summary[0], [dict(zip(summary[0], r, strict=True)) for r in summary[1:]]
    assert head[:3] == ["output_file", "date", "rule"], head
    return {"summary": rows, "dry_run": procs[1],
            "changes": {_change_id(c): p for c, p in zip(changes, procs[2:], strict=True)}}


def _nudged(value, schema):
    """A valid value next to ``value`` (None if the key's type has no such thing)."""
    kind = schema.get("type")
    if kind == "integer":
        up = value + 1
        return up if up <= schema.get("maximum", up) else value - 1
    if kind == "number":
        for v in (value * (1 + 1e-3), value * (1 - 1e-3)) if value else (schema.get(
                "minimum", 0) + 1e-3,):
            if (v <= schema.get("maximum", v) and v < schema.get("exclusiveMaximum", v + 1)
                    and v >= schema.get("minimum", v) and v > schema.get(
                        "exclusiveMinimum", v - 1)):
                return v
        return None
    if kind == "array" and value:
        inner = _nudged(value[-1], schema.get("items", {}))
        return None if inner is None else [*value[:-1], inner]
    return None


def _change_id(change) -> str:
    return f"{change[0]}.{change[1]}"


def config_changes() -> list[tuple[str, str, object]]:
    """(section, key, new value): every key of every section changed to a valid neighbour."""
    top = yaml.safe_load((SCHEMAS / "config.schema.yaml").read_text())
    out = []
    for section, ref in top["properties"].items():
        schema = yaml.safe_load((SCHEMAS / ref["$ref"]).read_text()) if "$ref" in ref else ref
        for key, sub in schema.get("properties", {}).items():
            if key in EFFECTIVE.get(section, {}):
                new = _nudged(EFFECTIVE[section][key], sub)
                if new is not None:
                    out.append((section, key, new))
    return out


def test_dry_run_after_complete_run_has_nothing_to_do(reports):
    out = reports["dry_run"].stdout + reports["dry_run"].stderr
    assert "Nothing to be done" in out and not RULE_LINE.search(out), out


JOB = re.compile(r"^\s*(?:local)?rule (\w+):\n(?:.*\n)*?\s*reason: (.*)$", re.MULTILINE)


def _rule_files() -> list[tuple[Path, str]]:
    """(path, text) of every rule file."""
    return [(smk, smk.read_text()) for smk in (REPO / "workflow" / "rules").glob("*.smk")]


def _rule_blocks(text: str) -> list[tuple[str, str]]:
    """(name, body) of every rule of a rule file's text."""
    blocks = re.split(r"^rule (\w+):", text, flags=re.MULTILINE)
    return list(zip(blocks[1::2], blocks[2::2], strict=True))


def _named_strings(text: str, pattern: str) -> dict[str, set[str]]:
    """Module-level constants of a rule file matched by ``pattern`` (groups: name, value) ->
    the quoted names in their value (``BR_KEYS = ("a", "b")``, ``X_SRC = pkg_deps("m")``)."""
    return {m.group(1): set(re.findall(r'"([\w.]+)"', m.group(2)))
            for m in re.finditer(pattern, text, re.S | re.M)}


def _rules_reading(section: str, key: str) -> set[str]:
    """Rules whose params take config[section] whole, its entry config[section][key] alone,
    or ``config_keys("section", X_KEYS)`` (common.smk) with ``key`` in the tuple X_KEYS, read
    from the rule files."""
    out = set()
    whole = re.compile(rf'config\["{section}"\](?!\[)|^\s+\w+=BENCH,$' if section == "bench"
                       else rf'config\["{section}"\](?!\[)', re.M)
    for smk, text in _rule_files():
        tuples = _named_strings(text, r"^(\w+_KEYS) = \((.*?)\)\n")
        for name, body in _rule_blocks(text):
            params = re.search(r"^    params:\n((?:        .*\n)+)", body, flags=re.MULTILINE)
            if not params:
                continue
            if whole.search(params.group(1)) or f'config["{section}"]["{key}"]' in params.group(1):
                out.add(name)
            for t in re.findall(rf'config_keys\("{section}", (\w+_KEYS)\)', params.group(1)):
                assert t in tuples, f"{smk.name}: rule {name} names {t}, not defined there"
                # a dotted key is nested (bench.speed.repeats); a listed key covers its subkeys
                if any(key == k or key.startswith(k + ".") or k.startswith(key + ".")
                       for k in tuples[t]):
                    out.add(name)
    return out


@pytest.mark.parametrize(("section", "key", "readers"), [
    ("bench", "speed.repeats", {"bench_work_precision"}),
    ("bench", "reference_dps", {"bench_reference"}),
    ("bench", "work_precision.n_s", {"bench_reference"}),
    ("bench", "work_precision.repeats", {"bench_work_precision"}),
    ("bench", "stability.settings", {"bench_stability_method", "bench_stability"}),
    ("bench", "stability.n_s", {"bench_reference"}),
    ("materials", "poisson_ratio_glassy", {"fig3_compute", "contact_laws_compute"}),
    ("materials", "density_steel", {"fig4_compute", "approx7_br_part", "adequacy7_compute",
                                    "br_full_compute", "spectrum_compute",
                                    "material_compute", "contact_laws_compute"}),
    ("materials", "poisson_ratio_rubber", {"fig4_compute", "approx7_br_part",
                                           "adequacy7_compute", "contact_laws_compute",
                                           "measurements_compute", "br_full_compute",
                                           "spectrum_compute"}),
    ("hereditary", "one_mode_g1", {"approx7_one_mode_part"}),
    ("hereditary", "tolerance", {"approx7_compute"}),
    ("br_full", "n_speeds", {"br_full_compute", "spectrum_compute"}),
    ("br_full", "tolerance", {"replication", "spectrum_compute"}),
])
def test_a_setting_is_in_the_params_of_its_readers_only(section, key, readers):
    """The params of the rules outside the test run (bench) and of those sharing a section:
    a changed setting reruns exactly the rules whose params hold it (Snakemake reruns a job
    whose params changed), read from the rule files as the rerun test above does."""
    assert _rules_reading(section, key) == readers


@pytest.mark.parametrize("change", config_changes(), ids=_change_id)
def test_config_change_reruns_only_its_stage(reports, change):
    """Snakemake 9 reruns a job whose params changed (rerun-triggers include params by
    default): a changed value S.k reruns every rule whose params take config[S] or its key k
    (config_keys), some for "Params have changed", and beyond them only jobs downstream of
    their outputs ("Input files updated by another job"); no other rule."""
    section, key = change[:2]
    proc = reports["changes"][_change_id(change)]
    out = proc.stdout + proc.stderr
    jobs = {name: reason for name, reason in JOB.findall(out) if name != "all"}
    in_run = {row["rule"] for row in reports["summary"]}
    expected = _rules_reading(section, key) & in_run  # bench, per-dataset rules: not in rule all
    by_params = {n for n, r in jobs.items() if "Params have changed" in r}
    # a rule that takes the value reruns: for its params, or, if an upstream job reruns too,
    # as that job's consumer (Snakemake then names only that reason)
    assert by_params <= expected, (by_params, out)
    assert expected <= set(jobs), (expected, out)
    if expected:
        assert by_params, out
    else:
        assert not jobs, out
    for name, reason in jobs.items():
        if name not in by_params:
            assert reason.startswith("Input files updated by another job"), (name, reason)
    if section == "fig2":  # every fig2 setting feeds the solve, and the plot reads its output
        # (Fig. 3c draws fig2.validity_tolerance, and only fig3_plot takes it: no re-solve,
        # and Fig. 4b's NR lines show Eq. (11) only where it holds: fig4_compute takes it)
        extra = ({"fig3_plot", "fig4_compute", "fig4_plot"} if key == "validity_tolerance"
                 else set())
        assert set(jobs) == {"fig2_compute", "fig2_plot", "replication"} | extra


def _dotted(path: str) -> str:
    """The dotted module of a package source path (``""`` for the package's __init__)."""
    rel = Path(path.split("/src/viscoimpact/", 1)[1]).with_suffix("").parts
    return ".".join(rel[:-1] if rel[-1] == "__init__" else rel)


def _rules() -> dict[str, tuple[Path | None, set[str] | None]]:
    """rule -> (its script, the modules its ``src`` input names), read from the rule files (so
    rules outside the default target, e.g. per-dataset or bench ones, are checked too); names
    held in a module-level constant (``X_SRC = ...``) are followed."""
    rules = {}
    for smk, text in _rule_files():
        consts = _named_strings(text, r"^(\w+_SRC) = (.*?)\n\n")
        for name, body in _rule_blocks(text):
            script = re.search(r'^\s+script:\s*\n?\s*"([^"]+)"', body, flags=re.MULTILINE)
            # a pkg_deps(...) call may span lines
            src = re.search(r"^\s+src=(pkg_deps\([^)]*\)[^\n]*|.*)$", body, flags=re.MULTILINE)
            named = None
            if src:
                named = set(re.findall(r'"([\w.]+)"', src.group(1)))
                for c in re.findall(r"\b(\w+_SRC)\b", src.group(1)):
                    named |= consts.get(c, set())
            rules[name] = ((smk.parent / script.group(1)).resolve() if script else None, named)
    return rules


def test_rules_declare_every_module_they_use(reports):
    """Each rule's declared src inputs (what makes an edit rerun it) cover every module of the
    package its script imports, directly or through other modules.  Snakemake's own view (the
    detailed summary) for the rules of the run; for the others, the closure of the modules the
    rule file names (pkg_deps in common.smk expands them the same way)."""
    rules = _rules()
    declared = {name: closure(src) if src else None for name, (_, src) in rules.items()}
    for row in reports["summary"]:
        seen = {_dotted(f) for f in row["input-file(s)"].split(",")
                if f.endswith(".py") and "/src/viscoimpact/" in f}
        if declared.get(row["rule"]) is not None:
            assert declared[row["rule"]] <= seen, row["rule"]
        declared[row["rule"]] = seen
    missing = {}
    for rule, (script, _) in rules.items():
        used = closure(script_imports(script)) if script else set()
        if used - (declared[rule] or set()):
            missing[rule] = sorted(used - (declared[rule] or set()))
    assert not missing, f"modules used but not declared as src inputs: {missing}"
