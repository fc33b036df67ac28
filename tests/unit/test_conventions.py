"""The community conventions the workflow and its files keep: `snakemake --lint` clean, conda
environments pinned to requirements.lock, CF-1.x NetCDF with units UDUNITS-2 itself parses
(cf-units, the UDUNITS-2 library), config/README.md documenting every key.

Independent references: Snakemake's own linter, pip's metadata of the installed packages, the
UDUNITS-2 parser, netCDF4's reading of the file as written, the config schema."""

from __future__ import annotations

import importlib.metadata as md
import json
import re
import subprocess
import sys
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr
import yaml
from cf_check import check_cf_file, scale_is_a_power_of_ten
from packaging.requirements import Requirement

from viscoimpact.cf import CONVENTIONS, needs_si_number
from viscoimpact.configdoc import config_readme
from viscoimpact.io import write_netcdf

REPO = Path(__file__).resolve().parents[2]
ENVS = REPO / "workflow/envs"


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _lock() -> dict[str, str]:
    out = {}
    for line in (REPO / "requirements.lock").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, version = line.split("==")
            out[_norm(name)] = version
    return out


def _env_pins(path: Path) -> dict[str, str]:
    env = yaml.safe_load(path.read_text())
    pip = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    return {_norm(Requirement(p).name): str(Requirement(p).specifier).removeprefix("==")
            for p in pip}


def _runtime_closure() -> set[str]:
    """The package's dependencies (pyproject, as installed) and theirs, by pip's metadata."""
    todo = [Requirement(r).name for r in md.requires("viscoimpact")
            if "extra" not in (Requirement(r).marker and str(Requirement(r).marker) or "")]
    seen: set[str] = set()
    while todo:
        name = _norm(todo.pop())
        if name in seen:
            continue
        seen.add(name)
        for r in md.distribution(name).requires or []:
            req = Requirement(r)
            if req.marker is None or req.marker.evaluate({"extra": ""}):
                todo.append(req.name)
    return seen


def _rule_files() -> list[Path]:
    return sorted((REPO / "workflow/rules").glob("*.smk"))


def test_every_rule_runs_in_a_pinned_environment():
    lock = _lock()
    closure = _runtime_closure()
    used = set()
    for smk in _rule_files():
        text = smk.read_text()
        n_jobs = len(re.findall(r"^    (?:script|shell|run):", text, flags=re.M))
        envs = [f"{m}.yaml" for m in re.findall(r'^    conda:\n        pinned_env\("([\w-]+)"\)',
                                                 text, flags=re.M)]
        assert len(envs) == n_jobs, f"{smk.name}: {n_jobs} rules with jobs, {len(envs)} conda:"
        used |= set(envs)
    assert used == {p.name for p in ENVS.glob("*.yaml")}
    for name in used:
        pins = _env_pins(ENVS / name)
        missing = closure - set(pins)
        assert not missing, f"{name} lacks the package's dependencies {sorted(missing)}"
        extra = {k: v for k, v in pins.items() if k not in lock}
        assert set(extra) <= {"heyoka", "numbalsoda"}, (name, extra)  # the [bench] extra
        wrong = {k: (v, lock[k]) for k, v in pins.items() if k in lock and v != lock[k]}
        assert not wrong, f"{name}: pins differ from requirements.lock: {wrong}"
    bench = _env_pins(ENVS / "bench.yaml")
    pyproject = (REPO / "pyproject.toml").read_text()
    for peer in ("heyoka", "numbalsoda"):
        assert f'"{peer}=={bench[peer]}"' in pyproject, peer


def test_no_rule_file_mixes_rules_and_functions():
    for smk in _rule_files():
        text = smk.read_text()
        has_rule = re.search(r"^(rule|checkpoint) \w+", text, flags=re.M)
        has_def = re.search(r"^def \w+", text, flags=re.M)
        assert not (has_rule and has_def), smk.name


@pytest.mark.slow  # Snakemake parses the whole workflow (~8 s)
def test_snakemake_lint_is_clean(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), "--directory",
         str(tmp_path), "--lint"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    assert "Congratulations, your workflow is in a good condition" in proc.stdout + proc.stderr


# --- CF-1.x NetCDF --------------------------------------------------------------------------

def _bad_units_dataset() -> xr.Dataset:
    x = np.array([0.1, 0.2, 0.4])
    return xr.Dataset(
        {"t_i": ("X", [1e-3, 2e-3, 3e-3], {"long_name": "impact duration", "units": "s"}),
         "params": ("param", [1e-3, 0.36, 2e5], {"long_name": "T, q, C", "units": "s, 1, Pa"}),
         "c": ((), 0.08, {"long_name": "coefficient", "units": "J kg-1 (m/s)^-2.2"}),
         "route": ((), "Eq. (13)", {"long_name": "route", "units": ""}),
         "U0": ("X", [1.0, 2.0, 3.0], {"long_name": "speed", "units": "m s-1"})},
        coords={"X": ("X", x, {"long_name": "(M^2/(R U0))^(1/5)",
                               "units": "kg^(2/5) s^(1/5) m^(-2/5)"}),
                "param": ("param", ["T", "q", "C"], {"units": ""})},
        attrs={"title": "made-up"})


@pytest.mark.parametrize("units, expected", [
    ("kg^(2/5) s^(1/5) m^(-2/5)", True), ("J kg-1 (m/s)^-2.2", True),
    ("J kg-1 (m/s)^-n", True), ("s, 1, Pa", True), ("kg2/5", True), ("kg^0.4", True),
    ("m s-1", False), ("Pa s", False), ("kg m-3", False), ("1", False), ("m/s", False),
    ("N/m", False), ("mm", False), ("J kg-1", False),
])
def test_units_udunits_cannot_write_are_recognised(units, expected):
    assert needs_si_number(units) is expected
    if not expected:  # and what is kept, UDUNITS-2 reads as written
        cf_units = pytest.importorskip("cf_units")
        assert scale_is_a_power_of_ten(cf_units.Unit(units).definition), units


def test_written_file_follows_cf(tmp_path):
    ds = _bad_units_dataset()
    before = {k: dict(v.attrs) for k, v in ds.variables.items()}
    path = write_netcdf(ds, tmp_path / "a.nc")
    assert {k: dict(v.attrs) for k, v in ds.variables.items()} == before  # ds untouched
    assert check_cf_file(path) == []
    with netCDF4.Dataset(path) as nc:
        assert nc.Conventions == CONVENTIONS
        assert nc["X"].units == "1" and nc["X"].units_si == "kg^(2/5) s^(1/5) m^(-2/5)"
        assert "divided by its SI unit" in nc["X"].comment
        assert nc["params"].units == "1" and nc["params"].units_si == "s, 1, Pa"
        assert "units" not in nc["route"].ncattrs()
        assert nc["U0"].units == "m s-1" and nc["t_i"].units == "s"
        assert "_FillValue" in nc["U0"].ncattrs()  # data variables keep their fill value
    # the check can fail: xarray's own writer leaves the faults in
    ds.to_netcdf(tmp_path / "raw.nc", engine="netcdf4")
    problems = " ".join(check_cf_file(tmp_path / "raw.nc"))
    for fault in ("no Conventions", "X: coordinate with _FillValue", "'s, 1, Pa' not parsable"):
        assert fault in problems


def test_cf_writing_is_idempotent_and_reproducible(tmp_path):
    a = write_netcdf(_bad_units_dataset(), tmp_path / "a.nc")
    b = write_netcdf(xr.open_dataset(a, engine="netcdf4").load(), tmp_path / "b.nc")
    with netCDF4.Dataset(a) as na, netCDF4.Dataset(b) as nb:
        for name in na.variables:
            assert repr({k: na[name].getncattr(k) for k in na[name].ncattrs()}) == \
                repr({k: nb[name].getncattr(k) for k in nb[name].ncattrs()}), name


# --- config/README.md -------------------------------------------------------------------------

def _schema_keys(schema: dict, prefix: str = "") -> list[str]:
    keys = []
    for name, sub in (schema.get("properties") or {}).items():
        key = f"{prefix}{name}"
        keys.append(key)
        if isinstance(sub, dict) and sub.get("type") == "object" and "properties" in sub:
            keys.extend(_schema_keys(sub, key + "."))
    return keys


def test_config_readme_documents_every_key():
    """Every key of config/config.yaml, at any depth, is a row of config/README.md with its
    default and a meaning; the file is what the generator makes of schema and defaults."""
    readme = (REPO / "config/README.md").read_text(encoding="utf-8")
    config = yaml.safe_load((REPO / "config/config.yaml").read_text())

    def walk(d, prefix=""):
        for k, v in d.items():
            yield f"{prefix}{k}", v
            if isinstance(v, dict):
                yield from walk(v, f"{prefix}{k}.")

    rows = {m.group(1): (m.group(2), m.group(3)) for m in
            re.finditer(r"^\| `([\w.\[\]]+)` \| (.*?) \| (.*) \|$", readme, flags=re.M)}
    for key, value in walk(config):
        if isinstance(value, dict):  # a section or a group: its keys are the rows
            assert "." in key or f"## `{key}`" in readme, key
            continue
        assert key in rows or f"## `{key}`" in readme, f"config/README.md lacks {key}"
        if key in rows:
            default, meaning = rows[key]
            assert meaning.strip() and json.loads(default.strip("`")) == value, key
    assert readme == config_readme(REPO / "workflow/schemas/config.schema.yaml",
                                   REPO / "config/config.yaml"), \
        "config/README.md is stale: python -m viscoimpact.configdoc > config/README.md"


# --- the top-level data/ ----------------------------------------------------------------------

def test_inputs_live_in_top_level_data_and_the_package_reaches_them():
    """data/ holds the files (git stores them there); src/viscoimpact/data is a link to it, so
    importlib.resources and viscoimpact:NAME find the same bytes (the wheel: test_wheel)."""
    from viscoimpact.materials import shipped_data
    from viscoimpact.pipeline import data_file

    data = REPO / "data"
    assert data.is_dir() and not data.is_symlink()
    link = REPO / "src/viscoimpact/data"
    assert link.is_symlink() and link.resolve() == data.resolve()
    names = sorted(p.relative_to(data).as_posix() for p in data.rglob("*") if p.is_file())
    assert {"materials.yaml", "paper_numbers.yaml", "okuda_choi_1979_Ed.csv",
            "examples/br_synthetic.csv"} <= set(names)
    for name in names:
        assert shipped_data(name).read_bytes() == (data / name).read_bytes(), name
        resolved = Path(data_file(REPO, f"viscoimpact:{name}"))
        assert resolved.read_bytes() == (data / name).read_bytes(), name
