"""The engines the exports are for, run on one scene: one sphere of mass M and radius R, no
gravity, onto a rigid wall at speed U; each returns the measured (e, t_c) or raises
EngineMissing with the reason it cannot run here.  Used by tests/integration/test_engines.py.

LAMMPS (the input snippet pasted into an input script with units si; both the PyPI
executable and Debian's), Yade (the snippet executed in tests/engines/yade_scene.py), Drake
(the snippet's proximity properties pasted into an SDFormat model), Simbody (the snippet
compiled into tests/engines/simbody_scene.cpp with g++).  The contact time is measured from
the trajectory: overlap > 0 (interpolated to the crossing of z = R), or, for the codes that
clip the force, the time until the velocity stops changing."""

from __future__ import annotations

import functools
import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent / "engines"
VENV_BIN = Path(sys.executable).parent


class EngineMissing(Exception):
    """The engine cannot be had here (the message says why)."""


# --- LAMMPS ------------------------------------------------------------------------------------

def lammps_executables() -> dict[str, Path]:
    """label -> lmp executable: the PyPI wheel's (in the venv) and Debian's (/usr/bin)."""
    out = {}
    for label, path in (("pypi", VENV_BIN / "lmp"), ("debian", Path("/usr/bin/lmp"))):
        if path.is_file():
            out[label] = path
    return out


@functools.cache
def lammps_version(exe: Path) -> str:
    """The release date LAMMPS prints, e.g. '22 Jul 2025'."""
    p = subprocess.run([str(exe), "-h"], capture_output=True, text=True, timeout=60,
                       stdin=subprocess.DEVNULL)
    m = re.search(r"(\d{1,2} [A-Z][a-z]{2} \d{4})", p.stdout)
    return m.group(1) if m else "unknown"


def run_lammps(exe: Path, snippet: str, M: float, R: float, U: float, t_c: float,
               steps: int = 20000) -> tuple[float, float]:
    """(e, t_c) of the sphere with ``snippet`` (a fix wall/gran command) as its wall; raises
    RuntimeError with LAMMPS's ERROR line if LAMMPS refuses the input."""
    rho = M / (4 / 3 * math.pi * R**3)
    dt = t_c / steps
    L = 10 * R
    script = f"""units si
atom_style sphere
atom_modify map array
boundary p p f
comm_modify vel yes
region box block {-L!r} {L!r} {-L!r} {L!r} 0.0 {L!r}
create_box 1 box
create_atoms 1 single 0.0 0.0 {R * (1 + 1e-4)!r}
set atom 1 diameter {2 * R!r} density {rho!r}
velocity all set 0.0 0.0 {-U!r}
{snippet}
fix 1 all nve/sphere
timestep {dt!r}
variable zz equal z[1]
variable vv equal vz[1]
fix p all print 1 "${{zz}} ${{vv}}" file traj.txt screen no
run {3 * steps}
"""
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "in.scene").write_text(script)
        p = subprocess.run([str(exe), "-in", "in.scene", "-log", "none"], cwd=d,
                           capture_output=True, text=True, timeout=600,
                           stdin=subprocess.DEVNULL)
        errors = [ln for ln in (p.stdout + p.stderr).splitlines() if "ERROR" in ln]
        if p.returncode or errors:
            raise RuntimeError(errors[0] if errors else (p.stdout + p.stderr)[-500:])
        z, v = np.loadtxt(Path(d) / "traj.txt", comments="#", unpack=True)
    return float(v[-1] / U), _overlap_time(z, R, dt)


def _overlap_time(z: np.ndarray, R: float, dt: float) -> float:
    """Time with overlap > 0 of a trajectory sampled every dt, the crossings of z = R
    interpolated linearly."""
    inside = z < R
    i0 = int(np.argmax(inside))
    i1 = i0 + int(np.argmax(~inside[i0:]))

    def cross(i):
        return (i - 1 + (z[i - 1] - R) / (z[i - 1] - z[i])) * dt

    return float(cross(i1) - cross(i0))


# --- Yade --------------------------------------------------------------------------------------

@functools.cache
def yade_executable() -> tuple[Path, str]:
    """(yade, its version) or EngineMissing."""
    exe = shutil.which("yade")
    if exe is None:
        raise EngineMissing("Yade is not installed (Debian package yade: make engines)")
    p = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=120,
                       stdin=subprocess.DEVNULL)
    m = re.search(r"(\d{4}\.\d+\w*)", p.stdout + p.stderr)
    return Path(exe), m.group(1) if m else "unknown"


def run_yade(snippet: str, M: float, R: float, U: float, t_c: float,
             steps: int = 20000) -> tuple[float, float]:
    exe, _ = yade_executable()
    with tempfile.TemporaryDirectory() as d:
        inp, out = Path(d) / "in.json", Path(d) / "out.json"
        inp.write_text(json.dumps({"snippet": snippet, "M": M, "R": R, "U": U, "t_c": t_c,
                                   "steps": steps}))
        p = subprocess.run([str(exe), "-n", "-x", str(HERE / "yade_scene.py"), str(inp),
                            str(out)], capture_output=True, text=True, timeout=900, cwd=d,
                           stdin=subprocess.DEVNULL)
        if not out.is_file():
            raise RuntimeError(f"yade failed: {(p.stdout + p.stderr)[-800:]}")
        r = json.loads(out.read_text())
    return float(r["e"]), float(r["t_c"])


# --- Drake -------------------------------------------------------------------------------------

def drake_version() -> str:
    try:
        from importlib.metadata import version

        import pydrake  # noqa: F401
        return version("drake")
    except ImportError as err:
        raise EngineMissing(f"Drake is not installed (PyPI drake==1.51.1: make engines): "
                            f"{err}") from None


_SDF = """<?xml version="1.0"?>
<sdf version="1.7" xmlns:drake="http://drake.mit.edu">
<model name="scene">
  <link name="ball">
    <inertial><mass>{M!r}</mass><inertia><ixx>{I!r}</ixx><iyy>{I!r}</iyy><izz>{I!r}</izz>
    <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
    <collision name="ball"><geometry><sphere><radius>{R!r}</radius></sphere></geometry>
    {ball}</collision>
  </link>
  <link name="ground">
    <collision name="ground"><geometry><plane><normal>0 0 1</normal></plane></geometry>
    {ground}</collision>
  </link>
  <joint name="weld" type="fixed"><parent>world</parent><child>ground</child></joint>
</model>
</sdf>
"""


def run_drake(snippet: str, M: float, R: float, U: float, t_c: float,
              samples: int = 20000) -> tuple[float, float]:
    """The snippet's two proximity_properties blocks (sphere, ground) pasted into an SDFormat
    model, simulated by Drake's continuous MultibodyPlant with point contact."""
    drake_version()
    from pydrake.math import RigidTransform
    from pydrake.multibody.math import SpatialVelocity
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    blocks = re.findall(r"<drake:proximity_properties>.*?</drake:proximity_properties>",
                        snippet, flags=re.S)
    assert len(blocks) == 2, snippet
    builder = DiagramBuilder()
    plant, _sg = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.0, contact_model="point"),
                                   builder)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    sdf = _SDF.format(M=M, I=0.4 * M * R * R, R=R, ball=blocks[0], ground=blocks[1])
    Parser(plant).AddModelsFromString(sdf, "sdf")
    plant.Finalize()
    sim = Simulator(builder.Build())
    ctx = plant.GetMyMutableContextFromRoot(sim.get_mutable_context())
    body = plant.GetBodyByName("ball")
    plant.SetFreeBodyPose(ctx, body, RigidTransform([0.0, 0.0, R * (1 + 1e-4)]))
    plant.SetFreeBodySpatialVelocity(ctx, body, SpatialVelocity(np.zeros(3), [0.0, 0.0, -U]))
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    sim.Initialize()
    dt = 3 * t_c / samples
    z = []
    for i in range(samples + 1):
        sim.AdvanceTo(i * dt)
        z.append(plant.EvalBodyPoseInWorld(ctx, body).translation()[2])
        if z[-1] > R * 1.001 and i > 10 and z[-1] > z[-2]:
            break
    v = plant.EvalBodySpatialVelocityInWorld(ctx, body).translational()[2]
    return float(v / U), _overlap_time(np.array(z), R, dt)


# --- Simbody -----------------------------------------------------------------------------------

def simbody_version() -> str:
    inc = Path("/usr/include/simbody/Simbody.h")
    if shutil.which("g++") is None or not inc.is_file():
        raise EngineMissing("Simbody needs g++ and the Debian package libsimbody-dev "
                            "(make engines)")
    p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "libsimbody-dev"],
                       capture_output=True, text=True)
    return p.stdout.split("+")[0] or "unknown"


@functools.cache
def _simbody_program(snippet: str) -> Path:
    """tests/engines/simbody_scene.cpp with ``snippet`` compiled in (once per snippet)."""
    d = Path(tempfile.mkdtemp(prefix="simbody_scene_"))
    (d / "snippet.inc").write_text(snippet + "\n")
    exe = d / "scene"
    p = subprocess.run(["g++", "-O1", "-o", str(exe), str(HERE / "simbody_scene.cpp"), f"-I{d}",
                        "-I/usr/include/simbody", "-lSimTKsimbody", "-lSimTKmath",
                        "-lSimTKcommon"], capture_output=True, text=True, timeout=600)
    if p.returncode:
        raise RuntimeError(f"g++ failed: {p.stderr[-1500:]}")
    return exe


def run_simbody(snippet: str, M: float, R: float, U: float, t_c: float) -> tuple[float, float]:
    """The snippet compiled into tests/engines/simbody_scene.cpp (g++, the Debian
    libraries)."""
    simbody_version()
    p = subprocess.run([str(_simbody_program(snippet)), repr(M), repr(R), repr(U), repr(t_c)],
                       capture_output=True, text=True, timeout=600)
    if p.returncode:
        raise RuntimeError(p.stderr[-500:])
    e, tc = map(float, p.stdout.split())
    return e, tc
