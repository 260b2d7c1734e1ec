// models/delp1990_standing: delp1990's leg with a pelvis free in the sagittal
// plane and Hunt-Crossley spheres on the foot, its leg joints held at 0 (as
// models/delp1990_standing/leg_held.mot prescribes them: without muscle
// control a passive leg buckles at the knee), dropped 1.5 cm onto a floor,
// stands on it: no sphere sinks more than 1 cm into the floor at any reported
// instant, and after 1 s the pelvis is still at standing height, 0.9 m and
// more (it would fall through without contact: a free fall of 1 s drops 4.9 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "math/scalar_function.h"
#include "model/model_impl.h"
#include "plugin/registry.h"
#include "simulation/simulation.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

TEST(Delp1990Standing, DropsOntoTheFloorAndStandsOnIt) {
    loadBuildPlugins();
    const ModelSpec spec = readModelFile(shippedModel("delp1990_standing"));
    ASSERT_EQ(spec.contactGeometry.size(), 5u);
    SimulationOptions o;
    o.duration = 1.0;
    o.accuracy = 1e-4;
    o.reportInterval = 0.005;
    for (const char* c : {"hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r", "ankle_angle_r",
                          "subtalar_angle_r", "mtp_angle_r"})
        o.prescribed[c] = std::shared_ptr<const ScalarFunction>(makeConstant(0.0));
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;

    ModelOptions mo;
    mo.dynamics = true;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();
    double lowest = 1e9;
    SimTK::State s = m.defaultState;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        std::vector<double> q;
        for (const auto& c : model.coordinates()) q.push_back(r.states.number(row, r.states.findColumn(c.name)));
        m.setCoordinateValues(s, q);
        m.system.realize(s, SimTK::Stage::Position);
        for (const auto& g : spec.contactGeometry) {
            if (g.kind != ContactGeometryKind::Sphere) continue;
            const SimTK::Vec3 centre = m.matter.getMobilizedBody(m.placement(g.segment))
                                           .findStationLocationInGround(s, toVec3(g.frame.translation));
            lowest = std::min(lowest, centre[1] - g.radius);
        }
    }
    const size_t last = r.states.numRows() - 1;
    const double pelvis = r.states.number(last, r.states.findColumn("pelvis_ty"));
    EXPECT_GT(lowest, -0.01) << "deepest sphere penetration " << -lowest << " m";
    EXPECT_GT(pelvis, 0.9) << "pelvis height after 1 s";
    RecordProperty("deepest_penetration_m", std::to_string(-lowest));
    RecordProperty("pelvis_height_m", std::to_string(pelvis));
}

}  // namespace
}  // namespace sinew::test
