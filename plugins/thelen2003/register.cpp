// The thelen2003 plugin: Thelen's (2003) musculotendon model (README.md).
#include <memory>

#include "plugin/registry.h"
#include "thelen2003_muscle.h"

SINEW_PLUGIN_ENTRY {
    sinew::addMuscleModel(registry, "thelen2003", std::make_shared<sinew::thelen2003::Thelen2003Factory>());
}
