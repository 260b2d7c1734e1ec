// One wrap evaluation per surface type (engine/path/wrap_geometry, wrap_ellipsoid,
// wrap_torus), in the surface's frame, with P moving a little between calls so
// that nothing is reused:
//
//   Wrap/Cylinder, Wrap/Sphere        closed forms.
//   Wrap/Ellipsoid                    arm26's TRIlonghh shape, round c1's side:
//                                     one geodesic solve (shooting, Newton).
//   Wrap/EllipsoidFarSide             the same forced round the far side by a
//                                     quadrant: followed from the inner sphere.
//   Wrap/EllipsoidPlanar              the planar curve alone (OpenSim-like).
//   Wrap/Torus                        threaded through a ring.
#include <benchmark/benchmark.h>

#include "path/wrap_ellipsoid.h"
#include "path/wrap_torus.h"

namespace {

using namespace sinew;
using SimTK::Vec3;

const Vec3 kP(-0.06, 0.01, 0.004), kS(0.06, 0.005, -0.006), kRadii(0.035, 0.02, 0.02);

template <class Wrap>
void run(benchmark::State& state, const Wrap& wrap) {
    int i = 0;
    for (auto _ : state) {
        const WrapResult r = wrap(kP + Vec3(0, 1e-7 * (i++ % 1000), 0));
        benchmark::DoNotOptimize(r.arc);
    }
}

void Cylinder(benchmark::State& state) {
    run(state, [](const Vec3& p) { return wrapCylinder(p, kS, 0.02, 0.1, WrapQuadrant()); });
}
void Sphere(benchmark::State& state) {
    run(state, [](const Vec3& p) { return wrapSphere(p, kS, 0.02, WrapQuadrant()); });
}
void Ellipsoid(benchmark::State& state) {
    run(state, [](const Vec3& p) { return wrapEllipsoid(p, kS, kRadii, WrapQuadrant()); });
}
void EllipsoidFarSide(benchmark::State& state) {
    const WrapQuadrant q = parseQuadrant("-y");  // the segment passes at +y
    run(state, [&](const Vec3& p) { return wrapEllipsoid(p, kS, kRadii, q); });
}
void EllipsoidPlanar(benchmark::State& state) {
    run(state, [](const Vec3& p) { return wrapEllipsoidPlanar(p, kS, kRadii, WrapQuadrant()); });
}
void Torus(benchmark::State& state) {
    run(state, [](const Vec3& p) { return wrapTorus(p + Vec3(0.15, 0.01, 0.044), Vec3(0.07, -0.03, -0.05), 0.01, 0.05, WrapQuadrant()); });
}

}  // namespace

BENCHMARK(Cylinder)->Name("Wrap/Cylinder");
BENCHMARK(Sphere)->Name("Wrap/Sphere");
BENCHMARK(Ellipsoid)->Name("Wrap/Ellipsoid")->Unit(benchmark::kMicrosecond);
BENCHMARK(EllipsoidFarSide)->Name("Wrap/EllipsoidFarSide")->Unit(benchmark::kMicrosecond);
BENCHMARK(EllipsoidPlanar)->Name("Wrap/EllipsoidPlanar")->Unit(benchmark::kMicrosecond);
BENCHMARK(Torus)->Name("Wrap/Torus")->Unit(benchmark::kMicrosecond);
