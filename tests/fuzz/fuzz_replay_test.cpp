// Replays the fuzz targets' regression inputs (fuzz/regressions/TARGET/: inputs
// that once crashed a reader, minimized), committed seeds (fuzz/seeds/TARGET/)
// and the shipped models and plans (and the reference .osim models when present)
// through the same target functions libFuzzer runs (fuzz/*_fuzzer.cpp), in the
// ordinary build: each must be read or refused with the reader's own error,
// never crash or escape as another exception. A file NAME.expect next to an
// input holds text its error message must contain.
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_support.h"

namespace sinew::fuzz {
Outcome target_yaml_model(const uint8_t* data, size_t size);
Outcome target_surgery_plan(const uint8_t* data, size_t size);
Outcome target_osim(const uint8_t* data, size_t size);
Outcome target_urdf(const uint8_t* data, size_t size);
Outcome target_motion(const uint8_t* data, size_t size);
Outcome target_server_json(const uint8_t* data, size_t size);
}  // namespace sinew::fuzz

namespace {

using Target = sinew::fuzz::Outcome (*)(const uint8_t*, size_t);

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The inputs of fuzz/<kind>/<target>/, without the .expect files.
std::vector<std::string> inputsIn(const std::string& kind, const std::string& target) {
    std::vector<std::string> out;
    const std::string folder = std::string(SINEW_FUZZ_SOURCE_DIR) + "/" + kind + "/" + target;
    if (DIR* d = ::opendir(folder.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name[0] != '.' && !endsWith(name, ".expect") && name != "README.md") out.push_back(folder + "/" + name);
        }
        ::closedir(d);
    }
    return out;
}

const char* kindName(sinew::fuzz::Outcome::Kind kind) {
    switch (kind) {
    case sinew::fuzz::Outcome::Accepted: return "accepted";
    case sinew::fuzz::Outcome::Rejected: return "rejected";
    case sinew::fuzz::Outcome::OtherError: return "another exception";
    case sinew::fuzz::Outcome::Unclean: return "an unclean error";
    }
    return "?";
}

// The files of `folder` whose names end in `suffix`.
std::vector<std::string> filesIn(const std::string& folder, const std::string& suffix) {
    std::vector<std::string> out;
    if (DIR* d = ::opendir(folder.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name[0] != '.' && endsWith(name, suffix)) out.push_back(folder + "/" + name);
        }
        ::closedir(d);
    }
    return out;
}

// What tools/fuzz also seeds a target with: the shipped models and plans.
std::vector<std::string> shippedInputs(const std::string& target) {
    const std::string models = SINEW_FUZZ_MODELS_DIR;
    std::vector<std::string> out;
    auto add = [&](const std::vector<std::string>& files) { out.insert(out.end(), files.begin(), files.end()); };
    for (const char* model : {"delp1990", "urdf_leg"}) {
        if (target == "yaml_model") add(filesIn(models + "/" + model, "model.yaml"));
        if (target == "surgery_plan") add(filesIn(models + "/" + model + "/surgeries", ".yaml"));
        if (target == "urdf") add(filesIn(models + "/" + model, ".urdf"));
    }
    return out;
}

// The reference models (some use what Sinew does not read: they need only not crash).
std::vector<std::string> referenceInputs(const std::string& target) {
    if (target != "osim") return {};
    return filesIn(std::string(SINEW_FUZZ_REFERENCE_DIR) + "/osim-models", ".osim");
}

// Returns the number of inputs replayed.
size_t replay(const std::string& target, Target run) {
    size_t count = 0;
    for (const char* kind : {"regressions", "seeds", "shipped", "reference"}) {
        const std::string k = kind;
        const auto inputs = k == "shipped" ? shippedInputs(target) : k == "reference" ? referenceInputs(target) : inputsIn(kind, target);
        for (const auto& path : inputs) {
            SCOPED_TRACE(path);
            const std::string input = readAll(path);
            const auto outcome = run(reinterpret_cast<const uint8_t*>(input.data()), input.size());
            ++count;
            EXPECT_TRUE(outcome.kind == sinew::fuzz::Outcome::Accepted || outcome.kind == sinew::fuzz::Outcome::Rejected)
                << kindName(outcome.kind) << ": " << outcome.message;
            if (outcome.kind == sinew::fuzz::Outcome::Rejected) {
                EXPECT_FALSE(outcome.message.empty());
            }
            // The shipped models and plans are meant to read.
            if (k == "shipped") {
                EXPECT_EQ(outcome.kind, sinew::fuzz::Outcome::Accepted) << outcome.message;
            }
            const std::string expect = readAll(path + ".expect");
            if (!expect.empty()) {
                const std::string wanted = expect.substr(0, expect.find_last_not_of("\n") + 1);
                EXPECT_EQ(outcome.kind, sinew::fuzz::Outcome::Rejected) << outcome.message;
                EXPECT_NE(outcome.message.find(wanted), std::string::npos)
                    << "message: " << outcome.message << "\nexpected to contain: " << wanted;
            }
        }
    }
    return count;
}

}  // namespace

// Targets with no regression and no committed seed yet replay nothing: say so.
#define SINEW_REPLAY_TEST(target)                                                               \
    TEST(FuzzReplay, target) {                                                                  \
        if (replay(#target, &sinew::fuzz::target_##target) == 0)                                \
            GTEST_SKIP() << "no input for " #target " (for osim: ../shared/reference is absent)";   \
    }

SINEW_REPLAY_TEST(yaml_model)
SINEW_REPLAY_TEST(surgery_plan)
SINEW_REPLAY_TEST(osim)
SINEW_REPLAY_TEST(urdf)
SINEW_REPLAY_TEST(motion)
SINEW_REPLAY_TEST(server_json)
