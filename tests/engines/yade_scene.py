"""One sphere, no gravity, onto a utils.wall in Yade, with the export's snippet executed as
pasted (it defines sphere_mat, wall_mat, wall_mass, ip2, law2).  Run by tests/engine_scenes.py:
``yade -n -x yade_scene.py IN.json OUT.json``; OUT: e, t_c (force acting: to the last step
whose velocity changed), Yade's version."""

import json
import sys

from yade import utils
from yade.wrapper import (  # noqa: F401 - the snippet's names
    Bo1_Sphere_Aabb,
    Bo1_Wall_Aabb,
    ForceResetter,
    FrictMat,
    Ig2_Wall_Sphere_ScGeom,
    InsertionSortCollider,
    InteractionLoop,
    Ip2_FrictMat_FrictMat_MindlinPhys,
    Ip2_ViscElMat_ViscElMat_ViscElPhys,
    Law2_ScGeom_MindlinPhys_Mindlin,
    Law2_ScGeom_ViscElPhys_Basic,
    MatchMaker,
    NewtonIntegrator,
    Omega,
    ViscElMat,
)

O = Omega()  # noqa: E741 - the name Yade gives it
args = [a for a in sys.argv[1:] if a.endswith(".json")]
with open(args[0]) as f:
    p = json.load(f)
M, R, U, tc = p["M"], p["R"], p["U"], p["t_c"]
ns = dict(globals())
exec(p["snippet"], ns)
wall = utils.wall(0, axis=2, sense=1, material=ns["wall_mat"])
wall.state.mass = ns["wall_mass"]
O.bodies.append(wall)
sid = O.bodies.append(utils.sphere((0, 0, R * (1 + 1e-4)), R, material=ns["sphere_mat"]))
b = O.bodies[sid]
b.state.vel = (0, 0, -U)
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Wall_Sphere_ScGeom()], [ns["ip2"]], [ns["law2"]]),
             NewtonIntegrator(gravity=(0, 0, 0), damping=0)]
dt = tc / p["steps"]
O.dt = dt
z, v = [b.state.pos[2]], [b.state.vel[2]]
for _ in range(3 * p["steps"]):
    O.step()
    z.append(b.state.pos[2])
    v.append(b.state.vel[2])
    if z[-1] > R * 1.001 and v[-1] > 0:
        break
i0 = next(i for i, x in enumerate(z) if x < R)
i1 = max(i for i in range(1, len(v)) if abs(v[i] - v[i - 1]) > 1e-13 * U)
t0 = (i0 - 1 + (z[i0 - 1] - R) / (z[i0 - 1] - z[i0])) * dt
with open(args[1], "w") as f:
    json.dump({"e": b.state.vel[2] / U, "t_c": i1 * dt - t0}, f)
