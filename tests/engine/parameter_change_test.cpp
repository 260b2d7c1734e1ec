// Parameters changed in place on a built Model (engine/muscle/muscle_parameters.h,
// engine/path/path_parameters.h, engine/model/joint_function_parameters.h)
// against a Model freshly built from the changed spec: every output of a
// muscle sweep (lengths, moment arms, fiber states, forces, moments), the
// forces Simbody's force elements apply, and Model::spec(), must agree to
// 1e-12 (they are computed by the same code from the same numbers, so in
// practice bitwise). A workspace made before the change must not give stale
// values; bad values are refused with a ModelError naming the element, and
// leave the model as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "analysis/muscle_sweep.h"
#include "analysis/pose_grid.h"
#include "pose_grid_args.h"  // makePoseGrid, the CLI's grammar (tools/sinew)
#include "model/joint_function_parameters.h"
#include "model/model.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/muscle_parameters.h"
#include "muscle/musculotendon_force.h"
#include "path/geometry_workspace.h"
#include "path/path_parameters.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew {
namespace {

const ModelOptions kForces{true, false};

bool close(double a, double b) {
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
    return std::abs(a - b) <= 1e-12 * (1.0 + std::abs(b));
}

// The poses compared: the knee across the conditional points' ranges, with
// the hip and ankle away from their defaults.
PoseGrid comparisonGrid(const Model& m) {
    return makePoseGrid(m, {"knee_angle_r=-120:0:6", "hip_flexion_r=-10:90:50"}, {"ankle_angle_r=10"});
}

void expectSameTables(const Table& a, const Table& b, const std::string& what) {
    ASSERT_EQ(a.numRows(), b.numRows()) << what;
    ASSERT_EQ(a.numColumns(), b.numColumns()) << what;
    int mismatches = 0;
    for (size_t c = 0; c < a.numColumns(); ++c) {
        ASSERT_EQ(a.column(c).name, b.column(c).name) << what;
        for (size_t r = 0; r < a.numRows() && mismatches < 10; ++r) {
            if (a.column(c).isText) {
                EXPECT_EQ(a.text(r, c), b.text(r, c)) << what << " row " << r << " column " << a.column(c).name;
            } else if (!close(a.number(r, c), b.number(r, c))) {
                ++mismatches;
                ADD_FAILURE() << what << ": row " << r << " column " << a.column(c).name << ": in place "
                              << a.number(r, c) << ", rebuilt " << b.number(r, c);
            }
        }
    }
}

// Everything the models compute over the grid, and the forces Simbody's
// force elements apply at a few poses.
void expectSameAsRebuilt(const Model& inPlace, const std::string& what) {
    const Model rebuilt(inPlace.spec(), kForces);
    std::vector<int> all(inPlace.numMuscles());
    for (int k = 0; k < inPlace.numMuscles(); ++k) all[k] = k;
    for (double a : {1.0, 0.3}) {
        MuscleSweepOptions o;
        o.activation = a;
        o.totals = true;
        o.threads = 1;
        const MuscleSweep x = sweepMuscles(inPlace, comparisonGrid(inPlace), all, o);
        const MuscleSweep y = sweepMuscles(rebuilt, comparisonGrid(rebuilt), all, o);
        expectSameTables(x.muscles, y.muscles, what + ", muscles");
        expectSameTables(x.totals, y.totals, what + ", totals");
    }
    // The Simbody force elements: tendon forces, body forces and mobility forces.
    const Model::Impl& p = inPlace.impl();
    const Model::Impl& q = rebuilt.impl();
    SimTK::State s = p.defaultState, t = q.defaultState;
    for (double knee : {-1.9, -0.9, -0.1}) {
        std::vector<double> pose = inPlace.defaultPose();
        pose[inPlace.coordinateIndex("knee_angle_r")] = knee;
        pose[inPlace.coordinateIndex("hip_flexion_r")] = 0.6;
        p.setCoordinateValues(s, pose);
        q.setCoordinateValues(t, pose);
        p.system.realize(s, SimTK::Stage::Dynamics);
        q.system.realize(t, SimTK::Stage::Dynamics);
        for (int k = 0; k < inPlace.numMuscles(); ++k)
            EXPECT_TRUE(close(p.muscleForces[k]->calcTendonForce(s), q.muscleForces[k]->calcTendonForce(t)))
                << what << ": muscle " << inPlace.muscleName(k);
        const SimTK::Vector& f = p.system.getMobilityForces(s, SimTK::Stage::Dynamics);
        const SimTK::Vector& g = q.system.getMobilityForces(t, SimTK::Stage::Dynamics);
        ASSERT_EQ(f.size(), g.size());
        for (int i = 0; i < f.size(); ++i) EXPECT_TRUE(close(f[i], g[i])) << what << ": mobility force " << i;
        const auto& F = p.system.getRigidBodyForces(s, SimTK::Stage::Dynamics);
        const auto& G = q.system.getRigidBodyForces(t, SimTK::Stage::Dynamics);
        for (int b = 0; b < F.size(); ++b)
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 3; ++j)
                    EXPECT_TRUE(close(F[b][i][j], G[b][i][j])) << what << ": body force " << b;
    }
}

// A workspace made before a change, evaluated after it without a new pose, and
// one of a rebuilt model at the same pose.
void expectWorkspaceFresh(GeometryWorkspace& before, const Model& inPlace, const std::string& what) {
    const Model rebuilt(inPlace.spec(), kForces);
    GeometryWorkspace ws(rebuilt);
    ws.setPose(before.pose());
    const size_t nc = inPlace.coordinates().size();
    std::vector<double> x(nc), y(nc);
    for (int k = 0; k < inPlace.numMuscles(); ++k) {
        EXPECT_TRUE(close(before.lengthAndMomentArms(k, x.data()), ws.lengthAndMomentArms(k, y.data())))
            << what << ": " << inPlace.muscleName(k);
        for (size_t c = 0; c < nc; ++c) EXPECT_TRUE(close(x[c], y[c])) << what << ": " << inPlace.muscleName(k);
    }
}

class ParameterChange : public ::testing::Test {
protected:
    void SetUp() override { model = std::make_unique<Model>(test::delp1990Spec(), kForces); }
    int muscle(const std::string& name) const { return model->findMuscle(name); }
    std::unique_ptr<Model> model;
};

TEST_F(ParameterChange, EachMuscleParameterMatchesARebuild) {
    GeometryWorkspace before(*model);
    std::vector<double> pose = model->defaultPose();
    pose[model->coordinateIndex("knee_angle_r")] = -0.7;
    before.setPose(pose);
    const int soleus = muscle("soleus_r"), vasLat = muscle("vas_lat_r"), recFem = muscle("rect_fem_r");
    setMuscleParameter(*model, soleus, MuscleParameter::TendonSlackLength, 0.29);
    setMuscleParameter(*model, vasLat, MuscleParameter::OptimalFiberLength, 0.092);
    setMuscleParameter(*model, recFem, MuscleParameter::MaxIsometricForce, 911.0);
    setMuscleParameter(*model, recFem, MuscleParameter::PennationAngle, 0.21);
    setMuscleParameter(*model, vasLat, MuscleParameter::MaxContractionVelocity, 8.0);
    setMuscleParameter(*model, vasLat, MuscleParameter::ActivationTimeConstant, 0.02);
    setMuscleParameter(*model, vasLat, MuscleParameter::DeactivationTimeConstant, 0.05);
    EXPECT_EQ(model->spec().muscles[soleus].parameters.at("tendon_slack_length"), 0.29);
    EXPECT_EQ(model->spec().muscles[recFem].parameters.at("pennation_angle"), 0.21);
    EXPECT_EQ(model->spec().muscles[vasLat].parameters.at("activation_time_constant"), 0.02);
    // The force changed: the comparison is not of two unchanged models.
    const Model original(test::delp1990Spec(), kForces);
    GeometryWorkspace ws(*model);
    ws.setPose(pose);
    const double lMT = ws.length(soleus);
    EXPECT_NE(model->muscleModel(soleus).equilibrium(lMT, 1.0).tendonForce,
              original.muscleModel(soleus).equilibrium(lMT, 1.0).tendonForce);
    expectSameAsRebuilt(*model, "muscle parameters");
}

TEST_F(ParameterChange, FixedAndConditionalPathPointsMatchARebuild) {
    GeometryWorkspace before(*model);
    std::vector<double> pose = model->defaultPose();
    pose[model->coordinateIndex("knee_angle_r")] = -1.2;
    before.setPose(pose);
    const double lengthBefore = before.length(muscle("vas_med_r"));
    const int vasMed = muscle("vas_med_r");
    // P3 of vas_med_r is a conditional point; P1 is fixed on the femur; a point
    // on the patella (a driven frame) moves with the knee's coupler splines.
    const MuscleSpec& ms = model->spec().muscles[vasMed];
    int conditional = -1, patella = -1;
    for (size_t i = 0; i < ms.path.size(); ++i) {
        if (ms.path[i].kind == PathPointKind::Conditional && conditional < 0) conditional = static_cast<int>(i);
        if (ms.path[i].segment == "patella_r") patella = static_cast<int>(i);
    }
    ASSERT_GE(conditional, 0);
    ASSERT_GE(patella, 0);
    const Vec3d c = ms.path[conditional].location, f = ms.path[0].location, pt = ms.path[patella].location;
    setPathPointLocation(*model, vasMed, conditional, {c[0] + 0.004, c[1] - 0.003, c[2] + 0.002});
    setPathPointLocation(*model, vasMed, 0, {f[0] - 0.01, f[1], f[2] + 0.005});
    setPathPointLocation(*model, vasMed, patella, {pt[0] + 0.002, pt[1] + 0.001, pt[2]});
    EXPECT_EQ(model->spec().muscles[vasMed].path[0].location[0], f[0] - 0.01);
    EXPECT_NE(before.length(vasMed), lengthBefore);
    expectWorkspaceFresh(before, *model, "path points");
    expectSameAsRebuilt(*model, "path points");
}

TEST_F(ParameterChange, MovingPathPointKnotsMatchARebuild) {
    // Delp 1990 has no moving point: make one (a spline of the knee angle) in
    // both models' spec, then change its knots in place.
    ModelSpec spec = test::delp1990Spec();
    MuscleSpec& bifemsh = *std::find_if(spec.muscles.begin(), spec.muscles.end(),
                                        [](const MuscleSpec& m) { return m.name == "bifemsh_r"; });
    PathPointSpec& p = bifemsh.path.back();
    p.kind = PathPointKind::Moving;
    p.coordinate = "knee_angle_r";
    const std::vector<double> x{-2.1, -1.2, -0.5, 0.0, 0.18};
    for (int k = 0; k < 3; ++k) {
        std::vector<double> y;
        for (double xi : x) y.push_back(p.location[k] + 0.004 * (k + 1) * xi * xi);
        p.moving[k] = FunctionSpec::spline(x, y);
    }
    model = std::make_unique<Model>(spec, kForces);
    GeometryWorkspace before(*model);
    const int m = muscle("bifemsh_r"), point = static_cast<int>(bifemsh.path.size()) - 1;
    FunctionKnots knots{{}, model->spec().muscles[m].path[point].moving[1].y};
    for (double& v : knots.y) v += 0.003;
    knots.y[2] -= 0.006;
    setMovingPathPointKnots(*model, m, point, 1, knots);
    EXPECT_EQ(model->spec().muscles[m].path[point].moving[1].y, knots.y);
    expectWorkspaceFresh(before, *model, "moving point");
    expectSameAsRebuilt(*model, "moving point");
    // The knots' x may move too, if they stay increasing.
    setMovingPathPointKnots(*model, m, point, 0, FunctionKnots{{-2.2, -1.1, -0.6, 0.0, 0.2}, knots.y});
    expectSameAsRebuilt(*model, "moving point x");
}

TEST_F(ParameterChange, JointAndCouplingSplineKnotsMatchARebuild) {
    GeometryWorkspace before(*model);
    std::vector<double> pose = model->defaultPose();
    pose[model->coordinateIndex("knee_angle_r")] = -1.0;
    before.setPose(pose);
    // The knee's tibial translations (a SpatialFunction mobilizer) and the
    // patella's couplers (a driven frame).
    const JointSpec* knee = nullptr;
    for (const auto& j : model->spec().joints)
        if (j.name == "knee_r") knee = &j;
    ASSERT_NE(knee, nullptr);
    int axis = -1;
    for (int k = 3; k < 6 && axis < 0; ++k)
        if (knee->transform[k].function.kind == FunctionKind::Spline) axis = k;
    ASSERT_GE(axis, 0);
    FunctionKnots tibia{{}, knee->transform[axis].function.y};
    for (size_t i = 0; i < tibia.y.size(); ++i) tibia.y[i] += 0.001 * std::sin(1.0 + i);
    setJointFunctionKnots(*model, "knee_r", axis, tibia);
    EXPECT_EQ(model->spec().joints[2].transform[axis].function.y, tibia.y);
    ASSERT_FALSE(model->spec().couplings.empty());
    for (const CouplingSpec& c : std::vector<CouplingSpec>(model->spec().couplings)) {
        const FunctionSpec& f = c.function.kind == FunctionKind::Multiplier ? c.function.inner[0] : c.function;
        FunctionKnots knots{{}, f.y};
        for (size_t i = 0; i < knots.y.size(); ++i) knots.y[i] *= 1.0 + 0.02 * std::cos(0.5 * i);
        setCouplingFunctionKnots(*model, c.name, knots);
    }
    expectWorkspaceFresh(before, *model, "knots");
    expectSameAsRebuilt(*model, "knots");
}

TEST_F(ParameterChange, BadValuesAreRefusedNamingTheElementAndChangeNothing) {
    const int soleus = muscle("soleus_r");
    const double lTs = model->spec().muscles[soleus].parameters.at("tendon_slack_length");
    const auto message = [](const std::function<void()>& f) {
        try {
            f();
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("no ModelError");
    };
    std::string m = message([&] { setMuscleParameter(*model, soleus, MuscleParameter::TendonSlackLength, -0.2); });
    EXPECT_NE(m.find("muscle 'soleus_r'"), std::string::npos) << m;
    EXPECT_NE(m.find("tendon_slack_length must be > 0, got -0.2"), std::string::npos) << m;
    EXPECT_NE(m.find("model.yaml:"), std::string::npos) << m;  // file and line of the parameter
    m = message([&] { setMuscleParameter(*model, soleus, MuscleParameter::MaxIsometricForce, std::nan("")); });
    EXPECT_NE(m.find("max_isometric_force must be finite"), std::string::npos) << m;
    m = message([&] { setMuscleParameter(*model, soleus, MuscleParameter::PennationAngle, 1.6); });
    EXPECT_NE(m.find("pennation_angle must be in [0, 90) degrees"), std::string::npos) << m;
    m = message([&] { setMuscleParameter(*model, soleus, "tendon_slak_length", 0.3); });
    EXPECT_NE(m.find("unknown parameter 'tendon_slak_length'"), std::string::npos) << m;
    m = message([&] { setMuscleParameter(*model, 999, MuscleParameter::TendonSlackLength, 0.3); });
    EXPECT_NE(m.find("muscle index 999 is not in 0..42"), std::string::npos) << m;
    EXPECT_EQ(model->spec().muscles[soleus].parameters.at("tendon_slack_length"), lTs);

    m = message([&] { setPathPointLocation(*model, soleus, 0, {0.0, std::nan(""), 0.0}); });
    EXPECT_NE(m.find("muscle 'soleus_r' point"), std::string::npos) << m;
    EXPECT_NE(m.find("location must be finite"), std::string::npos) << m;
    m = message([&] { setPathPointLocation(*model, soleus, 7, {0.0, 0.0, 0.0}); });
    EXPECT_NE(m.find("path point index 7 is not in 0..1"), std::string::npos) << m;

    const FunctionSpec& coupler = model->spec().couplings.front().function;
    const FunctionSpec& inner = coupler.kind == FunctionKind::Multiplier ? coupler.inner[0] : coupler;
    const std::vector<double> y = inner.y;
    m = message([&] { setCouplingFunctionKnots(*model, model->spec().couplings.front().name, {{}, {1.0, 2.0}}); });
    EXPECT_NE(m.find("coupling '" + model->spec().couplings.front().name + "'"), std::string::npos) << m;
    EXPECT_NE(m.find("has " + std::to_string(y.size()) + " knots, got 2 y values"), std::string::npos) << m;
    std::vector<double> x = inner.x;
    std::swap(x[1], x[2]);
    m = message([&] { setCouplingFunctionKnots(*model, model->spec().couplings.front().name, {x, y}); });
    EXPECT_NE(m.find("x must be strictly increasing"), std::string::npos) << m;
    std::vector<double> bad = y;
    bad[1] = std::nan("");
    m = message([&] { setCouplingFunctionKnots(*model, model->spec().couplings.front().name, {{}, bad}); });
    EXPECT_NE(m.find("y[1] must be finite"), std::string::npos) << m;
    m = message([&] { setJointFunctionKnots(*model, "knee_r", 6, {{}, y}); });
    EXPECT_NE(m.find("joint 'knee_r': axis 6 is not in 0..5"), std::string::npos) << m;
    m = message([&] { setJointFunctionKnots(*model, "no_such_joint", 0, {{}, y}); });
    EXPECT_NE(m.find("joint 'no_such_joint': no such joint"), std::string::npos) << m;
    m = message([&] { setJointFunctionKnots(*model, "hip_r", 0, {{}, y}); });
    EXPECT_NE(m.find("has no knots"), std::string::npos) << m;
    EXPECT_EQ(inner.y, y);
    // Nothing changed: the model still matches one built from the original spec.
    expectSameAsRebuilt(*model, "after refusals");
}

TEST_F(ParameterChange, AMuscleEditOfValuesOnlyIsAppliedInPlace) {
    const int m = muscle("rect_fem_r");
    MuscleSpec edited = model->spec().muscles[m];
    edited.parameters["optimal_fiber_length"] *= 1.1;
    edited.path[1].location[0] += 0.003;
    EXPECT_TRUE(setMuscleInPlace(*model, m, edited));
    EXPECT_EQ(model->spec().muscles[m].path[1].location, edited.path[1].location);
    expectSameAsRebuilt(*model, "muscle edit");
    // A change of structure is not made in place, and changes nothing.
    MuscleSpec renamed = edited;
    renamed.path[1].name = "moved";
    EXPECT_FALSE(setMuscleInPlace(*model, m, renamed));
    MuscleSpec extra = edited;
    extra.parameters["fiber_damping"] = 0.1;
    EXPECT_FALSE(setMuscleInPlace(*model, m, extra));
    EXPECT_EQ(model->spec().muscles[m].path[1].name, edited.path[1].name);
    // Bad values are refused as the readers refuse them.
    MuscleSpec bad = edited;
    bad.parameters["tendon_slack_length"] = 0.0;
    EXPECT_THROW(setMuscleInPlace(*model, m, bad), ModelError);
    EXPECT_EQ(model->spec().muscles[m].parameters.at("tendon_slack_length"),
              edited.parameters.at("tendon_slack_length"));
}

TEST_F(ParameterChange, ParameterVersionGrowsWithEveryChange) {
    const uint64_t v = model->parameterVersion();
    setMuscleParameter(*model, 0, MuscleParameter::MaxIsometricForce, 500.0);
    EXPECT_GT(model->parameterVersion(), v);
}

// Each muscle-model plugin precomputes again in place exactly as its factory
// creates (both tendon variants), and withParameters makes the same.
TEST(MuscleModelParameters, EveryPluginMatchesItsFactory) {
    test::loadBuildPlugins();
    for (const char* name : {"zajac", "thelen2003", "millard2012"}) {
        for (bool rigid : {false, true}) {
            MuscleSpec ms = *test::delp1990Spec().findMuscle("soleus_r");
            ms.model = name;
            ms.curves.clear();
            const MuscleModelFactory& factory = PluginRegistry::instance().muscleModel(name);
            std::unique_ptr<MuscleModel> inPlace = factory.create(ms, rigid);
            ms.parameters["tendon_slack_length"] *= 0.93;
            ms.parameters["optimal_fiber_length"] *= 1.07;
            ms.parameters["max_isometric_force"] *= 1.2;
            ms.parameters["pennation_angle"] = 0.3;
            inPlace->setParameters(ms);
            const std::unique_ptr<MuscleModel> copy = factory.create(ms, !rigid)->withParameters(ms);
            const std::unique_ptr<MuscleModel> fresh = factory.create(ms, rigid);
            EXPECT_EQ(inPlace->rigidTendon(), rigid) << name;
            EXPECT_EQ(copy->rigidTendon(), !rigid) << name;
            const std::unique_ptr<MuscleModel> freshCopy = factory.create(ms, !rigid);
            const double lTs = ms.parameters.at("tendon_slack_length"), l0 = ms.parameters.at("optimal_fiber_length");
            for (double lMT = lTs + 0.3 * l0; lMT < lTs + 1.6 * l0; lMT += 0.05 * l0)
                for (double a : {0.0, 0.4, 1.0}) {
                    const MuscleEquilibrium x = inPlace->equilibrium(lMT, a), y = fresh->equilibrium(lMT, a);
                    EXPECT_EQ(x.tendonForce, y.tendonForce) << name << " lMT " << lMT;
                    EXPECT_EQ(x.fiberLength, y.fiberLength) << name << " lMT " << lMT;
                    EXPECT_EQ(x.pennationAngle, y.pennationAngle) << name;
                    EXPECT_EQ(copy->equilibrium(lMT, a).tendonForce, freshCopy->equilibrium(lMT, a).tendonForce) << name;
                }
            // A refused change leaves the model as it was.
            MuscleSpec bad = ms;
            bad.parameters["optimal_fiber_length"] = -1.0;
            EXPECT_THROW(inPlace->setParameters(bad), ModelError) << name;
            EXPECT_EQ(inPlace->equilibrium(lTs + l0, 1.0).tendonForce, fresh->equilibrium(lTs + l0, 1.0).tendonForce);
        }
    }
}

// A Model built for dynamics chooses a rigid tendon below a ratio lTs/l0: a
// change across it would change the states, so it is refused; one that keeps
// the variant matches a rebuild, the default fiber-length state included.
TEST(DynamicsParameterChange, TendonVariantIsKeptOrTheChangeRefused) {
    ModelOptions o;
    o.dynamics = true;
    o.rigidTendonBelowRatio = 1.0;
    Model model(test::delp1990Spec(), o);
    const int soleus = model.findMuscle("soleus_r");
    const double l0 = model.spec().muscles[soleus].parameters.at("optimal_fiber_length");
    ASSERT_FALSE(model.muscleModel(soleus).rigidTendon());
    EXPECT_THROW(setMuscleParameter(model, soleus, MuscleParameter::TendonSlackLength, 0.5 * l0), ModelError);
    EXPECT_FALSE(model.muscleModel(soleus).rigidTendon());
    setMuscleParameter(model, soleus, MuscleParameter::OptimalFiberLength, 1.1 * l0);
    const Model rebuilt(model.spec(), o);
    const MusculotendonForce& a = *model.impl().muscleForces[soleus];
    const MusculotendonForce& b = *rebuilt.impl().muscleForces[soleus];
    ASSERT_TRUE(a.hasFiberState());
    EXPECT_EQ(a.getFiberLength(model.impl().defaultState), b.getFiberLength(rebuilt.impl().defaultState));
    EXPECT_EQ(model.muscleModel(soleus).fiberDynamics(0.35, 0.04, 0.5).fiberVelocity,
              rebuilt.muscleModel(soleus).fiberDynamics(0.35, 0.04, 0.5).fiberVelocity);
}

}  // namespace
}  // namespace sinew
