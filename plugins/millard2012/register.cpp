// The millard2012 plugin: Millard et al.'s (2013) musculotendon model (README.md).
#include <memory>

#include "millard2012_muscle.h"
#include "plugin/registry.h"

SINEW_PLUGIN_ENTRY {
    auto factory = std::make_shared<sinew::millard2012::Millard2012Factory>();
    sinew::PluginEntry entry;
    entry.name = "millard2012";
    entry.kind = sinew::PluginKind::MuscleModel;
    entry.description = factory->description();
    entry.muscleModel = factory;
    registry.add(std::move(entry));
}
