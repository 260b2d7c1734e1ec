#pragma once

#include <string>

#include "plugin/registry.h"

namespace sinew {

/// Line plots drawn by gnuplot (run as a child process; the script and the data
/// go to its standard input). `.svg` uses gnuplot's svg terminal, `.png` its
/// pngcairo terminal (png where gnuplot was built without cairo); 900 x 600.
/// One curve per distinct value of the series column, in x order, plus the sum
/// over series at each x when requested; a legend right of the plot; a grid.
///
/// The program is `gnuplot` on the PATH, or the environment variable
/// SINEW_GNUPLOT when set.
class GnuplotPlotWriter final : public PlotWriter {
public:
    /// Writes `path` atomically (gnuplot draws to a temporary file that is then renamed).
    /// @throws PluginError naming the file for an unknown or text x/y column, an unknown
    /// series column, an empty table, an extension other than .svg/.png, a missing
    /// gnuplot, or a gnuplot failure (with its messages); nothing is left behind.
    void plot(const Table& table, const PlotRequest& request, const std::string& path) const override;
};

}  // namespace sinew
