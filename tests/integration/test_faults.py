"""Issue 16 (reliability), environment faults needing root: a read-only package and HOME."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.faults

SRC = Path(__file__).resolve().parents[2] / "src"


@pytest.fixture
def read_only(tmp_path):
    """Read-only bind mounts (root only) of a copy of the package and of an empty HOME."""
    if os.geteuid() != 0:
        pytest.skip("needs root (read-only bind mounts)")
    mounted = []

    def make(src: Path, name: str) -> Path:
        dest = tmp_path / name
        dest.mkdir()
        for cmd in (["mount", "--bind", str(src), str(dest)],
                    ["mount", "-o", "remount,ro,bind", str(dest)]):
            if subprocess.run(cmd, capture_output=True).returncode != 0:
                pytest.skip("mount --bind is not available here")
        mounted.append(dest)
        return dest

    yield make
    for d in reversed(mounted):
        subprocess.run(["umount", str(d)], check=False)


@pytest.mark.slow
def test_solver_runs_with_a_warning_where_no_cache_dir_is_writable(tmp_path, read_only):
    pkg = tmp_path / "pkg"
    shutil.copytree(SRC, pkg, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    home = tmp_path / "home"
    home.mkdir()
    ro_src, ro_home = read_only(pkg, "ro_src"), read_only(home, "ro_home")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME", "PYTHONPATH")}
    env.update(PYTHONPATH=str(ro_src), HOME=str(ro_home), TMPDIR=str(tmp))
    code = ("import warnings; warnings.simplefilter('always')\n"
            "from viscoimpact import solve_impact\n"
            "print(float(solve_impact(1.0, 0.5).K))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=600, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert 0 < float(out.stdout.split()[-1]) < 1
    assert "numba caches the compiled solvers in" in out.stderr
    assert any(tmp.iterdir())  # the cache went to the temporary directory
