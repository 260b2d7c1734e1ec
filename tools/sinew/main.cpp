// sinew: the command line. One file per subcommand; this one dispatches and
// turns exceptions into messages and exit codes (library code never exits).
#include <iostream>

#include "common.h"
#include "plugin/registry.h"
#include "spec/model_error.h"

int main(int argc, char** argv) {
    using namespace sinew;
    CLI::App app{"Sinew: musculoskeletal models on Simbody (Delp et al. 1990 and after)", "sinew"};
    app.set_version_flag("--version", std::string("sinew ") + SINEW_VERSION);
    app.require_subcommand(1);
    std::vector<std::string> pluginPath;
    app.add_option("--plugin-path", pluginPath, "extra folder(s) to search for plugins")->type_name("DIR");

    std::function<int()> run;
    addCommands(app, run);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return kExitUsageError;
    }
    // Bad input is a ModelError (or PluginError: a plugin that cannot load);
    // std::invalid_argument is a defect of a caller, and a std::runtime_error a
    // failure of the system (a disk full): all reach the user as "error: ..."
    // with exit 1 (docs/architecture.md, "Diagnostics and errors").
    try {
        loadDefaultPlugins(pluginPath);
        return run();
    } catch (const ModelError& e) {
        std::cerr << "error: " << e.what() << '\n';
        return kExitInputError;
    } catch (const PluginError& e) {
        std::cerr << "error: " << e.what() << '\n';
        return kExitInputError;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << '\n';
        return kExitInputError;
    }
}
