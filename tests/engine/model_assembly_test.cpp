// The assembly of a Model (engine/assembly/model.cpp): muscle models come from
// the lookup ModelOptions::muscleModelFactory passes in, and only a Model built
// without one takes the plugin registry's.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "model/model.h"
#include "muscle/muscle_model.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "test_models.h"

namespace sinew::test {
namespace {

// A muscle whose tendon force is its max_isometric_force at any length.
class ConstantTension final : public MuscleModel {
public:
    explicit ConstantTension(double force) : force_(force) {}
    MuscleEquilibrium equilibrium(double, double) const override {
        MuscleEquilibrium e;
        e.tendonForce = force_;
        return e;
    }
    bool rigidTendon() const override { return true; }

private:
    double force_;
};

class ConstantTensionFactory final : public MuscleModelFactory {
public:
    std::string description() const override { return "constant tension (test)"; }
    std::unique_ptr<MuscleModel> create(const MuscleSpec& m, bool) const override {
        return std::make_unique<ConstantTension>(m.parameter("max_isometric_force", 0.0));
    }
};

ModelSpec armWithModel(const std::string& model) {
    ModelSpec spec = mimicArmModel();
    for (size_t i = 0; i < spec.muscles.size(); ++i) {
        spec.muscles[i].model = model;
        spec.muscles[i].where = {"arm.yaml", 10 + static_cast<int>(i)};
        spec.muscles[i].parameters["max_isometric_force"] = 100.0 * (i + 1);
    }
    return spec;
}

TEST(ModelAssembly, MuscleModelsComeFromTheLookupTheOptionsPass) {
    ASSERT_EQ(PluginRegistry::instance().find(PluginKind::MuscleModel, "constant_tension"), nullptr);
    const ConstantTensionFactory factory;
    std::vector<std::string> asked;
    ModelOptions options;
    options.muscleForces = true;
    options.muscleModelFactory = [&](const std::string& name) -> const MuscleModelFactory& {
        asked.push_back(name);
        return factory;
    };
    const Model model(armWithModel("constant_tension"), options);
    ASSERT_TRUE(model.hasMuscleForces());
    EXPECT_EQ(asked, std::vector<std::string>(3, "constant_tension"));
    for (int m = 0; m < model.numMuscles(); ++m)
        EXPECT_EQ(model.muscleModel(m).equilibrium(0.3, 1.0).tendonForce, 100.0 * (m + 1)) << model.muscleName(m);
}

TEST(ModelAssembly, AMuscleModelTheLookupDoesNotKnowNamesFileLineAndMuscle) {
    ModelOptions options;
    options.muscleForces = true;
    options.muscleModelFactory = [](const std::string& name) -> const MuscleModelFactory& {
        throw std::out_of_range("no muscle model '" + name + "' (known: constant_tension)");
    };
    try {
        const Model model(armWithModel("hill_type"), options);
        FAIL() << "built a model whose muscle model is unknown";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("arm.yaml:10: muscle 'over_finger': no muscle model 'hill_type' "
                                             "(known: constant_tension)"),
                  std::string::npos)
            << e.what();
    }
}

TEST(ModelAssembly, WithoutMuscleForcesNoLookupIsAsked) {
    ModelOptions options;
    options.muscleModelFactory = [](const std::string&) -> const MuscleModelFactory& {
        throw std::logic_error("asked for a muscle model without muscleForces");
    };
    const Model model(armWithModel("hill_type"), options);
    EXPECT_EQ(model.numMuscles(), 3);
    EXPECT_FALSE(model.hasMuscleForces());
}

}  // namespace
}  // namespace sinew::test
