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
    (lambda c: c["bench"]["work_precision"]["settings"].pop("heyoka"),
     "bench.work_precision.peers"),
    (lambda c: c["bench"]["work_precision"]["settings"].update(numbalsoda_lsoda=[1e-6, 1e-15]),
     "bench.work_precision.settings.numbalsoda_lsoda"),
])
def test_bad_settings_are_named(edit, named):
    cfg = _config()
    edit(cfg)
    with pytest.raises(pl.ConfigError, match="invalid config: " + named.replace(".", r"\.")):
        pl.check_config(cfg, REPO)


# --- the one rule for paths (docs/paths.md) -------------------------------------------------

def test_shipped_prefix_names_the_package_data(tmp_path, monkeypatch):
    """viscoimpact:NAME is the file shipped beside the Snakefile's package sources, whatever the
    working directory; the same file importlib.resources finds for the imported package."""
    from importlib import resources

    monkeypatch.chdir(tmp_path)
    cfg = {"materials": {"data_file": "viscoimpact:materials.yaml"}}
    got = Path(pl.data_path(cfg, REPO, "materials", "data_file"))
    assert got == REPO.resolve() / "src" / "viscoimpact" / "data" / "materials.yaml"
    assert got.read_bytes() == resources.files("viscoimpact").joinpath(
        "data", "materials.yaml").read_bytes()


def test_relative_paths_are_relative_to_the_working_directory(tmp_path, monkeypatch):
    """A relative data file is read from the working directory, not beside the Snakefile: a
    file only in the working directory passes, one only beside the Snakefile does not."""
    (tmp_path / "mine.yaml").write_text((REPO / "src/viscoimpact/data/materials.yaml").read_text())
    monkeypatch.chdir(tmp_path)
    cfg = _config()
    cfg["materials"]["data_file"] = "mine.yaml"
    pl.check_data_files(cfg, REPO)
    assert pl.data_path(cfg, REPO, "materials", "data_file") == "mine.yaml"
    cfg["materials"]["data_file"] = "config/config.yaml"  # exists beside the Snakefile only
    with pytest.raises(pl.ConfigError) as err:
        pl.check_data_files(cfg, REPO)
    msg = str(err.value)
    assert msg.startswith("invalid config: materials.data_file: data file 'config/config.yaml'")
    assert f"relative to the working directory {tmp_path}" in msg
    assert str(tmp_path / "config" / "config.yaml") in msg
    assert "give it as an absolute path" in msg


def test_old_data_paths_get_the_shipped_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cfg = _config()
    cfg["replication"]["paper_numbers"] = "data/paper_numbers.yaml"
    with pytest.raises(pl.ConfigError, match="the shipped file of that name is "
                                             "viscoimpact:paper_numbers.yaml"):
        pl.check_data_files(cfg, REPO)
    cfg["replication"]["paper_numbers"] = "viscoimpact:nope.yaml"
    with pytest.raises(pl.ConfigError, match=r"replication.paper_numbers: .*no 'nope.yaml' among "
                                             r"the shipped data files in .*materials.yaml"):
        pl.check_data_files(cfg, REPO)


def test_measurement_files_follow_the_same_rule(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shipped = {"name": "ex", "file": "viscoimpact:examples/br_synthetic.csv",
               "poisson_ratio": 0.5}
    out = pl.checked_measurements({"measurements": [shipped]}, REPO)
    assert out["ex"]["file"] == shipped["file"]  # recorded as given: results do not move
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "mine.csv").write_bytes(
        (REPO / "src/viscoimpact/data/examples/br_synthetic.csv").read_bytes())
    pl.checked_measurements({"measurements": [{**shipped, "file": "d/mine.csv"}]}, REPO)
    with pytest.raises(pl.ConfigError, match=r"measurements\[0\]\.file: no such file: nope.csv "
                       rf"\(looked for {tmp_path}/nope.csv; relative paths are relative to the "
                       rf"working directory {tmp_path}\)"):
        pl.checked_measurements({"measurements": [{**shipped, "file": "nope.csv"}]}, REPO)


def test_fill_config_defaults_keeps_given_values():
    """A module's partial config gains the shipped values of the keys it leaves out."""
    shipped = _config()
    cfg = {"fig2": {"n_beta": 9}, "measurements": [{"name": "x"}], "extra": 1}
    pl.fill_config_defaults(cfg, REPO)
    assert cfg["fig2"] == {**shipped["fig2"], "n_beta": 9}
    assert cfg["measurements"] == [{"name": "x"}] and cfg["extra"] == 1
    assert cfg["bench"] == shipped["bench"]
    full = _config()
    assert pl.fill_config_defaults(full, REPO) == shipped  # a full config: a no-op


def test_data_file_keys_follow_the_schema_refs():
    keys = set(pl.data_file_keys(pl.schema_dir(REPO)))
    assert {("materials", "data_file"), ("materials", "ed_table"),
            ("replication", "paper_numbers")} <= keys


def test_measurement_defaults_come_from_the_schema():
    d = pl.measurement_defaults(REPO)
    assert {"bootstrap_resamples", "seed", "grid_points"} <= set(d)


@pytest.mark.slow  # a Snakemake run held alive, ~30 s: make test, not make test-unit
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
