// The thelen2003 plugin: Thelen's (2003) musculotendon model (README.md).
#include <memory>

#include "plugin/registry.h"
#include "thelen2003_muscle.h"

SINEW_PLUGIN_ENTRY {
    auto factory = std::make_shared<sinew::thelen2003::Thelen2003Factory>();
    sinew::PluginEntry entry;
    entry.name = "thelen2003";
    entry.kind = sinew::PluginKind::MuscleModel;
    entry.description = factory->description();
    entry.muscleModel = factory;
    registry.add(std::move(entry));
}
