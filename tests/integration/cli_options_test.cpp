// Every numeric option of every subcommand refuses values that are not finite
// numbers (nan, inf, an overflowing 1e999) as a usage error. The command line
// is built in process, as main() builds it, and each option is classified by
// what it does with "abc": an option that cannot convert it takes numbers, and
// must then refuse the non-finite ones too. So an option added later without
// the check fails here without being listed.
#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "common.h"

namespace {

enum class Outcome { Accepted, UsageOfValue, OtherError };

// Parses `sinew SUBCOMMAND OPTION VALUE` (required arguments left out: CLI11
// converts and checks values before it looks for missing ones).
Outcome parse(const std::string& subcommand, const std::string& option, const std::string& value,
              std::string& message) {
    CLI::App app{"sinew", "sinew"};
    std::vector<std::string> pluginPath;
    app.add_option("--plugin-path", pluginPath);
    std::function<int()> run;
    sinew::addCommands(app, run);
    std::vector<std::string> args = {"sinew", subcommand, option, value};
    if (subcommand.empty()) args.erase(args.begin() + 1);
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ConversionError& e) {
        message = e.what();
        return Outcome::UsageOfValue;
    } catch (const CLI::ValidationError& e) {
        message = e.what();
        return Outcome::UsageOfValue;
    } catch (const CLI::ParseError& e) {
        message = e.what();
        return Outcome::OtherError;  // a required argument is missing
    }
    return Outcome::Accepted;
}

TEST(CliOptions, EveryNumericOptionRefusesNonFiniteValues) {
    CLI::App app{"sinew", "sinew"};
    std::function<int()> run;
    sinew::addCommands(app, run);
    std::set<std::string> numeric;
    for (const CLI::App* command : app.get_subcommands({})) {
        const std::string name = command->get_name();
        for (const CLI::Option* option : command->get_options()) {
            if (option->get_positional() || option->get_type_size_max() == 0 || option->get_lnames().empty())
                continue;  // positionals (model and plan paths), flags, --help
            const std::string flag = "--" + option->get_lnames().front();
            std::string message;
            if (parse(name, flag, "abc", message) != Outcome::UsageOfValue) continue;  // takes text
            numeric.insert(name + " " + flag);
            // A plain number is taken (1 for counts, 0.5 for fractions such as --change).
            EXPECT_TRUE(parse(name, flag, "1", message) != Outcome::UsageOfValue ||
                        parse(name, flag, "0.5", message) != Outcome::UsageOfValue)
                << name << " " << flag << " refuses 1 and 0.5: " << message;
            for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999"})
                EXPECT_EQ(parse(name, flag, bad, message), Outcome::UsageOfValue)
                    << "sinew " << name << " " << flag << " " << bad << " is accepted";
        }
    }
    // The classification found the options it must (so the loop above is not empty).
    for (const char* expected : {"simulate --duration", "simulate --accuracy", "simulate --report-interval",
                                 "simulate --max-wall-time", "simulate --rigid-below", "sweep --activation",
                                 "analyze --activation", "surgery --activation", "sweep --threads", "serve --port"})
        EXPECT_TRUE(numeric.count(expected)) << expected << " was not found to be numeric";
}

// Options whose value carries numbers in text (COORD=VALUE, COORD=FROM:TO:STEP,
// TARGET=U, 5%, FROM:TO) refuse a non-finite number in any place at parse time,
// as a usage error, and still take a well-formed value.
TEST(CliOptions, CompoundValuesRefuseNonFiniteNumbers) {
    struct Case {
        const char *subcommand, *option, *good;
        std::vector<std::string> bad;
    };
    const std::vector<Case> cases = {
        {"sweep", "--set", "hip_flexion_r=10", {"hip_flexion_r=nan", "hip_flexion_r=inf", "hip_flexion_r=1e999"}},
        {"sweep", "--vary", "knee_angle_r=-90:0:5", {"knee_angle_r=nan:0:5", "knee_angle_r=-90:inf:5",
                                                    "knee_angle_r=-90:0:NaN", "knee_angle_r=1,2,inf"}},
        {"surgery", "--set", "hip_flexion_r=10", {"hip_flexion_r=-inf"}},
        {"surgery", "--vary", "knee_angle_r=-90:0:5", {"knee_angle_r=-90:0:nan"}},
        {"sensitivity", "--change", "5%", {"nan%", "inf%", "nan", "-infinity"}},
        {"sensitivity", "--set", "knee_angle_r=-20", {"knee_angle_r=nan"}},
        {"sensitivity", "--range", "-30:20", {"nan:20", "-30:inf"}},
        {"simulate", "--excite", "all=0.3", {"all=nan", "soleus_r=inf"}},
        {"simulate", "--set", "knee_angle_r=-20", {"knee_angle_r=nan"}},
        {"simulate", "--speed", "knee_angle_r=1", {"knee_angle_r=1e999"}},
        {"ik", "--weight", "R.Heel=5", {"R.Heel=nan", "R.Heel=inf"}},
    };
    for (const Case& c : cases) {
        std::string message;
        EXPECT_NE(parse(c.subcommand, c.option, c.good, message), Outcome::UsageOfValue)
            << c.subcommand << " " << c.option << " " << c.good << ": " << message;
        for (const std::string& bad : c.bad) {
            ASSERT_EQ(parse(c.subcommand, c.option, bad, message), Outcome::UsageOfValue)
                << "sinew " << c.subcommand << " " << c.option << " " << bad << " is accepted";
            EXPECT_NE(message.find(c.option), std::string::npos) << message;
            EXPECT_NE(message.find("expected finite numbers"), std::string::npos) << message;
        }
    }
    // A name before '=' is not a number, even when it reads as one.
    std::string message;
    EXPECT_NE(parse("sweep", "--set", "inf=10", message), Outcome::UsageOfValue) << message;
}

TEST(CliOptions, TheMessageNamesTheOptionAndTheValue) {
    std::string message;
    ASSERT_EQ(parse("simulate", "--rigid-below", "nan", message), Outcome::UsageOfValue);
    EXPECT_NE(message.find("--rigid-below"), std::string::npos) << message;
    EXPECT_NE(message.find("expected a finite number, got 'nan'"), std::string::npos) << message;
}

}  // namespace
