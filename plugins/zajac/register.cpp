// The zajac plugin: Zajac's (1989) Hill-type musculotendon model (README.md).
#include <memory>

#include "plugin/registry.h"
#include "zajac_muscle.h"

SINEW_PLUGIN_ENTRY {
    auto factory = std::make_shared<sinew::zajac::ZajacFactory>();
    sinew::PluginEntry entry;
    entry.name = "zajac";
    entry.kind = sinew::PluginKind::MuscleModel;
    entry.description = factory->description();
    entry.muscleModel = factory;
    registry.add(std::move(entry));
}
