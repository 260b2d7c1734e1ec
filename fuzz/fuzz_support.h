// What every fuzz target shares (fuzz/README.md).
//
// A target is a function from bytes to an Outcome that never lets an
// exception out. The same function runs under libFuzzer (fuzz_main.cpp, clang
// with ASan and UBSan) and in the ordinary test build, where
// tests/fuzz/fuzz_replay_test.cpp replays fuzz/regressions/<target>/ through it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace sinew::fuzz {

/// How a reader answered one input.
struct Outcome {
    enum Kind {
        Accepted,     ///< read (and, where the target does more, applied) without error
        Rejected,     ///< the reader's own error: ModelError, PluginError or HttpError, with a message
        OtherError,   ///< another std::exception escaped the reader (its message is likely unhelpful)
        Unclean,      ///< an exception with an empty message, or one not derived from std::exception
    };
    Kind kind = Accepted;
    std::string message;  ///< what() of the exception, "" when accepted
};

/// Runs `read`, turning what it throws into an Outcome.
Outcome run(const std::function<void()>& read);

/// Loads the plugins of the build this target belongs to, once.
void loadPlugins();

/// A per-process scratch folder holding links to the shipped models' files
/// (leg.urdf, muscles.yaml, ...), so that an input's `skeleton:` and
/// `include:` can name real files. Created once; removed at exit.
const std::string& scratchFolder();

/// Writes `data` to scratchFolder()/`name` (replacing it) and returns the path.
std::string writeScratchFile(const std::string& name, const uint8_t* data, size_t size);

/// The path of a shipped model file, models/<relative>.
std::string shippedModelFile(const std::string& relative);

}  // namespace sinew::fuzz

/// Each target file defines its entry with this: `SINEW_FUZZ_TARGET(yaml_model) { ... return outcome; }`
/// declares sinew::fuzz::target_yaml_model(const uint8_t* data, size_t size) and its one-time setup.
#define SINEW_FUZZ_TARGET(name) \
    namespace sinew::fuzz { Outcome target_##name(const uint8_t* data, size_t size); } \
    sinew::fuzz::Outcome sinew::fuzz::target_##name(const uint8_t* data, size_t size)
