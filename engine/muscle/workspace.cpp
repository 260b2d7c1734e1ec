#include "muscle/workspace.h"

#include <stdexcept>

#include "model/model.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/musculotendon_path.h"
#include "spec/argument_check.h"

namespace sinew {

Workspace::Workspace(const Model& model)
    : model_(model), geometry_(model), jacobianScratch_(3 * model.coordinates().size()),
      muscleScratch_(std::make_unique<MuscleScratch>()) {}
Workspace::~Workspace() = default;

const Model& Workspace::model() const { return model_; }

void Workspace::setPose(const std::vector<double>& pose) { geometry_.setPose(pose); }
void Workspace::setPose(const double* pose, size_t size) { geometry_.setPose(pose, size); }
const std::vector<double>& Workspace::pose() const { return geometry_.pose(); }

double Workspace::length(int muscle) { return geometry_.length(muscle); }

double Workspace::lengthAndMomentArms(int muscle, std::vector<double>& momentArms) {
    return geometry_.lengthAndMomentArms(muscle, momentArms);
}

double Workspace::lengthAndMomentArms(int muscle, double* momentArms, size_t size) {
    return geometry_.lengthAndMomentArms(muscle, momentArms, size);
}

std::vector<std::array<double, 3>> Workspace::activePointsInGround(int muscle, std::vector<int>* pathIndices) {
    return geometry_.activePointsInGround(muscle, pathIndices);
}

MuscleEquilibrium Workspace::muscleEquilibrium(int muscle, double activation) {
    // Model's muscle queries are the assembly's, a floor above: read Impl.
    const Model::Impl& m = model_.impl();
    checkArgumentIndex("muscle", muscle, m.paths.size());
    if (m.muscleModels.empty()) throw std::logic_error("Model built without ModelOptions::muscleForces");
    const MuscleModel& mm = *m.muscleModels[muscle];
    return mm.equilibrium(geometry_.length(muscle), activation);
}

int Workspace::findLandmark(const std::string& name) const { return geometry_.findLandmark(name); }

std::array<double, 3> Workspace::landmarkPosition(const std::string& name) {
    std::array<double, 3> p;
    std::vector<double>& J = jacobianScratch_;
    J.resize(3 * model_.coordinates().size());
    geometry_.landmarkJacobian(name, p, J.data(), J.size());
    return p;
}

void Workspace::landmarkJacobian(const std::string& name, std::array<double, 3>& p_G, std::vector<double>& J) {
    J.resize(3 * model_.coordinates().size());
    geometry_.landmarkJacobian(name, p_G, J.data(), J.size());
}

void Workspace::stationJacobian(const std::string& segment, const std::array<double, 3>& p_S,
                                std::array<double, 3>& p_G, std::vector<double>& J) {
    J.resize(3 * model_.coordinates().size());
    geometry_.stationJacobian(segment, p_S, p_G, J.data(), J.size());
}

int Workspace::findMarker(const std::string& name) const { return geometry_.findMarker(name); }

void Workspace::markerPositions(const std::vector<int>& markers, std::vector<double>& p_G) {
    p_G.resize(3 * markers.size());
    geometry_.markerPositions(markers.data(), markers.size(), p_G.data());
}

void Workspace::markerJacobians(const std::vector<int>& markers, std::vector<double>& p_G,
                                std::vector<double>& J) {
    p_G.resize(3 * markers.size());
    J.resize(3 * markers.size() * model_.coordinates().size());
    geometry_.markerJacobians(markers.data(), markers.size(), p_G.data(), J.data());
}

GeometryWorkspace& Workspace::geometry() { return geometry_; }
SimTK::State& Workspace::updState() { return geometry_.updState(); }
const SimTK::State& Workspace::getState() const { return geometry_.getState(); }
MuscleScratch& Workspace::muscleScratch() { return *muscleScratch_; }

}  // namespace sinew
