// The list of subcommands, in the order `sinew --help` shows them.
#include "common.h"

namespace sinew {

void addCommands(CLI::App& app, std::function<int()>& run) {
    addInfoCommand(app, run);
    addSweepCommand(app, run);
    addSensitivityCommand(app, run);
    addSurgeryCommand(app, run);
    addConvertCommand(app, run);
    addSimulateCommand(app, run);
    addAnalyzeCommand(app, run);
    addIkCommand(app, run);
    addIdCommand(app, run);
    addServeCommand(app, run);
    addScaleCommand(app, run);
}

}  // namespace sinew
