// calcMuscleState, the one assembly of a muscle's state at a pose: its parts
// are the workspace's path geometry and the muscle model's equilibrium, its
// moment arms are -dL/dq by central differences, and the sweep, the motion
// analysis and their tables hold exactly its numbers (SI, a unit per column).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/motion_analysis.h"
#include "analysis/muscle_state.h"
#include "analysis/muscle_sweep.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

const Model& delp1990() {
    static const Model model(delp1990Spec(), ModelOptions{true, false});
    return model;
}

// A flexed pose away from every default: knee -60, hip 30, ankle 10 deg.
std::vector<double> flexedPose(const Model& m) {
    std::vector<double> q = m.defaultPose();
    q[m.coordinateIndex("knee_angle_r")] = -60 * kDeg;
    q[m.coordinateIndex("hip_flexion_r")] = 30 * kDeg;
    q[m.coordinateIndex("ankle_angle_r")] = 10 * kDeg;
    return q;
}

const char* const kMuscles[] = {"rect_fem_r", "soleus_r", "semimem_r", "med_gas_r", "tib_ant_r"};

TEST(MuscleState, IsTheWorkspaceGeometryAndTheMuscleModelsEquilibrium) {
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    ws.setPose(flexedPose(m));
    const size_t nc = m.coordinates().size();
    MuscleStateOptions o;
    o.activation = 0.6;
    o.passiveMoments = true;
    for (const char* name : kMuscles) {
        SCOPED_TRACE(name);
        const int k = m.findMuscle(name);
        const MuscleState s = calcMuscleState(m, ws, k, o);
        std::vector<double> arms(nc);
        const double lMT = ws.lengthAndMomentArms(k, arms.data());
        EXPECT_EQ(s.musculotendonLength, lMT);
        EXPECT_EQ(s.momentArms, arms);
        const MuscleEquilibrium e = m.muscleModel(k).equilibrium(lMT, 0.6);
        EXPECT_EQ(s.equilibrium.fiberLength, e.fiberLength);
        EXPECT_EQ(s.equilibrium.pennationAngle, e.pennationAngle);
        EXPECT_EQ(s.equilibrium.tendonForce, e.tendonForce);
        EXPECT_GT(e.tendonForce, 0.0);
        EXPECT_EQ(s.passiveTendonForce, m.muscleModel(k).equilibrium(lMT, 0.0).tendonForce);
        ASSERT_EQ(s.moments.size(), nc);
        ASSERT_EQ(s.passiveMoments.size(), nc);
        ASSERT_EQ(s.activeMoments.size(), nc);
        for (size_t c = 0; c < nc; ++c) {
            EXPECT_EQ(s.moments[c], e.tendonForce * arms[c]);
            EXPECT_EQ(s.passiveMoments[c], s.passiveTendonForce * arms[c]);
            EXPECT_NEAR(s.activeMoments[c] + s.passiveMoments[c], s.moments[c], 1e-12 * (1 + std::abs(s.moments[c])));
        }
    }
}

TEST(MuscleState, MomentArmsAreMinusTheLengthDerivative) {
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    const std::vector<double> q0 = flexedPose(m);
    const double h = 1e-5;
    for (const char* name : kMuscles) {
        const int k = m.findMuscle(name);
        ws.setPose(q0);
        const MuscleState s = calcMuscleState(m, ws, k, MuscleStateOptions{});
        double largest = 0;
        for (int c : m.spannedCoordinates(k)) {
            std::vector<double> q = q0;
            q[c] = q0[c] + h;
            ws.setPose(q);
            const double up = ws.length(k);
            q[c] = q0[c] - h;
            ws.setPose(q);
            const double down = ws.length(k);
            EXPECT_NEAR(s.momentArms[c], -(up - down) / (2 * h), 1e-8) << name << " about " << m.coordinates()[c].name;
            largest = std::max(largest, std::abs(s.momentArms[c]));
        }
        EXPECT_GT(largest, 0.005) << name << " spans something with a real moment arm";
    }
}

TEST(MuscleState, AsksOnlyForWhatItIsToldTo) {
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    ws.setPose(flexedPose(m));
    const int k = m.findMuscle("rect_fem_r");
    MuscleStateOptions o;
    o.momentArms = false;  // the server's pose answer
    MuscleState s = calcMuscleState(m, ws, k, o);
    EXPECT_EQ(s.musculotendonLength, ws.length(k));
    EXPECT_TRUE(s.momentArms.empty());
    EXPECT_TRUE(s.moments.empty());
    EXPECT_EQ(s.equilibrium.tendonForce, m.muscleModel(k).equilibrium(ws.length(k), 1.0).tendonForce);
    // Geometry alone: a reused state loses the forces of the call before.
    o.momentArms = true;
    o.forces = false;
    calcMuscleState(m, ws, k, o, s);
    EXPECT_EQ(s.momentArms.size(), m.coordinates().size());
    EXPECT_EQ(s.equilibrium.tendonForce, 0.0);
    EXPECT_TRUE(s.moments.empty());
    // At activation 0 the whole moment is passive.
    o.forces = true;
    o.activation = 0.0;
    o.passiveMoments = true;
    calcMuscleState(m, ws, k, o, s);
    EXPECT_EQ(s.passiveTendonForce, s.equilibrium.tendonForce);
    for (size_t c = 0; c < s.moments.size(); ++c) EXPECT_EQ(s.activeMoments[c], 0.0);
}

std::string invalidArgumentOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(MuscleState, RefusesBadArguments) {
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    ws.setPose(m.defaultPose());
    const std::string n = std::to_string(m.numMuscles());
    EXPECT_NE(invalidArgumentOf([&] { calcMuscleState(m, ws, m.numMuscles(), {}); }).find("muscle index " + n + " is not in [0, " + n + ")"),
              std::string::npos);
    EXPECT_NE(invalidArgumentOf([&] { calcMuscleState(m, ws, -1, {}); }).find("muscle index -1"), std::string::npos);
    MuscleStateOptions o;
    o.activation = 1.5;
    // A bad activation is bad input: a ModelError, as everywhere else.
    try {
        calcMuscleState(m, ws, 0, o);
        ADD_FAILURE() << "activation 1.5 was accepted";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("activation must lie in [0, 1], got 1.5"), std::string::npos) << e.what();
    }
    const Model geometryOnly(delp1990Spec());
    GeometryWorkspace other(geometryOnly);
    other.setPose(geometryOnly.defaultPose());
    EXPECT_NE(invalidArgumentOf([&] { calcMuscleState(m, other, 0, {}); }).find("another model"), std::string::npos);
    EXPECT_THROW(calcMuscleState(geometryOnly, other, 0, {}), std::logic_error);  // no muscle models
    MuscleStateOptions geometry;
    geometry.forces = false;
    EXPECT_GT(calcMuscleState(geometryOnly, other, 0, geometry).musculotendonLength, 0.0);
}

// The sweep's rows are the muscle state, SI, each column with its unit.
TEST(MuscleState, SweepRowsHoldItInSIWithUnits) {
    const Model& m = delp1990();
    const int knee = m.coordinateIndex("knee_angle_r"), hip = m.coordinateIndex("hip_flexion_r");
    const PoseGrid grid = PoseGridBuilder(m).set(hip, 30 * kDeg).varyRange(knee, -1.5, 0.0, 0.5).build();
    ASSERT_EQ(grid.size(), 4u);
    const std::vector<int> muscles = {m.findMuscle("rect_fem_r"), m.findMuscle("semimem_r")};
    MuscleSweepOptions so;
    so.activation = 0.7;
    so.totals = true;
    so.threads = 2;
    const MuscleSweep sweep = sweepMuscles(m, grid, muscles, so);
    const Table& t = sweep.muscles;
    EXPECT_EQ(t.column(t.findColumn("knee_angle_r")).unit, "rad");
    EXPECT_EQ(t.column(t.findColumn("mt_length")).unit, "m");
    EXPECT_EQ(t.column(t.findColumn("moment_arm:knee_angle_r")).unit, "m");
    EXPECT_EQ(t.column(t.findColumn("moment:knee_angle_r")).unit, "N m");
    EXPECT_EQ(t.column(t.findColumn("tendon_force")).unit, "N");
    EXPECT_EQ(t.column(t.findColumn("normalized_fiber_length")).unit, "");
    EXPECT_EQ(t.column(t.findColumn("pennation_angle")).unit, "deg");
    EXPECT_EQ(sweep.totals.column(sweep.totals.findColumn("hip_flexion_r")).unit, "rad");
    EXPECT_EQ(sweep.totals.column(sweep.totals.findColumn("passive_moment:knee_angle_r")).unit, "N m");

    GeometryWorkspace ws(m);
    MuscleStateOptions o;
    o.activation = 0.7;
    o.passiveMoments = true;
    std::vector<double> q;
    for (size_t p = 0; p < grid.size(); ++p) {
        grid.pose(p, q);
        ws.setPose(q);
        double moment = 0, active = 0, passive = 0;
        for (size_t k = 0; k < muscles.size(); ++k) {
            const size_t r = p * muscles.size() + k;
            const MuscleState s = calcMuscleState(m, ws, muscles[k], o);
            EXPECT_EQ(t.number(r, t.findColumn("knee_angle_r")), q[knee]);
            EXPECT_EQ(t.displayNumber(r, t.findColumn("knee_angle_r")), q[knee] * (180.0 / M_PI));
            EXPECT_EQ(t.number(r, t.findColumn("hip_flexion_r")), 30 * kDeg);
            EXPECT_EQ(t.number(r, t.findColumn("mt_length")), s.musculotendonLength);
            EXPECT_EQ(t.number(r, t.findColumn("moment_arm:hip_flexion_r")), s.momentArms[hip]);
            EXPECT_EQ(t.number(r, t.findColumn("tendon_force")), s.equilibrium.tendonForce);
            EXPECT_EQ(t.number(r, t.findColumn("pennation_angle")), s.equilibrium.pennationAngle * (180.0 / M_PI));
            EXPECT_EQ(t.number(r, t.findColumn("moment:knee_angle_r")), s.moments[knee]);
            moment += s.moments[knee];
            active += s.activeMoments[knee];
            passive += s.passiveMoments[knee];
        }
        EXPECT_EQ(sweep.totals.number(p, sweep.totals.findColumn("moment:knee_angle_r")), moment);
        EXPECT_EQ(sweep.totals.number(p, sweep.totals.findColumn("active_moment:knee_angle_r")), active);
        EXPECT_EQ(sweep.totals.number(p, sweep.totals.findColumn("passive_moment:knee_angle_r")), passive);
    }
}

TEST(MuscleState, MotionAnalysisRowsHoldItInSI) {
    const Model& m = delp1990();
    const std::vector<int> muscles = {m.findMuscle("soleus_r"), m.findMuscle("rect_fem_r")};
    std::vector<std::vector<double>> poses = {m.defaultPose(), flexedPose(m)};
    MotionAnalysisOptions mo;
    mo.activation = 0.4;
    const Table t = analyzeMotion(m, {0.0, 0.5}, poses, muscles, mo);
    EXPECT_EQ(t.column(t.findColumn("time")).unit, "s");
    EXPECT_EQ(t.column(t.findColumn("ankle_angle_r")).unit, "rad");
    GeometryWorkspace ws(m);
    MuscleStateOptions o;
    o.activation = 0.4;
    const int ankle = m.coordinateIndex("ankle_angle_r");
    for (size_t f = 0; f < poses.size(); ++f) {
        ws.setPose(poses[f]);
        for (size_t k = 0; k < muscles.size(); ++k) {
            const size_t r = f * muscles.size() + k;
            const MuscleState s = calcMuscleState(m, ws, muscles[k], o);
            EXPECT_EQ(t.number(r, t.findColumn("ankle_angle_r")), poses[f][ankle]);
            EXPECT_EQ(t.number(r, t.findColumn("mt_length")), s.musculotendonLength);
            EXPECT_EQ(t.number(r, t.findColumn("moment_arm:ankle_angle_r")), s.momentArms[ankle]);
            EXPECT_EQ(t.number(r, t.findColumn("fiber_length")), s.equilibrium.fiberLength);
            EXPECT_EQ(t.number(r, t.findColumn("moment:ankle_angle_r")), s.moments[ankle]);
        }
    }
}

}  // namespace
}  // namespace sinew::test
