"""The workflow reused as a Snakemake `module` by another workflow in another folder (README
"Use as a module"): its schemas, package sources, shipped data and captions are found from its
own folder (workflow.current_basedir), not the outer workflow's (workflow.basedir)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import copy_workflow, proc_output, run_snakemake

from viscoimpact.io import read_netcdf

pytestmark = [pytest.mark.slow, pytest.mark.release]

OUTER = '''\
configfile: "small.yaml"


module viscoimpact:
    snakefile:
        "{snakefile}"
    config:
        config


use rule * from viscoimpact as vi_*


rule summary:
    input:
        "results/fig2/k_beta.nc",
    output:
        "summary.txt",
    shell:
        "wc -c {{input}} > {{output}}"
'''


def test_fig2_through_a_module(tmp_path):
    """A two-rule outer workflow (`module` + `use rule *`, one rule of its own) builds Fig. 2's
    data through the module, with only the keys of its small config set (the others from
    config/config.yaml of the module)."""
    clone = copy_workflow(tmp_path / "clone")
    outer = tmp_path / "outer"
    outer.mkdir()
    (outer / "Snakefile").write_text(OUTER.format(snakefile=clone))
    (outer / "small.yaml").write_text(
        "fig2: {beta_min: 1.0e-3, beta_max: 1.0e+2, n_beta: 9}\n")
    proc = run_snakemake(outer / "Snakefile", outer, "--cores", "1", "summary.txt")
    assert proc.returncode == 0, proc_output(proc)
    assert "rule vi_fig2_compute" in proc.stdout + proc.stderr
    assert (outer / "summary.txt").is_file()
    assert (outer / "logs" / "fig2_compute.log").is_file()
    assert not (clone.parent / "results").exists()  # results go to the outer working directory
    ds = read_netcdf(outer / "results" / "fig2" / "k_beta.nc")
    # the outer config reached the module: its grid, log-spaced over [1e-3, 1e2]
    np.testing.assert_allclose(ds["beta"].values, np.logspace(-3, 2, 9), rtol=1e-12)
    assert ds.attrs["solver_rtol"] == 1e-15  # a key it left out: the module's default
    K = ds["K"].values
    assert np.all((K > 0) & (K < 1)) and np.all(np.diff(K) < 0)
    # Eq. (11) in closed form at the smallest beta, where it holds to O(beta^2)
    k11 = 1.0 - (120 * math.pi / 11) * math.tan(math.pi / 10) * 1e-3
    assert abs(K[0] / k11 - 1) < 1e-3
