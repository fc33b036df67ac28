// One sphere, no gravity, onto a rigid half space through Simbody's HuntCrossleyForce, with
// the export's snippet pasted in (snippet.inc, written by tests/engine_scenes.py).
// usage: simbody_scene M R U T_C  -> prints "e t_c" (t_c: time with overlap > 0)
#include "Simbody.h"
#include <cstdio>
#include <cstdlib>
using namespace SimTK;
int main(int argc, char** argv) {
    if (argc != 5) { std::fprintf(stderr, "usage: %s M R U t_c\n", argv[0]); return 2; }
    const Real M = std::atof(argv[1]), R = std::atof(argv[2]), U = std::atof(argv[3]),
               tc = std::atof(argv[4]);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    GeneralContactSubsystem contact(system);
    ContactSetIndex set = contact.createContactSet();
    Body::Rigid body(MassProperties(M, Vec3(0), UnitInertia::sphere(R)));
    MobilizedBody::Free ball(matter.Ground(), Transform(), body, Transform());
    contact.addBody(set, ball, ContactGeometry::Sphere(R), Transform());
    // Simbody's half space fills x > 0: turned so that it fills z < 0
    contact.addBody(set, matter.updGround(), ContactGeometry::HalfSpace(),
                    Transform(Rotation(0.5 * Pi, YAxis), Vec3(0)));
    HuntCrossleyForce hc(forces, contact, set);
    const ContactSurfaceIndex sphereSurf(0), groundSurf(1);
#include "snippet.inc"
    system.realizeTopology();
    State s = system.getDefaultState();
    const Real z0 = R * (1 + 1e-4);
    ball.setQToFitTranslation(s, Vec3(0, 0, z0));
    ball.setUToFitLinearVelocity(s, Vec3(0, 0, -U));
    RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-10);
    TimeStepper ts(system, integ);
    ts.initialize(s);
    const int n = 30000;
    const Real dt = 3 * tc / n;
    Real zp = z0, tp = 0, t_in = -1, t_out = -1;
    for (int i = 1; i <= n; ++i) {
        ts.stepTo(i * dt);
        const State& st = integ.getState();
        system.realize(st, Stage::Velocity);
        const Real z = ball.getBodyOriginLocation(st)[2], t = st.getTime();
        if (t_in < 0 && z < R) t_in = tp + (zp - R) / (zp - z) * (t - tp);
        if (t_in >= 0 && t_out < 0 && z >= R) t_out = tp + (zp - R) / (zp - z) * (t - tp);
        zp = z; tp = t;
        if (t_out >= 0 && z > R * 1.001) break;
    }
    const State& st = integ.getState();
    system.realize(st, Stage::Velocity);
    std::printf("%.17g %.17g\n", ball.getBodyOriginVelocity(st)[2] / U, t_out - t_in);
    return 0;
}
