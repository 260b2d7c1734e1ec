// The millard2012 plugin: Millard et al.'s (2013) musculotendon model (README.md).
#include <memory>

#include "millard2012_muscle.h"
#include "plugin/registry.h"

SINEW_PLUGIN_ENTRY {
    sinew::addMuscleModel(registry, "millard2012", std::make_shared<sinew::millard2012::Millard2012Factory>());
}
