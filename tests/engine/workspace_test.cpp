// The Workspace (muscle/workspace.h) and its path part, the GeometryWorkspace:
// - every public entry checks its argument sizes and indices, naming both sizes
//   (as Pinocchio's PINOCCHIO_CHECK_ARGUMENT_SIZE), instead of reading out of bounds;
// - evaluations share no hidden scratch: two workspaces (or two States of the
//   force elements) used in turn give what each gives alone;
// - simulate() on one Model and Workspace runs different simulations one
//   after another, each with the results of a fresh build (simulate(spec, ...)),
//   and refuses what the Model was not built for.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "muscle/workspace.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

// The message of the std::invalid_argument that `f` throws, or "" (failing the test).
template <class F>
std::string invalidArgument(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "another exception: " << e.what();
        return "";
    }
    ADD_FAILURE() << "no exception";
    return "";
}

const Model& delp1990Static() {
    static const Model model(delp1990Spec(), ModelOptions{true, false, false, 0.0, {}, {}});
    return model;
}

std::vector<double> randomPose(const Model& model, std::mt19937& rng) {
    std::vector<double> q = model.defaultPose();
    for (size_t c = 0; c < q.size(); ++c)
        if (!model.coordinates()[c].locked)
            q[c] = std::uniform_real_distribution<double>(model.coordinates()[c].rangeMin,
                                                          model.coordinates()[c].rangeMax)(rng);
    return q;
}

// ---------------------------------------------------------------------------
// Argument checks.

TEST(WorkspaceArguments, APoseOfTheWrongLengthNamesBothSizes) {
    const Model& model = delp1990Static();
    const size_t nc = model.coordinates().size();
    Workspace ws(model);
    const std::vector<double> shortPose(nc - 1, 0.0), longPose(nc + 3, 0.0);
    const std::string expected = "expected " + std::to_string(nc) + " values";
    for (const std::string& message :
         {invalidArgument([&] { ws.setPose(shortPose); }), invalidArgument([&] { ws.setPose(longPose); }),
          invalidArgument([&] { ws.setPose(longPose.data(), longPose.size()); }),
          invalidArgument([&] { ws.geometry().setPose(shortPose); })}) {
        EXPECT_NE(message.find("pose"), std::string::npos) << message;
        EXPECT_NE(message.find(expected), std::string::npos) << message;
    }
    EXPECT_NE(invalidArgument([&] { ws.setPose(shortPose); }).find("got " + std::to_string(nc - 1)),
              std::string::npos);
    EXPECT_NE(invalidArgument([&] { ws.setPose(longPose); }).find("got " + std::to_string(nc + 3)), std::string::npos);
    // The workspace keeps its pose after a refused one.
    EXPECT_EQ(ws.pose(), model.defaultPose());
}

TEST(WorkspaceArguments, SetCoordinateValuesRefusesAPoseOfTheWrongLength) {
    const Model& model = delp1990Static();
    const Model::Impl& m = model.impl();
    SimTK::State s = m.defaultState;
    const std::vector<double> wrong(model.coordinates().size() + 1, 0.0);
    const std::string message = invalidArgument([&] { m.setCoordinateValues(s, wrong); });
    EXPECT_NE(message.find("expected " + std::to_string(model.coordinates().size())), std::string::npos) << message;
    EXPECT_NE(message.find("got " + std::to_string(wrong.size())), std::string::npos) << message;
}

TEST(WorkspaceArguments, MomentArmOutputsOfTheWrongSizeAreRefused) {
    const Model& model = delp1990Static();
    const size_t nc = model.coordinates().size();
    Workspace ws(model);
    std::vector<double> arms(nc - 2);
    const std::string message = invalidArgument([&] { ws.lengthAndMomentArms(0, arms.data(), arms.size()); });
    EXPECT_NE(message.find("moment arms: expected " + std::to_string(nc) + " values"), std::string::npos) << message;
    EXPECT_NE(message.find("got " + std::to_string(nc - 2)), std::string::npos) << message;
    invalidArgument([&] { ws.geometry().lengthAndMomentArms(0, arms.data(), arms.size()); });
    // The vector overload sizes its output, and agrees with the pointer overloads.
    std::vector<double> resized(1), exact(nc), unchecked(nc);
    const double L = ws.lengthAndMomentArms(3, resized);
    EXPECT_EQ(resized.size(), nc);
    EXPECT_EQ(ws.lengthAndMomentArms(3, exact.data(), exact.size()), L);
    EXPECT_EQ(ws.geometry().lengthAndMomentArms(3, unchecked.data()), L);
    EXPECT_EQ(resized, exact);
    EXPECT_EQ(resized, unchecked);
    std::vector<double> J(5);
    std::array<double, 3> p{};
    EXPECT_NE(invalidArgument([&] { ws.geometry().stationJacobian("femur_r", {0, 0, 0}, p, J.data(), J.size()); })
                  .find("expected " + std::to_string(3 * nc)),
              std::string::npos);
}

TEST(WorkspaceArguments, MuscleIndicesOutOfRangeAreRefused) {
    const Model& model = delp1990Static();
    const int nm = model.numMuscles();
    Workspace ws(model);
    std::vector<double> arms;
    for (int bad : {-1, nm, nm + 100}) {
        const std::string message = invalidArgument([&] { ws.length(bad); });
        EXPECT_NE(message.find("muscle index " + std::to_string(bad)), std::string::npos) << message;
        EXPECT_NE(message.find("the model has " + std::to_string(nm)), std::string::npos) << message;
        invalidArgument([&] { ws.lengthAndMomentArms(bad, arms); });
        invalidArgument([&] { ws.activePointsInGround(bad); });
        invalidArgument([&] { ws.muscleEquilibrium(bad, 0.5); });
        invalidArgument([&] { ws.geometry().length(bad); });
    }
}

TEST(WorkspaceArguments, ModelsMuscleQueriesRefuseIndicesOutOfRange) {
    const Model& model = delp1990Static();
    const int nm = model.numMuscles();
    for (int bad : {-1, nm}) {
        for (const std::string& message :
             {invalidArgument([&] { model.muscleName(bad); }), invalidArgument([&] { model.spannedCoordinates(bad); }),
              invalidArgument([&] { model.muscleModel(bad); })}) {
            EXPECT_NE(message.find("muscle index " + std::to_string(bad)), std::string::npos) << message;
            EXPECT_NE(message.find("the model has " + std::to_string(nm)), std::string::npos) << message;
        }
    }
    // checkPose is about user data (a pose from a file or a request): a ModelError with both sizes.
    try {
        model.checkPose(std::vector<double>(3, 0.0));
        ADD_FAILURE() << "a pose of 3 values was accepted";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("a pose needs " + std::to_string(model.coordinates().size()) +
                                             " coordinate values, got 3"),
                  std::string::npos)
            << e.what();
    }
}

TEST(WorkspaceArguments, UnknownLandmarksAndSegmentsAreNamed) {
    const Model& model = delp1990Static();
    Workspace ws(model);
    std::array<double, 3> p{};
    std::array<double, 9> R{};
    std::vector<double> J;
    EXPECT_EQ(ws.findLandmark("no_such_landmark"), -1);
    EXPECT_GE(ws.findLandmark("tibial_tuberosity_r"), 0);
    EXPECT_NE(invalidArgument([&] { ws.landmarkPosition("no_such_landmark"); }).find("'no_such_landmark'"),
              std::string::npos);
    invalidArgument([&] { ws.landmarkJacobian("no_such_landmark", p, J); });
    EXPECT_NE(invalidArgument([&] { ws.stationJacobian("no_such_segment", {0, 0, 0}, p, J); }).find("'no_such_segment'"),
              std::string::npos);
    invalidArgument([&] { ws.geometry().segmentPose("no_such_segment", R, p); });
}

// ---------------------------------------------------------------------------
// No hidden shared scratch.

TEST(Workspace, InterleavedWorkspacesGiveWhatEachGivesAlone) {
    const Model& model = delp1990Static();
    std::mt19937 rng(17);
    const std::vector<double> qa = randomPose(model, rng), qb = randomPose(model, rng);
    const int nm = model.numMuscles();
    // Alone.
    std::vector<std::vector<double>> alone(2 * nm);
    std::vector<double> lengthAlone(2 * nm);
    {
        Workspace w(model);
        for (int side = 0; side < 2; ++side) {
            w.setPose(side ? qb : qa);
            for (int k = 0; k < nm; ++k) lengthAlone[side * nm + k] = w.lengthAndMomentArms(k, alone[side * nm + k]);
        }
    }
    // In turn, muscle by muscle, in opposite orders.
    Workspace a(model), b(model);
    a.setPose(qa);
    b.setPose(qb);
    std::vector<double> arms;
    for (int k = 0; k < nm; ++k) {
        EXPECT_EQ(a.lengthAndMomentArms(k, arms), lengthAlone[k]);
        EXPECT_EQ(arms, alone[k]);
        const int kb = nm - 1 - k;
        EXPECT_EQ(b.lengthAndMomentArms(kb, arms), lengthAlone[nm + kb]);
        EXPECT_EQ(arms, alone[nm + kb]);
    }
}

TEST(Workspace, MuscleEquilibriumIsTheMuscleModelsAtThePathLength) {
    const Model& model = delp1990Static();
    Workspace ws(model);
    std::mt19937 rng(2);
    ws.setPose(randomPose(model, rng));
    for (int k = 0; k < model.numMuscles(); ++k) {
        const MuscleEquilibrium e = ws.muscleEquilibrium(k, 0.6);
        const MuscleEquilibrium expected = model.muscleModel(k).equilibrium(ws.length(k), 0.6);
        EXPECT_EQ(e.tendonForce, expected.tendonForce) << model.muscleName(k);
        EXPECT_EQ(e.fiberLength, expected.fiberLength) << model.muscleName(k);
    }
    const Model kinematic(delp1990Spec());
    Workspace noForces(kinematic);
    EXPECT_THROW(noForces.muscleEquilibrium(0, 0.5), std::logic_error);
}

// The static force elements keep their scratch in each State: tendon forces
// of two States evaluated in turn are those of each alone.
TEST(Workspace, ForceElementScratchLivesInTheState) {
    const Model& model = delp1990Static();
    const Model::Impl& m = model.impl();
    std::mt19937 rng(23);
    SimTK::State a = m.defaultState, b = m.defaultState;
    m.setCoordinateValues(a, randomPose(model, rng));
    m.setCoordinateValues(b, randomPose(model, rng));
    m.system.realize(a, SimTK::Stage::Position);
    m.system.realize(b, SimTK::Stage::Position);
    std::vector<double> Ta, Tb;
    for (int k = 0; k < model.numMuscles(); ++k) Ta.push_back(m.muscleForces[k]->calcTendonForce(a));
    for (int k = 0; k < model.numMuscles(); ++k) Tb.push_back(m.muscleForces[k]->calcTendonForce(b));
    for (int k = 0; k < model.numMuscles(); ++k) {
        EXPECT_EQ(m.muscleForces[k]->calcTendonForce(b), Tb[k]);
        EXPECT_EQ(m.muscleForces[k]->calcTendonForce(a), Ta[k]);
    }
    // And the lengths are the geometry's.
    Workspace ws(model);
    std::vector<double> q(model.coordinates().size());
    for (size_t c = 0; c < q.size(); ++c) q[c] = a.getQ()[m.qIndex[c]];
    ws.setPose(q);
    for (int k = 0; k < model.numMuscles(); ++k) EXPECT_EQ(m.muscleForces[k]->calcLength(a), ws.length(k));
}

// ---------------------------------------------------------------------------
// simulate() on an existing Model and Workspace.

// delp1990's right leg with a few muscles, for short runs.
ModelSpec smallLeg() {
    ModelSpec spec = delp1990Spec();
    std::vector<MuscleSpec> kept;
    for (const auto& m : spec.muscles)
        if (m.name == "rect_fem_r" || m.name == "vas_int_r" || m.name == "med_gas_r" || m.name == "soleus_r" ||
            m.name == "tib_ant_r" || m.name == "glut_max2_r")
            kept.push_back(m);
    spec.muscles = kept;
    spec.groups.clear();
    return spec;
}

void expectSameTable(const Table& a, const Table& b, const char* what) {
    ASSERT_EQ(a.numRows(), b.numRows()) << what;
    ASSERT_EQ(a.numColumns(), b.numColumns()) << what;
    for (size_t r = 0; r < a.numRows(); ++r)
        for (size_t c = 0; c < a.numColumns(); ++c)
            ASSERT_EQ(a.number(r, c), b.number(r, c)) << what << " row " << r << " column " << a.column(c).name;
}

void expectSameResult(const SimulationResult& a, const SimulationResult& b) {
    EXPECT_EQ(a.completed, b.completed);
    EXPECT_EQ(a.failure, b.failure);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.numRows, b.numRows);
    expectSameTable(a.states, b.states, "states");
    expectSameTable(a.muscles, b.muscles, "muscles");
    expectSameTable(a.moments, b.moments, "moments");
    expectSameTable(a.prescribedForces, b.prescribedForces, "prescribed forces");
}

TEST(WorkspaceSimulation, TwoRunsOnOneModelAndWorkspaceEqualTwoFreshBuilds) {
    const ModelSpec spec = smallLeg();
    SimulationOptions first;
    first.duration = 0.05;
    first.reportInterval = 0.01;
    for (const auto& m : spec.muscles) first.excitations[m.name] = parseExcitation("step:0.1:0.8@0.02");
    first.initialValues["knee_angle_r"] = -0.6;
    SimulationOptions second = first;  // same build-time choices, other per-run inputs
    second.excitations.clear();
    second.excitations["soleus_r"] = parseExcitation("sin:0.5:0.4:10");
    second.excitations["tib_ant_r"] = parseExcitation("0.9");
    second.initialValues = {{"hip_flexion_r", 0.4}};
    second.initialSpeeds = {{"ankle_angle_r", 1.0}};
    second.integrator = IntegratorKind::Rosenbrock;
    second.reportInterval = 0.005;

    const SimulationResult freshFirst = simulate(spec, first), freshSecond = simulate(spec, second);
    ASSERT_TRUE(freshFirst.completed) << freshFirst.failure;
    ASSERT_TRUE(freshSecond.completed) << freshSecond.failure;

    const Model model(spec, simulationModelOptions(first));
    Workspace ws(model);
    const SimulationResult a = simulate(model, ws, first);
    const SimulationResult b = simulate(model, ws, second);
    const SimulationResult c = simulate(model, ws, first);  // after another run: the same again
    expectSameResult(a, freshFirst);
    expectSameResult(b, freshSecond);
    expectSameResult(c, freshFirst);
    // The runs differ (the test could not pass with one run's rows for both).
    EXPECT_NE(a.muscles.number(3, a.muscles.findColumn("soleus_r.excitation")),
              b.muscles.number(3, b.muscles.findColumn("soleus_r.excitation")));
}

// q(t) = mean + 0.4 sin(2 pi 3 t) (rad).
class KneeSwing final : public ScalarFunction {
public:
    explicit KneeSwing(double mean) : mean_(mean) {}
    double value(double t) const override { return mean_ + 0.4 * std::sin(6 * M_PI * t); }
    double derivative(double t, int order) const override {
        return 0.4 * std::pow(6 * M_PI, order) * std::sin(6 * M_PI * t + order * M_PI / 2);
    }

private:
    double mean_;
};

TEST(WorkspaceSimulation, PrescribedRunsOnAModelBuiltForThem) {
    const ModelSpec spec = smallLeg();
    SimulationOptions o;
    o.duration = 0.04;
    o.reportInterval = 0.01;
    o.rigidTendon = true;
    o.prescribed["knee_angle_r"] = std::make_shared<KneeSwing>(-0.8);
    o.excitations["vas_int_r"] = parseExcitation("0.5");
    const SimulationResult fresh = simulate(spec, o);
    ASSERT_TRUE(fresh.completed) << fresh.failure;
    const Model model(spec, simulationModelOptions(o));
    Workspace ws(model);
    expectSameResult(simulate(model, ws, o), fresh);
    SimulationOptions other = o;
    other.excitations = {{"soleus_r", parseExcitation("0.7")}};
    expectSameResult(simulate(model, ws, other), simulate(spec, other));

    // What stays build-time is refused when it differs.
    SimulationOptions otherMotion = o;
    otherMotion.prescribed["knee_angle_r"] = std::make_shared<KneeSwing>(-0.7);
    EXPECT_NE(invalidArgument([&] { simulate(model, ws, otherMotion); }).find("prescribed motion of 'knee_angle_r'"),
              std::string::npos);
    SimulationOptions otherSet = o;
    otherSet.prescribed.clear();
    EXPECT_NE(invalidArgument([&] { simulate(model, ws, otherSet); }).find("knee_angle_r"), std::string::npos);
    SimulationOptions compliant = o;
    compliant.rigidTendon = false;
    compliant.rigidTendonBelowRatio = 0.0;
    SimulationOptions rigid = o;
    const Model compliantModel(spec, simulationModelOptions(compliant));
    Workspace cw(compliantModel);
    EXPECT_NE(invalidArgument([&] { simulate(compliantModel, cw, rigid); }).find("tendon"), std::string::npos);
}

TEST(WorkspaceSimulation, RefusesAStaticModelOrAnotherModelsWorkspace) {
    const ModelSpec spec = smallLeg();
    SimulationOptions o;
    o.duration = 0.01;
    const Model kinematic(spec, ModelOptions{true, false, false, 0.0, {}, {}});
    Workspace ws(kinematic);
    EXPECT_NE(invalidArgument([&] { simulate(kinematic, ws, o); }).find("not built for dynamics"), std::string::npos);
    const Model dynamic(spec, simulationModelOptions(o));
    EXPECT_NE(invalidArgument([&] { simulate(dynamic, ws, o); }).find("another Model"), std::string::npos);
    Workspace own(dynamic);
    SimulationOptions unknown = o;
    unknown.excitations["no_such_muscle"] = parseExcitation("0.5");
    EXPECT_THROW(simulate(dynamic, own, unknown), ModelError);
}

}  // namespace
}  // namespace sinew::test
