#include "muscle/muscle_model.h"

#include <stdexcept>

namespace sinew {

namespace {
[[noreturn]] void noDynamics() {
    throw std::logic_error("this muscle model has no forward dynamics (MuscleModel::supportsDynamics() is false)");
}
}  // namespace

namespace {
[[noreturn]] void noParameterChange() {
    throw std::logic_error("this muscle model cannot change its parameters in place (MuscleModel::setParameters)");
}
}  // namespace

void MuscleModel::setParameters(const MuscleSpec&) { noParameterChange(); }
std::unique_ptr<MuscleModel> MuscleModel::withParameters(const MuscleSpec&) const { noParameterChange(); }

double MuscleModel::activationRate(double, double) const { noDynamics(); }
MuscleDynamics MuscleModel::fiberDynamics(double, double, double) const { noDynamics(); }
MuscleDynamics MuscleModel::rigidTendonDynamics(double, double, double) const { noDynamics(); }

}  // namespace sinew
