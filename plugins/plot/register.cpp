// The plot plugin: a plot writer for .svg and .png files, drawn by gnuplot.
#include "gnuplot_plot_writer.h"

SINEW_PLUGIN_ENTRY {
    sinew::PluginEntry e;
    e.name = "plot";
    e.kind = sinew::PluginKind::Writer;
    e.description = "line plots (.svg, .png) drawn by gnuplot";
    e.extensions = {".svg", ".png"};
    e.plotter = std::make_shared<sinew::GnuplotPlotWriter>();
    registry.add(std::move(e));
}
