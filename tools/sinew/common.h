// What every subcommand shares: loading a model, reporting errors.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "model/model.h"

namespace sinew {

/// Exit codes: 0 success, 1 model or input error, 2 usage error.
enum ExitCode { kExitOk = 0, kExitInputError = 1, kExitUsageError = 2 };

/// Resolves, reads and builds a model (see resolveModelPath). With
/// `needMeshes` (commands that show or list them), warns on stderr about
/// meshes that are not found.
std::unique_ptr<Model> loadModel(const std::string& argument, ModelOptions options = {}, bool needMeshes = false);

/// Refuses, before any work is done, outputs that cannot be written: a folder
/// that does not exist or is not writable, a path that is a folder, two outputs
/// that are the same file, or an output that is one of the inputs. Empty paths
/// are skipped. Throws ModelError naming the path.
void checkOutputPaths(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs = {});

/// Each subcommand registers itself and sets the function run when chosen.
void addInfoCommand(CLI::App& app, std::function<int()>& run);
void addSweepCommand(CLI::App& app, std::function<int()>& run);
void addSensitivityCommand(CLI::App& app, std::function<int()>& run);
void addSurgeryCommand(CLI::App& app, std::function<int()>& run);
void addAnalyzeCommand(CLI::App& app, std::function<int()>& run);

}  // namespace sinew
