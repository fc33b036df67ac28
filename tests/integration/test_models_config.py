"""A bad models section stops the run before any job, naming the key."""


from __future__ import annotations

import pytest
from conftest import REPO, run_snakemake, write_config


@pytest.mark.parametrize(("override", "named"), [
    ({"models": {"s_min": 10.0, "s_max": 1.0}}, "models.s_min"),
    ({"hereditary": {"dashpot": "yes"}}, "hereditary.dashpot"),
])
def test_bad_models_config_stops_before_any_job(tmp_path, override, named):
    cfg = write_config(tmp_path / "bad.yaml", override)
    work = tmp_path / "work"
    proc = run_snakemake(REPO / "Snakefile", work, "--cores", "1", configfile=cfg)
    assert proc.returncode != 0
    assert "invalid config" in proc.stderr and named in proc.stderr, proc.stderr
    assert not (work / "results").exists()
