"""The bench section of the config: bad values stop the run before any job, naming the key;
`snakemake bench` plans the benchmark, `rule all` does not."""

from __future__ import annotations

import pytest
from conftest import REPO, run_snakemake, write_config

BAD = {
    "negative time limit": ({"bench": {"limits": {"max_seconds": -1.0}}},
                            "bench.limits.max_seconds"),
    "reversed s range": ({"bench": {"stability": {"s_min": 1.0e+3, "s_max": 1.0}}},
                         "bench.stability.s_min"),
    "unknown method": ({"bench": {"stability": {"methods": ["rk4"]}}},
                       "bench.stability.methods.0"),
    "settings not loose to tight": (
        {"bench": {"work_precision": {"settings": {"rk45": [1.0e-9, 1.0e-3]}}}},
        "bench.work_precision.settings.rk45"),
    "taylor rtol out of range": (
        {"bench": {"stability": {"settings": {"taylor": [1.0e-2]}}}},
        "bench.stability.settings.taylor.0"),
    "unknown key": ({"bench": {"work_precision": {"points": 3}}}, "'points' was unexpected"),
    "hereditary rtol out of range": ({"bench": {"hereditary": {"rtols": [0.1]}}},
                                     "bench.hereditary.rtols.0"),
}


@pytest.mark.parametrize(("override", "named"), list(BAD.values()), ids=list(BAD))
def test_bad_bench_config_stops_before_any_job(tmp_path, override, named):
    cfg = write_config(tmp_path / "bad.yaml", override)
    work = tmp_path / "work"
    proc = run_snakemake(REPO / "Snakefile", work, "--cores", "1", "bench", configfile=cfg)
    assert proc.returncode != 0
    assert "invalid config" in proc.stderr, proc.stderr
    assert named in proc.stderr, proc.stderr
    assert not (work / "results").exists()
    assert not (work / "logs").exists()


def test_bench_is_planned_only_on_request(tmp_path):
    work = tmp_path / "work"
    proc = run_snakemake(REPO / "Snakefile", work, "-n", "bench")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    for rule in ("bench_reference", "bench_work_precision", "bench_stability_method",
                 "bench_stability", "bench_plot_work_precision", "bench_plot_stability",
                 "bench_summary", "bench_hereditary", "bench_plot_hereditary"):
        assert f"rule {rule}:" in out, rule
    proc = run_snakemake(REPO / "Snakefile", work, "-n")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "rule bench" not in out and "results/bench" not in out
