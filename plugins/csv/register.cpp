// The csv plugin: a table writer for .csv files.
#include "csv_writer.h"

SINEW_PLUGIN_ENTRY {
    sinew::PluginEntry e;
    e.name = "csv";
    e.kind = sinew::PluginKind::Writer;
    e.description = "comma-separated values, one header line";
    e.extensions = {".csv"};
    e.writer = std::make_shared<sinew::CsvWriter>();
    registry.add(std::move(e));
}
