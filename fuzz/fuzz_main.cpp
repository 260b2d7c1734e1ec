// libFuzzer's entry points for one target, chosen by SINEW_FUZZ_TARGET_NAME
// (fuzz/CMakeLists.txt compiles this file once per target).
//
// A reader's own error (ModelError, PluginError, HttpError) is the answer we
// want for bad input. An exception with an empty message, or one not derived
// from std::exception, aborts: libFuzzer keeps the input as a crash. Any other
// std::exception (a yaml-cpp or std::stoi error escaping the reader) is a
// message without file and line: each distinct one is printed once and its
// input saved in $SINEW_FUZZ_FINDINGS/other-HASH (when set); with SINEW_FUZZ_STRICT=1 it
// aborts too.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include "fuzz_support.h"

#define SINEW_FUZZ_JOIN2(a, b) a##b
#define SINEW_FUZZ_JOIN(a, b) SINEW_FUZZ_JOIN2(a, b)
#define SINEW_FUZZ_ENTRY SINEW_FUZZ_JOIN(sinew::fuzz::target_, SINEW_FUZZ_TARGET_NAME)

namespace sinew::fuzz {
Outcome SINEW_FUZZ_JOIN(target_, SINEW_FUZZ_TARGET_NAME)(const uint8_t* data, size_t size);
}

namespace {

// The message with its digits dropped: the same defect at another line is not new.
std::string shapeOf(const std::string& message) {
    std::string out;
    for (char c : message.substr(0, 300))
        if (c < '0' || c > '9') out += c;
    return out;
}

void reportOtherError(const sinew::fuzz::Outcome& outcome, const uint8_t* data, size_t size) {
    static std::set<std::string> seen;
    if (!seen.insert(shapeOf(outcome.message)).second) return;
    std::fprintf(stderr, "\n==sinew-fuzz== other exception #%zu: %s\n", seen.size(), outcome.message.substr(0, 500).c_str());
    if (const char* dir = std::getenv("SINEW_FUZZ_FINDINGS")) {
        // Named by the message's shape: in fork mode every job is a new process with its own `seen`.
        char name[32];
        std::snprintf(name, sizeof name, "other-%016zx", std::hash<std::string>{}(shapeOf(outcome.message)));
        const std::string path = std::string(dir) + "/" + name;
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        std::ofstream(path + ".txt") << outcome.message << "\n";
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // Load the plugins (and make the scratch folder) before fuzzing starts, so
    // that libFuzzer counts the plugins' coverage from the first input on.
    static const uint8_t nothing = 0;
    SINEW_FUZZ_ENTRY(&nothing, 0);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const sinew::fuzz::Outcome outcome = SINEW_FUZZ_ENTRY(data, size);
    switch (outcome.kind) {
    case sinew::fuzz::Outcome::Accepted:
    case sinew::fuzz::Outcome::Rejected: break;
    case sinew::fuzz::Outcome::OtherError:
        reportOtherError(outcome, data, size);
        if (const char* strict = std::getenv("SINEW_FUZZ_STRICT"); strict && std::string(strict) == "1") std::abort();
        break;
    case sinew::fuzz::Outcome::Unclean:
        std::fprintf(stderr, "==sinew-fuzz== unclean error: %s\n", outcome.message.c_str());
        std::abort();
    }
    return 0;
}
