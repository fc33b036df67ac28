"""The first call speaks (issue 24): a process that compiles a solver says so once on stderr,
with the expected time; a warm one says nothing; after ``viscoimpact compile`` a fresh process
compiles nothing at all (numba's compile events counted in the child, the native object loaded,
not built; the compile-everything check is a release test: make test-release)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import viscoimpact

SRC = os.path.dirname(os.path.dirname(os.path.abspath(viscoimpact.__file__)))
NOTICE = "viscoimpact: compiling "

IMPACT = """
import json
from viscoimpact import solve_impact
from viscoimpact import _numba_cache
from viscoimpact.model import native
solve_impact(1.0, 0.3)
print(json.dumps({"compiling": _numba_cache.compile_seconds(), **native.status()}))
"""

EVERYTHING = """
import json
import viscoimpact as vi
from viscoimpact import _numba_cache
from viscoimpact.model import native
vi.solve_impact([1.0, 2.0], [0.3, 0.1])
vi.trajectory(1.0, 0.3)
vi.solve_kelvin_voigt(1.0, 0.3)
vi.solve_kelvin_voigt(1.0, 0.3, end="contact")
vi.solve_hereditary(vi.Prony(4e5, [8e5], [1e-4]), 0.0343, 0.0127, 0.3, 0.5)
from viscoimpact.hereditary_sens import hereditary_sensitivities
hereditary_sensitivities(vi.Prony(4e5, [8e5], [1e-4]), [0.0343], [0.0127], [0.3], 0.5)
vi.k_of_s(0.3)
print(json.dumps({"compiling": _numba_cache.compile_seconds(), **native.status()}))
"""


def _run(args, cache):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache),
           "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    env.pop("VISCOIMPACT_NATIVE", None)
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env,
                          timeout=1200, check=True)


@pytest.mark.slow  # builds the impact solver's kernel from nothing (~15 s): make test
def test_first_call_speaks_once_warm_is_silent(tmp_path):
    cold = _run(["-c", IMPACT], tmp_path / "a")
    notices = [x for x in cold.stderr.splitlines() if x.startswith(NOTICE)]
    assert len(notices) == 1, cold.stderr
    assert "native kernel" in notices[0] and "once: up to ~" in notices[0]
    assert json.loads(cold.stdout)["built"] is True
    warm = _run(["-c", IMPACT], tmp_path / "a")
    assert NOTICE not in warm.stderr, warm.stderr
    out = json.loads(warm.stdout)
    assert out["reason"] == "loaded" and out["compiling"] == 0.0


@pytest.mark.release  # builds every solver from nothing (~1.5 min): make test-release
def test_compile_prepares_all(tmp_path):
    comp = _run(["-m", "viscoimpact", "compile"], tmp_path / "b")
    assert "compiled in" in comp.stdout
    after = _run(["-c", EVERYTHING], tmp_path / "b")
    assert NOTICE not in after.stderr, after.stderr
    out = json.loads(after.stdout)
    assert out["reason"] == "loaded" and out["compiling"] == 0.0, out


def test_stale_kernel_caches_are_dropped_when_any_kernel_source_changes(tmp_path):
    """numba keys a function's cache on its own file only; a kernel whose callee in another
    file changed would load stale machine code.  On a copy of the kernel sources: the first
    call stamps them, an unchanged tree keeps its caches, and a change in one kernel module
    drops the caches of every module (here: a cache file of a module that did not change)."""
    import shutil
    from pathlib import Path

    from viscoimpact import _numba_cache

    src = Path(_numba_cache.__file__).resolve().parent
    for module in _numba_cache.PARTS:
        rel = Path(*module.split(".")[1:]).with_suffix(".py")
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(src / rel, tmp_path / rel)
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    stale = cache / "hereditary_sens._solve_sens-66.py311.nbi"
    stale.write_bytes(b"x")
    assert _numba_cache.drop_stale(tmp_path)  # no stamp yet: built from unknown sources
    assert not stale.exists()
    stale.write_bytes(b"x")
    assert not _numba_cache.drop_stale(tmp_path) and stale.exists()  # same sources: kept
    with open(tmp_path / "hereditary_stages.py", "a") as f:
        f.write("\n# a change in a callee's file\n")
    assert _numba_cache.drop_stale(tmp_path) and not stale.exists()
    assert (cache / "kernels.sha256").read_text() == _numba_cache.kernel_fingerprint(tmp_path)
