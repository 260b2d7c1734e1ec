// What every subcommand shares: loading a model, reporting errors.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "analysis/parallel.h"
#include "model/model.h"
#include "motion/motion_file.h"
#include "plugin/registry.h"

namespace sinew {

/// Exit codes: 0 success, 1 model or input error, 2 usage error.
enum ExitCode { kExitOk = 0, kExitInputError = 1, kExitUsageError = 2 };

/// Where every command's warnings go: stderr, as "warning: FILE:LINE: ELEMENT:
/// MESSAGE" (DiagnosticPolicy's default). Readers get it through ModelSource
/// and readMotion; a command's own warnings use warn().
const DiagnosticPolicy& commandDiagnostics();
/// A warning of the command itself, about no file: "warning: MESSAGE".
void warn(const std::string& message);

/// How a command reads its model: import options and an optional muscle overlay.
struct ModelSource {
    ImportOptions import;
    std::string overlay;   ///< a muscle overlay file (`--muscles overlay.yaml`), or ""
};

/// Adds `--floating-base` to a command that loads a model.
void addImportOptions(CLI::App* command, ModelSource& source);

/// Refuses a value that is not a finite number (`nan`, `inf`, `1e999`, which
/// CLI11 reads as doubles) as a usage error. Every floating-point option of
/// every subcommand is added through addNumberOption, which applies it;
/// tests/integration/cli_options_test.cpp checks that none is missed.
const CLI::Validator& finiteNumber();

/// Refuses a compound value (COORD=VALUE, COORD=FROM:TO:STEP, TARGET=U, 5%,
/// FROM:TO) any of whose numbers after the first '=' is not finite, as a usage
/// error. Applied to every option whose value carries numbers in text.
const CLI::Validator& finiteNumbersIn();

/// Adds a floating-point option that takes only finite numbers (finiteNumber).
CLI::Option* addNumberOption(CLI::App* command, const std::string& name, double& value,
                             const std::string& description);

/// The rule for `--muscles VALUE`: VALUE is a muscle overlay file when it ends
/// in .yaml or .yml and names an existing file; otherwise it selects muscles
/// by name, group:NAME or all.
bool isMuscleOverlay(const std::string& value);

/// Resolves and reads a model (see resolveModelPath), then adds the overlay.
ModelSpec loadModelSpec(const std::string& argument, const ModelSource& source = {});

/// Resolves, reads and builds a model (see resolveModelPath). With
/// `needMeshes` (commands that show or list them), warns on stderr about
/// meshes that are not found.
std::unique_ptr<Model> loadModel(const std::string& argument, ModelOptions options = {}, bool needMeshes = false,
                                 const ModelSource& source = {});

/// Reads a motion file (readMotionFile), its warnings to commandDiagnostics().
MotionTable readMotion(const std::string& path);

/// Refuses, before any work is done, outputs that cannot be written: a folder
/// that does not exist or is not writable, a path that is a folder, two outputs
/// that are the same file, or an output that is one of the inputs. Empty paths
/// are skipped. Throws ModelError naming the path.
void checkOutputPaths(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs = {});

/// Refuses, before any work is done, an output folder (--out DIR) that does not
/// exist and cannot be made with its missing parents (OutputSet::createFolder):
/// its nearest existing ancestor is not a folder or not writable. Nothing when
/// `folder` exists. Throws ModelError naming the path.
void checkOutputFolderCanBeMade(const std::string& folder);

/// A progress bar on stderr, only on a terminal and once the work has taken
/// more than a second; `unit` names what is counted ("poses").
ProgressCallback progressBar(const char* unit);

/// Registers every subcommand below on `app` (what main() runs).
void addCommands(CLI::App& app, std::function<int()>& run);

/// Each subcommand registers itself and sets the function run when chosen.
void addInfoCommand(CLI::App& app, std::function<int()>& run);
void addSweepCommand(CLI::App& app, std::function<int()>& run);
void addSensitivityCommand(CLI::App& app, std::function<int()>& run);
void addSurgeryCommand(CLI::App& app, std::function<int()>& run);
void addConvertCommand(CLI::App& app, std::function<int()>& run);
void addSimulateCommand(CLI::App& app, std::function<int()>& run);
void addAnalyzeCommand(CLI::App& app, std::function<int()>& run);
void addIkCommand(CLI::App& app, std::function<int()>& run);
void addServeCommand(CLI::App& app, std::function<int()>& run);
void addIdCommand(CLI::App& app, std::function<int()>& run);
void addScaleCommand(CLI::App& app, std::function<int()>& run);

}  // namespace sinew
