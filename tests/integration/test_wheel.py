"""The package as pip installs it: a wheel built from the repository, installed into a fresh
virtual environment and used from outside the repository (no PYTHONPATH, no editable install):
its data files are package data, the API and `viscoimpact invert` of the shipped example work,
and its core dependencies leave Snakemake to the [workflow] extra."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest
from conftest import REPO

pytestmark = [pytest.mark.slow, pytest.mark.release]

#: the truth of the shipped synthetic example (src/viscoimpact/data/README.md)
TRUE_T, TRUE_Q = 1.517e-3, 0.362

API_CHECK = r"""
import json, sys
import viscoimpact as vi
from viscoimpact.materials import load_materials, quantity
from viscoimpact.measurements import BR_SYNTHETIC_CSV, read_impacts
r = vi.impact(G_i=1.6e6, eta_i=2.0e3, R=0.0127, U0=0.3, nu=0.5, rho=7.8e3)
data = load_materials()
print(json.dumps({"file": vi.__file__, "K": r.K, "e": r.e,
                  "rho_pmma": quantity(data, "materials.PMMA.density"),
                  "n_impacts": read_impacts(BR_SYNTHETIC_CSV).n}))
"""


def _env() -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["MPLBACKEND"] = "Agg"
    return env


def _run(cmd, cwd, timeout=600) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, env=_env(), capture_output=True,
                          text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, f"{cmd}\n--- stdout\n{proc.stdout}\n--- stderr\n{proc.stderr}"
    return proc


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(venv python, folder outside the repository) with the built wheel installed."""
    root = tmp_path_factory.mktemp("wheel")
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", root / "dist", REPO],
         cwd=root, timeout=900)
    (wheel,) = (root / "dist").glob("viscoimpact-*.whl")
    venv = root / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv], cwd=root)
    py = venv / "bin" / "python"
    # the dependencies come from this environment (no download): its site-packages as a path
    # (a .pth line only adds the folder: the editable install's own .pth there is not run)
    purelib = Path(_run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                        cwd=root).stdout.strip())
    (purelib / "zz_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    _run([sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "-q", wheel],
         cwd=root)
    return py, root, wheel


def test_the_wheel_carries_the_data_and_only_core_dependencies(installed):
    py, root, _ = installed
    meta = _run([py, "-c", "import importlib.metadata as m; d = m.metadata('viscoimpact'); "
                 "print(d['License-Expression']); print(d['Author']); "
                 "print('\\n'.join(d.get_all('Requires-Dist')))"], cwd=root).stdout.splitlines()
    assert meta[0] == "MIT" and meta[1]
    core = [r for r in meta[2:] if "extra ==" not in r]
    assert not [r for r in core if r.lower().startswith("snakemake")], core
    assert any(r.startswith("snakemake") and 'extra == "workflow"' in r for r in meta[2:])
    out = json.loads(_run([py, "-c", API_CHECK], cwd=root).stdout)
    assert Path(out["file"]).is_relative_to(py.parent.parent), out["file"]  # not the repo's
    assert out["e"] == pytest.approx(out["K"] ** 0.5, rel=1e-12) and 0 < out["K"] < 1
    assert out["rho_pmma"] == 1.2e3  # the paper prints 1.2e3 kg/m^3 for PMMA
    assert out["n_impacts"] == 30


def test_invert_the_shipped_example_from_outside_the_repository(installed):
    py, root, _ = installed
    cli = py.parent / "viscoimpact"
    version = _run([cli, "--version"], cwd=root).stdout
    assert "0.1.0" in version
    _run([cli, "invert", "viscoimpact:examples/br_synthetic.csv", "--poisson", "0.5",
          "--bootstrap", "0", "--out", "out"], cwd=root)
    out = root / "out"
    assert {p.name for p in out.iterdir()} >= {"spectrum.nc", "spectrum.png", "spectrum.pdf",
                                                 "spectrum_numbers.rst"}
    attrs = json.loads(_run([py, "-c", "import json, xarray as xr; "
                             "print(json.dumps({k: float(v) for k, v in xr.open_dataset("
                             "'out/spectrum.nc').attrs.items() if k in ('T_s', 'T_s_stderr', "
                             "'q', 'q_stderr')}))"], cwd=root).stdout)
    # the spectrum the synthetic impacts were generated from, within 3 standard errors
    assert abs(attrs["T_s"] - TRUE_T) < 3 * attrs["T_s_stderr"]
    assert abs(attrs["q"] - TRUE_Q) < 3 * attrs["q_stderr"]


NATIVE_CHECK = r"""
import json, sys
import numpy as np
from viscoimpact import solve_impact
from viscoimpact.model import native
r = solve_impact(np.array([1.0, 0.3, 2.0]), np.array([0.5, 20.0, 1e-3]))
st = native.status()
print(json.dumps({"K": [float(k) for k in r.K], "numba": "numba" in sys.modules,
                  "kernel": st["kernel"], "path": st["path"], "built": st["built"]}))
"""


def test_the_installed_solver_loads_its_native_kernel_without_numba(installed):
    """The first process of the installed package finds or builds the native object; the
    next one loads it and solves without importing numba, with the same K."""
    py, root, _ = installed
    first, second = (json.loads(_run([py, "-c", NATIVE_CHECK], cwd=root).stdout.splitlines()[-1])
                     for _ in range(2))
    assert first["kernel"] == second["kernel"] == "native", (first, second)
    assert not second["built"] and not second["numba"] and second["path"] == first["path"]
    assert second["K"] == first["K"]


def test_the_wheel_carries_the_top_level_data_as_package_data(installed):
    """The files of data/ (the repository's top level) are in the wheel as viscoimpact/data/,
    byte for byte, and the installed package reads them through importlib.resources."""
    import zipfile

    py, root, wheel = installed
    data = REPO / "data"
    names = sorted(p.relative_to(data).as_posix() for p in data.rglob("*") if p.is_file())
    with zipfile.ZipFile(wheel) as z:
        for name in names:
            assert z.read(f"viscoimpact/data/{name}") == (data / name).read_bytes(), name
    check = ("import json, sys; from importlib import resources; "
             "r = resources.files('viscoimpact') / 'data'; "
             "print(json.dumps({n: (r / n).read_bytes().hex() for n in sys.argv[1:]}))")
    out = json.loads(_run([py, "-c", check, *names], cwd=root).stdout)
    assert {n: bytes.fromhex(h) for n, h in out.items()} == {
        n: (data / n).read_bytes() for n in names}
