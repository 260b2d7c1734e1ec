#include "muscle/muscle_model.h"

#include <stdexcept>

namespace sinew {

namespace {
[[noreturn]] void noDynamics() {
    throw std::logic_error("this muscle model has no forward dynamics (MuscleModel::supportsDynamics() is false)");
}
}  // namespace

double MuscleModel::activationRate(double, double) const { noDynamics(); }
MuscleDynamics MuscleModel::fiberDynamics(double, double, double) const { noDynamics(); }
MuscleDynamics MuscleModel::rigidTendonDynamics(double, double, double) const { noDynamics(); }

}  // namespace sinew
