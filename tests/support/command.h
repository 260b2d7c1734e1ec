// Running the sinew command line from tests, and small file helpers.
#pragma once

#include <string>

namespace sinew::test {

struct CommandResult {
    int code = -1;
    std::string output;  ///< stdout and stderr
};

/// Runs build/bin/sinew with `args` (a shell word list), with `environment`
/// assignments ("NAME=value ...") in front.
CommandResult sinew(const std::string& args, const std::string& environment = "");

/// A new empty folder under /tmp.
std::string tempDir();
std::string slurp(const std::string& path);
bool exists(const std::string& path);

}  // namespace sinew::test
