"""The config: the shipped one is valid; a bad one stops the run before any job, naming the key,
and leaves results/ and logs/ exactly as they were.

Besides the hand-written cases, the cases are generated from the schemas
(workflow/schemas/*.yaml): for every key of every section a wrong type, each bound crossed,
NaN, a missing data file (keys marked ``x-data-file: true``) and the key left out, so a new
stage's keys are covered without editing this file.  All runs go through one Snakemake import
(conftest.run_snakemake_many), each in its own copy of the shared pipeline run.
"""

from __future__ import annotations

import copy
import math
import subprocess
import sys

import pytest
import yaml
from conftest import (
    REPO,
    clone_run,
    copy_workflow,
    proc_output,
    run_snakemake,
    run_snakemake_many,
    snapshot,
    write_config,
)

from viscoimpact.model import DEFAULT_RTOL

pytestmark = pytest.mark.slow  # runs snakemake, and uses the shared pipeline run

SCHEMAS = REPO / "workflow" / "schemas"
SHIPPED = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
PROFILE = REPO / "profiles" / "default"

# each override is merged into config/config.yaml, as `--configfile` does
BAD = {
    "negative tolerance": ({"fig2": {"validity_tolerance": -0.1}}, "fig2.validity_tolerance"),
    "zero tolerance": ({"fig2": {"rtol": 0.0}}, "fig2.rtol"),
    "empty grid": ({"fig2": {"n_beta": 0}}, "fig2.n_beta"),
    "one-point grid": ({"fig2": {"n_beta": 1}}, "fig2.n_beta"),
    "reversed range": ({"fig2": {"beta_min": 10.0, "beta_max": 1.0}}, "fig2.beta_min"),
    "equal ends": ({"fig2": {"beta_min": 1.0, "beta_max": 1.0}}, "fig2.beta_max"),
    "negative beta": ({"fig2": {"beta_min": -1.0}}, "fig2.beta_min"),
    "wrong type": ({"fig2": {"rtol": "tight"}}, "fig2.rtol"),
    "null value": ({"fig2": {"rtol": None}}, "fig2.rtol"),
    "list for a number": ({"fig2": {"beta_min": [1.0e-3]}}, "fig2.beta_min"),
    "float grid size": ({"fig2": {"n_beta": 9.5}}, "fig2.n_beta"),
    "integral float grid size": ({"fig2": {"n_beta": 9.0}}, "fig2.n_beta"),
    "bool grid size": ({"fig2": {"n_beta": True}}, "fig2.n_beta"),
    "number as YAML string": ({"fig2": {"beta_min": "1e-4"}}, "fig2.beta_min"),
    "tolerance of one": ({"fig2": {"validity_tolerance": 1.0}}, "fig2.validity_tolerance"),
    "NaN tolerance": ({"fig2": {"validity_tolerance": math.nan}}, "fig2.validity_tolerance"),
    "NaN rtol": ({"fig2": {"rtol": math.nan}}, "fig2.rtol"),
    "unknown key": ({"fig2": {"colour": "red"}}, "'colour' was unexpected"),
    "unknown section": ({"fig9": {}}, "'fig9' was unexpected"),
    "section not a mapping": ({"fig2": 3}, "fig2"),
    "null section": ({"fig2": None}, "fig2"),
    "reversed speed range": ({"fig3": {"u0_min": 10.0, "u0_max": 1.0}}, "fig3.u0_min"),
    # a oneOf (the name "fig4b" or a list of diameters) has no generated cases
    "diameters neither fig4b nor a list": ({"hereditary": {"diameters": "all"}},
                                            "hereditary.diameters"),
    "negative diameter": ({"hereditary": {"diameters": [-0.01]}}, "hereditary.diameters"),
    "reversed br_full t range": ({"br_full": {"t_min": 0.1, "t_max": 0.01}}, "br_full.t_min"),
    "float br_full speeds": ({"br_full": {"n_speeds": 4.0}}, "br_full.n_speeds"),
}


def _schema(name: str) -> dict:
    return yaml.safe_load((SCHEMAS / name).read_text())


def sections() -> dict[str, dict]:
    """Each top-level section's schema, with its $ref resolved."""
    top = _schema("config.schema.yaml")
    return {name: _schema(sub["$ref"]) if "$ref" in sub else sub
            for name, sub in top["properties"].items()}


def _below(m: float) -> float:
    return m / 2 if m > 0 else (m * 2 if m < 0 else -1.0)


def _above(m: float) -> float:
    return m * 2 if m > 0 else (m / 2 if m < 0 else 1.0)


def bad_values(schema: dict, shipped) -> list[tuple[str, object]]:
    """(label, value) pairs that ``schema`` must reject; ``shipped`` is the shipped value."""
    kind = schema.get("type")
    out = []
    if schema.get("x-data-file"):
        out.append(("missing data file", "data/no-such-file.csv"))
    if kind in ("number", "integer", "array", "boolean", "object"):
        out.append(("wrong type", "abc"))
    elif kind == "string":
        out.append(("wrong type", 1.0))
    if kind in ("number", "integer"):
        one = 1 if kind == "integer" else None
        if "minimum" in schema:
            m = schema["minimum"]
            out.append(("below minimum", m - one if one else _below(m)))
        if "exclusiveMinimum" in schema:
            out.append(("at exclusiveMinimum", schema["exclusiveMinimum"]))
        if "maximum" in schema:
            m = schema["maximum"]
            out.append(("above maximum", m + one if one else _above(m)))
        if "exclusiveMaximum" in schema:
            out.append(("at exclusiveMaximum", schema["exclusiveMaximum"]))
        out.append(("NaN", math.nan))
        if kind == "integer":
            out.append(("not integral", 2.5))
    if kind == "array" and isinstance(shipped, list) and shipped:
        if schema.get("minItems", 0) >= 1:
            out.append(("too few items", shipped[: schema["minItems"] - 1]))
        if "maxItems" in schema:
            out.append(("too many items", [shipped[0]] * (schema["maxItems"] + 1)))
        for label, item in bad_values(schema.get("items", {}), shipped[0]):
            out.append((f"item {label}", [item]))
    if "enum" in schema:
        out.append(("not a choice", "not-a-choice"))
    return out


def schema_cases() -> dict[str, tuple[dict, str]]:
    cases = {}
    for sec, schema in sections().items():
        for key, sub in schema.get("properties", {}).items():
            for label, value in bad_values(sub, SHIPPED.get(sec, {}).get(key)):
                cases[f"{sec}.{key} {label}"] = ({sec: {key: value}}, f"{sec}.{key}")
    return cases


def missing_cases() -> dict[str, tuple[str, ...]]:
    """A required section or key left out of config/config.yaml (an override cannot delete)."""
    top = _schema("config.schema.yaml")
    cases = {f"{sec} missing": (sec,) for sec in top.get("required", [])}
    for sec, schema in sections().items():
        cases.update({f"{sec}.{key} missing": (sec, key) for key in schema.get("required", [])})
    return cases


CASES = {**BAD, **schema_cases()}
MISSING = missing_cases()


#: a real run (not -n); the workflow profile (cores, rerun-incomplete) has no bearing on a
#: config that stops at parse time, and not looking it up halves the cost of each of the ~270
#: runs (0.34 s -> 0.18 s)
BAD_RUN_ARGS = ("--cores", "1", "--workflow-profile", "none")


@pytest.fixture(scope="module")
def bad_runs(pipeline, tmp_path_factory):
    """Every bad config run for real (not -n) in a copy of a finished run's directory."""
    root = tmp_path_factory.mktemp("badcfg")
    runs, names = [], []
    for i, (name, (override, _)) in enumerate(CASES.items()):
        work = clone_run(pipeline, root / f"w{i}")
        cfg = write_config(root / f"c{i}.yaml", override)
        runs.append({"snakefile": REPO / "Snakefile", "workdir": work, "configfile": cfg,
                     "args": BAD_RUN_ARGS})
        names.append(name)
    for i, (name, key) in enumerate(MISSING.items()):
        wf = copy_workflow(root / f"m{i}wf").parent
        cfg = copy.deepcopy(SHIPPED)
        parent = cfg
        for k in key[:-1]:
            parent = parent[k]
        del parent[key[-1]]
        write_config(wf / "config" / "config.yaml", cfg)
        runs.append({"snakefile": wf / "Snakefile", "workdir": clone_run(pipeline, root / f"m{i}"),
                     "args": BAD_RUN_ARGS})
        names.append(name)
    before = [snapshot(r["workdir"]) for r in runs]
    procs = run_snakemake_many(runs)
    return {name: (proc, b, snapshot(r["workdir"]))
            for name, proc, b, r in zip(names, procs, before, runs, strict=True)}


def _check_stopped(proc, before, after, named):
    out = proc_output(proc)
    assert proc.returncode != 0, out
    assert "invalid config" in proc.stderr, out
    assert named in proc.stderr, out
    assert "rule " not in proc.stdout + proc.stderr, "a job was scheduled:\n" + out
    # results/ and logs/ exactly as before: same files, same bytes, same time stamps
    assert after == before


def test_the_cases_cover_every_key():
    keys = {f"{sec}.{key}" for sec, schema in sections().items()
            for key in schema.get("properties", {})}
    covered = {named for _, named in CASES.values()}
    assert keys <= covered, keys - covered


@pytest.mark.parametrize("case", list(CASES))
def test_bad_config_stops_before_any_job(bad_runs, case):
    proc, before, after = bad_runs[case]
    assert before, "the run to protect has results"
    _check_stopped(proc, before, after, CASES[case][1])


@pytest.mark.parametrize("case", list(MISSING))
def test_missing_key_stops_before_any_job(bad_runs, case):
    proc, before, after = bad_runs[case]
    _check_stopped(proc, before, after, MISSING[case][-1])


def test_data_file_check(tmp_path):
    """The x-data-file machinery, on a copy of the workflow whose fig2 section gains one: a
    relative path is read from the working directory (docs/paths.md), so a file there passes;
    a missing one stops the run naming the key, the file and the working directory."""
    wf = copy_workflow(tmp_path / "wf").parent
    schema_file = wf / "workflow" / "schemas" / "fig2.schema.yaml"
    schema = yaml.safe_load(schema_file.read_text())
    schema["properties"]["table"] = {"type": "string", "x-data-file": True}
    schema_file.write_text(yaml.safe_dump(schema))
    (tmp_path / "w1" / "data").mkdir(parents=True)
    (tmp_path / "w1" / "data" / "table.csv").write_text("a\n1\n")
    good = write_config(tmp_path / "good.yaml", {"fig2": {"table": "data/table.csv"}})
    bad = write_config(tmp_path / "bad.yaml", {"fig2": {"table": "data/nope.csv"}})
    ok, missing = run_snakemake_many([
        {"snakefile": wf / "Snakefile", "workdir": tmp_path / "w1", "configfile": good,
         "args": ("-n",)},
        {"snakefile": wf / "Snakefile", "workdir": tmp_path / "w2", "configfile": bad,
         "args": ("--cores", "1")},
    ])
    assert ok.returncode == 0, proc_output(ok)
    assert missing.returncode != 0
    assert ("invalid config: fig2.table: data file 'data/nope.csv' not found: relative paths "
            f"are relative to the working directory {tmp_path / 'w2'}") in missing.stderr
    assert not (tmp_path / "w2" / "results").exists()


def test_shipped_config_is_valid_and_plans_the_pipeline(tmp_path):
    """`snakemake -n` as `make results` calls it (in the repository, no -s): the config is
    valid, every rule is planned, nothing is written, and the workflow profile is read."""
    work = tmp_path / "work"
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--directory", str(work)],
        cwd=REPO, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "rule fig2_compute:" in out and "rule fig2_plot:" in out
    assert "workflow specific profile profiles/default" in proc.stderr, proc.stderr
    for rule in ("fig3_compute", "fig3_plot", "fig4_compute", "fig4_plot", "replication"):
        assert f"rule {rule}:" in out, rule
    assert not (work / "results").exists()


def test_profile_recovers_interrupted_runs():
    """profiles/default: Snakemake's own reading of it is checked by
    tests/integration/test_interrupt.py
    (a bare rerun after SIGKILL needs rerun-incomplete); here its content."""
    prof = yaml.safe_load((PROFILE / "config.yaml").read_text())
    assert prof["rerun-incomplete"] is True
    assert set(prof) <= {"rerun-incomplete", "cores"}, "keep scientific settings out of it"


def test_shipped_rtol_is_the_solver_default():
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    assert cfg["fig2"]["rtol"] == DEFAULT_RTOL


def _bad_yaml(tmp_path):
    p = tmp_path / "materials.yaml"
    text = (REPO / "src" / "viscoimpact" / "data" / "materials.yaml").read_text(encoding="utf-8")
    p.write_text(text.replace("value: 1.39e+9", "value: 1.39e9"), encoding="utf-8")
    return p


@pytest.mark.parametrize(("override", "named"), [
    (lambda tmp: {"materials": {"data_file": str(_bad_yaml(tmp))}},
     lambda tmp: ["materials.data_file", str(tmp / "materials.yaml"),
                  "materials.PMMA.shear_modulus_static"]),
], ids=["malformed"])
def test_bad_data_file_stops_before_any_job(tmp_path, override, named):
    """A data file that exists but is malformed (a missing one is a generated case above)."""
    cfg = write_config(tmp_path / "bad.yaml", override(tmp_path))
    work = tmp_path / "work"
    proc = run_snakemake(REPO / "Snakefile", work, "--cores", "1", configfile=cfg)
    assert proc.returncode != 0
    for s in named(tmp_path):
        assert s in proc.stderr, (s, proc.stderr)
    assert not (work / "results").exists()
    assert not (work / "logs").exists()
