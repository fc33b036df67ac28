"""viscoimpact.pipeline: module closure against an ast reading, config subsets, checks, locks."""

from __future__ import annotations

import fcntl
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from pkg_imports import MODULES, closure

from viscoimpact import pipeline as pl

REPO = Path(__file__).resolve().parents[2]
PKG = pl.package_dir(REPO)


@pytest.mark.parametrize("mod", sorted(m for m in MODULES if m))
def test_pkg_deps_matches_an_ast_reading(mod):
    expected = sorted(str(pl.module_path(PKG, m)) for m in closure([mod]))
    assert pl.pkg_deps(PKG, mod) == expected


def test_pkg_deps_includes_the_inits_on_the_way():
    deps = {Path(p).relative_to(PKG).as_posix() for p in pl.pkg_deps(PKG, "plots.fig2")}
    assert {"__init__.py", "plots/__init__.py", "plots/fig2.py", "plots/common.py",
            "io.py"} <= deps
    assert "model.py" not in deps  # plotting does not pay for the solver


def test_pkg_deps_unknown_module():
    with pytest.raises(pl.ConfigError, match="no module 'nope'"):
        pl.pkg_deps(PKG, "nope")


def test_config_subset_nested_keys():
    cfg = {"bench": {"seed": 1, "speed": {"repeats": 3, "batch_n": 9},
                     "work_precision": {"n_s": 4, "s_min": 1.0}}}
    got = pl.config_subset(cfg, "bench", ["seed", "work_precision.n_s"])
    assert got == {"seed": 1, "work_precision": {"n_s": 4}}
    with pytest.raises(pl.ConfigError, match=r"bench has no key\(s\) \['speed.nope'\]"):
        pl.config_subset(cfg, "bench", ["speed.nope"])


def _config():
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())


def test_shipped_config_passes_the_checks():
    pl.check_config(_config(), REPO)


@pytest.mark.parametrize(("edit", "named"), [
    (lambda c: c["fig2"].update(beta_min=10.0, beta_max=1.0), "fig2.beta_min"),
    (lambda c: c["fig2"].update(n_beta=9.0), "fig2.n_beta"),
    (lambda c: c["fig3"].update(n_u0=9.5), "fig3.n_u0"),
    (lambda c: c["models"].update(s_min=float("nan")), "models.s_min"),
    (lambda c: c["hereditary"].update(per_decade=3.0), "hereditary.per_decade"),
    (lambda c: c["materials"].update(data_file="nope.yaml"), "materials.data_file"),
    (lambda c: c["bench"]["speed"].update(s_min=1e9), "bench.speed.s_min"),
    (lambda c: c["bench"]["work_precision"]["settings"].update(rk45=[1e-9, 1e-3]),
     "bench.work_precision.settings.rk45"),
    (lambda c: c["bench"].update(seed=1.0), "bench.seed"),
])
def test_bad_settings_are_named(edit, named):
    cfg = _config()
    edit(cfg)
    with pytest.raises(pl.ConfigError, match="invalid config: " + named.replace(".", r"\.")):
        pl.check_config(cfg, REPO)


def test_data_paths_resolve_against_the_workflow_directory(tmp_path):
    cfg = {"materials": {"data_file": "data/materials.yaml", "abs": str(tmp_path / "x")}}
    assert pl.data_path(cfg, REPO, "materials", "data_file") == str(
        REPO.resolve() / "data" / "materials.yaml")
    assert pl.data_path(cfg, REPO, "materials", "abs") == str(tmp_path / "x")


def test_data_file_keys_follow_the_schema_refs():
    keys = set(pl.data_file_keys(pl.schema_dir(REPO)))
    assert {("materials", "data_file"), ("materials", "ed_table"),
            ("replication", "paper_numbers")} <= keys


def test_measurement_defaults_come_from_the_schema():
    d = pl.measurement_defaults(REPO)
    assert {"bootstrap_resamples", "seed", "grid_points"} <= set(d)


def test_stale_lock_is_cleared_only_without_a_live_run(tmp_path):
    locks = tmp_path / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.input.lock").write_text("x")
    # another process holds the run lock: nothing is touched
    holder = subprocess.Popen(
        [sys.executable, "-c", "import fcntl,sys,time; f=open(sys.argv[1],'a'); "
         "fcntl.flock(f, fcntl.LOCK_EX); print('held', flush=True); time.sleep(30)",
         str(tmp_path / pl.RUN_FLOCK)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        code = ("import sys; from viscoimpact import pipeline as pl; "
                "print(pl.clear_stale_locks(sys.argv[1]))")
        out = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True,
                             text=True, check=True).stdout.strip()
        assert out == "False" and (locks / "0.input.lock").exists()
    finally:
        holder.kill()
        holder.wait()
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True,
                         text=True, check=True).stdout.strip()
    assert out == "True" and not locks.exists()
    assert fcntl  # the lock is an OS flock, dropped by the kernel when its holder dies
