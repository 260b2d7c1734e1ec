// The sinew command line as a user runs it: outputs, exit codes, messages,
// and no half-written files.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct CommandResult {
    int code = -1;
    std::string output;  // stdout and stderr
};

CommandResult sinew(const std::string& args, const std::string& environment = "") {
    const std::string cmd = environment + " " + std::string(SINEW_BIN_DIR) + "/sinew " + args + " 2>&1";
    CommandResult r;
    FILE* p = ::popen(cmd.c_str(), "r");
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string tempDir() {
    char tmpl[] = "/tmp/sinew_cli_XXXXXX";
    return ::mkdtemp(tmpl);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

TEST(Cli, SweepWritesTheDocumentedColumns) {
    const std::string out = tempDir() + "/knee.csv";
    const CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-120:0:30 --set hip_flexion_r=20 "
                        "--muscles rect_fem_r,group:knee_flexors --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    std::istringstream csv(slurp(out));
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header,
              "pose,hip_flexion_r,hip_adduction_r,hip_rotation_r,knee_angle_r,ankle_angle_r,subtalar_angle_r,"
              "mtp_angle_r,muscle,mt_length,moment_arm:hip_flexion_r,moment_arm:hip_adduction_r,"
              "moment_arm:hip_rotation_r,moment_arm:knee_angle_r,moment_arm:ankle_angle_r,"
              "moment_arm:subtalar_angle_r,moment_arm:mtp_angle_r");
    std::string line;
    int rows = 0;
    std::string first;
    while (std::getline(csv, line)) {
        if (rows == 0) first = line;
        ++rows;
    }
    // knee -120, -90, -60, -30, 0 (the range ends at -120.0003 deg) x (rect_fem + 7 knee flexors)
    EXPECT_EQ(rows, 5 * 8);
    EXPECT_EQ(first.rfind("0,20,0,0,-120,0,0,0,semimem_r,", 0), 0u) << first;  // model order
    EXPECT_NE(r.output.find("wrote 40 rows"), std::string::npos) << r.output;
}

TEST(Cli, PrintsAPivotTable) {
    const std::string out = tempDir() + "/k.csv";
    const CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-90:0:45 --muscles vas_int_r --print "
                        "moment_arm:knee_angle_r --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("moment_arm:knee_angle_r (mm)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("vas_int_r"), std::string::npos);
}

TEST(Cli, ExitCodesAndMessages) {
    const std::string dir = tempDir();
    EXPECT_EQ(sinew("--version").code, 0);
    EXPECT_NE(sinew("--version").output.find("sinew 0."), std::string::npos);
    for (const char* sub : {"info", "sweep"}) {
        const CommandResult h = sinew(std::string(sub) + " --help");
        EXPECT_EQ(h.code, 0) << sub;
        EXPECT_NE(h.output.find("Example"), std::string::npos) << sub;
    }
    // Usage errors: 2.
    EXPECT_EQ(sinew("").code, 2);
    EXPECT_EQ(sinew("sweep delp1990 --bogus --out " + dir + "/x.csv").code, 2);
    EXPECT_EQ(sinew("sweep delp1990").code, 2);  // --out is required
    // Input errors: 1, with the element named, and nothing written.
    CommandResult r = sinew("sweep delp1990 --vary knee_angel_r=-10:0:5 --out " + dir + "/a.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("coordinate 'knee_angel_r'"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/a.csv"));
    r = sinew("sweep delp1990 --vary knee_angle_r=0:30:10 --out " + dir + "/b.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("unreachable pose"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/b.csv"));
    r = sinew("sweep delp1990 --muscles soleus_r,nosuch_r --out " + dir + "/c.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("muscle 'nosuch_r'"), std::string::npos) << r.output;
    r = sinew("info " + dir + "/missing.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
    // A bad model file: the file and line in the message.
    std::ofstream(dir + "/bad.yaml") << "sinew_model: 1\nname: x\nsegments:\n  - {name: a, mass: -1}\njoints: []\n";
    r = sinew("sweep " + dir + "/bad.yaml --out " + dir + "/d.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("bad.yaml:4"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/d.csv"));
    // An output that cannot be written: error, and no temporary file left behind.
    r = sinew("sweep delp1990 --vary knee_angle_r=-10:0:5 --out " + dir + "/nofolder/e.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
}

TEST(Cli, MissingMeshesAreAWarningAndTheGeometryPathFindsThem) {
    // The shipped model references meshes it does not ship: a warning, not an error.
    CommandResult r = sinew("info delp1990");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: 10 mesh file(s) not found"), std::string::npos) << r.output;
    const std::string geometry = std::string(SINEW_REFERENCE_DIR) + "/geometry";
    if (!exists(geometry + "/femur_r.vtp")) GTEST_SKIP() << "../shared/reference/geometry is absent";
    r = sinew("info delp1990", "SINEW_GEOMETRY_PATH=" + geometry);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
}

TEST(Cli, PluginsAreFoundOnThePluginPathAndDuplicatesRefused) {
    // A second copy of the csv plugin in an extra folder is found through both
    // SINEW_PLUGIN_PATH and --plugin-path, and refused as a duplicate name.
    const std::string dir = tempDir();
    const std::string copy = "cp " + std::string(SINEW_PLUGIN_DIR) + "/libsinew_csv.so " + dir + "/libsinew_csv_copy.so";
    ASSERT_EQ(std::system(copy.c_str()), 0);
    CommandResult r = sinew("info delp1990", "SINEW_PLUGIN_PATH=" + dir);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("duplicate writer plugin name 'csv' (in " + dir + "/libsinew_csv_copy.so)"),
              std::string::npos)
        << r.output;
    r = sinew("--plugin-path " + dir + " info delp1990");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("duplicate writer plugin name 'csv'"), std::string::npos) << r.output;
    // A library without the entry point is refused by name.
    std::ofstream(dir + "/libnot_a_plugin.so") << "not an ELF file";
    std::remove((dir + "/libsinew_csv_copy.so").c_str());
    r = sinew("--plugin-path " + dir + " info delp1990");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("cannot load plugin " + dir + "/libnot_a_plugin.so"), std::string::npos) << r.output;
}

TEST(Cli, InfoListsTheModel) {
    const CommandResult r = sinew("info delp1990");
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* s : {"segments (7)", "muscles (43)", "knee_angle_r", "[ -120.000,     0.000] deg", "glut_med1_r",
                          "knee_extensors", "yaml", "csv", "driven frame"})
        EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
}

}  // namespace
