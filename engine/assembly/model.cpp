// The assembly of a Model: the skeleton (engine/model) with the paths
// (engine/path) and muscles (engine/muscle) attached to it. It sits above
// engine/plugin only because a Model built without a MuscleModelLookup takes
// the loaded plugins' muscle models; the steps themselves get the lookup.
#include <algorithm>

#include "actuator/actuator_forces.h"
#include "assembly/path_point_events.h"
#include "model/dynamics_elements.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/musculotendon_path.h"
#include "plugin/registry.h"
#include "spec/argument_check.h"
#include "spec/model_error.h"
#include "spec/validate.h"

namespace sinew {

namespace {

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

// The muscle models of the loaded plugins: a Model's when its options name none.
const MuscleModelFactory& registeredMuscleModel(const std::string& name) {
    return PluginRegistry::instance().muscleModel(name);
}

// Binds every muscle's points and wraps to the skeleton's bodies and finds the
// coordinates each muscle spans.
void attachPaths(Model::Impl& m) { compileMusculotendonPaths(m); }

// The force model of one muscle: its own rigid-tendon variant when asked or
// (for dynamics) when its tendon is too short to matter.
std::unique_ptr<MuscleModel> createMuscleModel(const MuscleSpec& ms, const ModelOptions& options,
                                               const MuscleModelLookup& findModel) {
    const MuscleModelFactory* factory = nullptr;
    try {
        factory = &findModel(ms.model);
    } catch (const ModelError&) {
        throw;
    } catch (const std::exception& e) {
        throw ModelError(ms.where, quoted("muscle", ms.name), e.what());
    }
    const bool shortTendon =
        options.dynamics && ms.parameter("tendon_slack_length", 0.0) <
                                options.rigidTendonBelowRatio * ms.parameter("optimal_fiber_length", 0.0);
    std::unique_ptr<MuscleModel> model = factory->create(ms, options.rigidTendon || ms.rigidTendon || shortTendon);
    if (options.dynamics && !model->supportsDynamics())
        throw ModelError(ms.where, quoted("muscle", ms.name), "muscle model '" + ms.model + "' has no forward dynamics");
    return model;
}

// Each muscle's force element. Statically one element per muscle; for
// dynamics one element evaluates them all, over poses found once.
void attachMuscles(Model::Impl& m, const ModelOptions& options, const MuscleModelLookup& findModel) {
    std::vector<std::unique_ptr<MusculotendonForce>> dynamicMuscles;
    for (size_t i = 0; i < m.spec.muscles.size(); ++i) {
        m.muscleModels.push_back(createMuscleModel(m.spec.muscles[i], options, findModel));
        const MuscleModel& model = *m.muscleModels.back();
        const int muscle = static_cast<int>(i);
        if (options.dynamics) {
            dynamicMuscles.push_back(std::make_unique<MusculotendonForce>(
                m, muscle, model, m.forces, true, i < options.excitations.size() ? options.excitations[i] : nullptr));
            m.muscleForces.push_back(dynamicMuscles.back().get());
            continue;
        }
        auto* force = new MusculotendonForce(m, muscle, model, m.forces);
        m.muscleForces.push_back(force);
        m.muscleForceIndex.push_back(SimTK::Force::Custom(m.forces, force).getForceIndex());
    }
    if (!dynamicMuscles.empty()) {
        const SimTK::ForceIndex set =
            SimTK::Force::Custom(m.forces, new MusculotendonForceSet(m, m.forces, std::move(dynamicMuscles)))
                .getForceIndex();
        m.muscleForceIndex.assign(m.muscleForces.size(), set);
    }
}

}  // namespace

Model::Model(ModelSpec spec, ModelOptions options) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.spec = std::move(spec);
    m.options = options;
    validateModelSpec(m.spec);
    buildSkeleton(m, options.dynamics);
    attachPaths(m);
    if (options.muscleForces || options.dynamics)
        attachMuscles(m, options, options.muscleModelFactory ? options.muscleModelFactory : MuscleModelLookup(registeredMuscleModel));
    if (options.dynamics) {
        addDynamicsElements(m, options);
        m.actuatorForces = addActuatorForces(m);
        addPathPointEvents(m);
    }
    closeTopology(m);
}

Model::~Model() = default;

int Model::numMuscles() const { return static_cast<int>(impl_->paths.size()); }
const std::string& Model::muscleName(int i) const {
    checkArgumentIndex("muscle", i, impl_->paths.size());
    return impl_->paths[i].muscle;
}

int Model::findMuscle(const std::string& name) const {
    auto it = impl_->muscleByName.find(name);
    return it == impl_->muscleByName.end() ? -1 : it->second;
}

std::vector<int> Model::selectMuscles(const std::string& list) const {
    std::vector<char> chosen(numMuscles(), 0);
    size_t start = 0;
    while (start <= list.size()) {
        size_t comma = list.find(',', start);
        if (comma == std::string::npos) comma = list.size();
        std::string item = list.substr(start, comma - start);
        while (!item.empty() && item.front() == ' ') item.erase(item.begin());
        while (!item.empty() && item.back() == ' ') item.pop_back();
        start = comma + 1;
        if (item.empty()) continue;
        if (item == "all") {
            std::fill(chosen.begin(), chosen.end(), 1);
        } else if (item.rfind("group:", 0) == 0) {
            const std::string g = item.substr(6);
            const MuscleGroupSpec* group = nullptr;
            for (const auto& gs : impl_->spec.groups)
                if (gs.name == g) group = &gs;
            if (!group) {
                std::string known;
                for (const auto& gs : impl_->spec.groups) known += (known.empty() ? "" : ", ") + gs.name;
                throw ModelError(SourceLocation{}, quoted("group", g),
                                 "no such muscle group (known: " + (known.empty() ? "none" : known) + ")");
            }
            for (const auto& mn : group->muscles) chosen[findMuscle(mn)] = 1;
        } else {
            const int i = findMuscle(item);
            if (i < 0) throw ModelError(SourceLocation{}, quoted("muscle", item), "no such muscle in the model");
            chosen[i] = 1;
        }
    }
    std::vector<int> out;
    for (int i = 0; i < numMuscles(); ++i)
        if (chosen[i]) out.push_back(i);
    if (out.empty()) throw ModelError(SourceLocation{}, "", "the muscle selection '" + list + "' is empty");
    return out;
}

const std::vector<int>& Model::spannedCoordinates(int muscle) const {
    checkArgumentIndex("muscle", muscle, impl_->spanned.size());
    return impl_->spanned[muscle];
}

bool Model::hasMuscleForces() const { return !impl_->muscleModels.empty() || impl_->spec.muscles.empty(); }

const MuscleModel& Model::muscleModel(int muscle) const {
    if (impl_->muscleModels.empty()) throw std::logic_error("Model built without ModelOptions::muscleForces");
    checkArgumentIndex("muscle", muscle, impl_->muscleModels.size());
    return *impl_->muscleModels[muscle];
}

}  // namespace sinew
