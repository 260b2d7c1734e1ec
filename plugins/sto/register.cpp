// The sto plugin: a table writer for OpenSim storage (.sto) files.
#include "sto_writer.h"

SINEW_PLUGIN_ENTRY {
    sinew::PluginEntry e;
    e.name = "sto";
    e.kind = sinew::PluginKind::Writer;
    e.description = "OpenSim storage files, one per quantity (MuscleAnalysis layout)";
    e.extensions = {".sto"};
    e.writer = std::make_shared<sinew::StoWriter>();
    registry.add(std::move(e));
}
