// The musculotendon force element: the generalized forces it produces
// (Jacobian transpose of its body forces, plus its mobility forces for moving
// and patella-driven points) must equal the moment arms times the tendon force.
// A linear-spring muscle model (T = k (lMT - l0)), registered here, stands in
// for the Zajac plugin so the check covers the force element alone.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"
#include "plugin/registry.h"
#include "support/plugins.h"
#include "test_models.h"

namespace sinew::test {
namespace {

class Spring final : public MuscleModel {
public:
    MuscleEquilibrium equilibrium(double lMT, double a) const override {
        MuscleEquilibrium e;
        e.tendonForce = (1000.0 + 2000.0 * a) * std::max(0.0, lMT - 0.05);
        return e;
    }
    bool rigidTendon() const override { return true; }
};

class SpringFactory final : public MuscleModelFactory {
public:
    std::string description() const override { return "linear spring (test)"; }
    std::unique_ptr<MuscleModel> create(const MuscleSpec&, bool) const override { return std::make_unique<Spring>(); }
};

void registerSpring() {
    if (PluginRegistry::instance().find(PluginKind::MuscleModel, "test_spring")) return;
    PluginEntry e;
    e.name = "test_spring";
    e.kind = PluginKind::MuscleModel;
    e.muscleModel = std::make_shared<SpringFactory>();
    PluginRegistry::instance().add(e);
}

// Max relative difference between the force elements' generalized forces and
// T x r, over random poses and activations; and the largest moment compared.
std::pair<double, double> compareGeneralizedForces(const Model& model, int trials, uint32_t seed) {
    const Model::Impl& m = model.impl();
    GeometryWorkspace ws(model);
    std::mt19937 rng(seed);
    const size_t nc = model.coordinates().size();
    std::vector<double> arms(nc);
    double worst = 0, largest = 0;
    for (int trial = 0; trial < trials; ++trial) {
        std::vector<double> q(nc);
        for (size_t c = 0; c < nc; ++c)
            q[c] = std::uniform_real_distribution<double>(model.coordinates()[c].rangeMin,
                                                          model.coordinates()[c].rangeMax)(rng);
        const double a = std::uniform_real_distribution<double>(0, 1)(rng);
        ws.setPose(q);
        SimTK::State s = m.defaultState;
        for (size_t c = 0; c < nc; ++c) s.updQ()[m.qIndex[c]] = q[c];
        for (int k = 0; k < model.numMuscles(); ++k) m.muscleForces[k]->setActivation(s, a);
        m.system.realize(s, SimTK::Stage::Position);
        for (int k = 0; k < model.numMuscles(); ++k) {
            SimTK::Vector_<SimTK::SpatialVec> bodyForces(m.matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0)));
            SimTK::Vector_<SimTK::Vec3> particles;
            SimTK::Vector mobility(s.getNU(), 0.0);
            m.muscleForces[k]->calcForce(s, bodyForces, particles, mobility);
            SimTK::Vector generalized;
            m.matter.multiplyBySystemJacobianTranspose(s, bodyForces, generalized);
            generalized += mobility;
            const double L = ws.lengthAndMomentArms(k, arms.data());
            const double T = model.muscleModel(k).equilibrium(L, a).tendonForce;
            EXPECT_DOUBLE_EQ(m.muscleForces[k]->calcTendonForce(s), T);
            for (size_t c = 0; c < nc; ++c) {
                const double expected = T * arms[c];
                const double got = generalized[m.uIndex[c]];
                worst = std::max(worst, std::abs(got - expected) / std::max(1.0, std::abs(expected)));
                largest = std::max(largest, std::abs(expected));
            }
        }
    }
    return {worst, largest};
}

TEST(MusculotendonForce, GeneralizedForcesAreMomentArmsTimesTendonForce) {
    registerSpring();
    ModelSpec spec = coupledKneeModel();
    for (auto& m : spec.muscles) m.model = "test_spring";
    Model model(spec, ModelOptions{true, false});
    const auto [worst, largest] = compareGeneralizedForces(model, 50, 5);
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(largest, 10.0);  // moments of tens of N m were compared
}

TEST(MusculotendonForce, Delp1990WithZajacMuscles) {
    loadBuildPlugins();
    Model model(readModelFile(shippedModel("delp1990")), ModelOptions{true, false});
    const auto [worst, largest] = compareGeneralizedForces(model, 30, 1990);
    std::printf("delp1990: max relative |J^T F - T r| = %.3g, largest moment %.1f N m\n", worst, largest);
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(largest, 50.0);
}

TEST(MusculotendonForce, ActivationLivesInTheState) {
    registerSpring();
    ModelSpec spec = coupledKneeModel();
    for (auto& mm : spec.muscles) mm.model = "test_spring";
    Model model(spec, ModelOptions{true, false});
    SimTK::State s = model.impl().defaultState;
    EXPECT_EQ(model.impl().muscleForces[0]->getActivation(s), 1.0);
    model.impl().muscleForces[0]->setActivation(s, 0.25);
    EXPECT_EQ(model.impl().muscleForces[0]->getActivation(s), 0.25);
    EXPECT_EQ(model.impl().muscleForces[0]->getActivation(model.impl().defaultState), 1.0);
}

TEST(MusculotendonForce, UnknownMuscleModelIsAModelError) {
    registerSpring();
    ModelSpec spec = coupledKneeModel();
    for (auto& mm : spec.muscles) mm.model = "test_spring";
    spec.muscles[1].model = "no_such_model";
    try {
        Model model(spec, ModelOptions{true, false});
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("muscle 'ham': no muscle model named 'no_such_model'"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace sinew::test
