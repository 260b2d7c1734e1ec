// The plugin registry: name rules, lookup by extension, loading real plugins.
#include <gtest/gtest.h>

#include "plugin/registry.h"
#include "table/table.h"

namespace sinew {
namespace {

class NullWriter : public TableWriter {
public:
    void write(const Table&, const std::string&) const override {}
};

PluginEntry writerEntry(const std::string& name) {
    PluginEntry e;
    e.name = name;
    e.kind = PluginKind::Writer;
    e.extensions = {".NUL"};
    e.writer = std::make_shared<NullWriter>();
    return e;
}

TEST(PluginRegistry, RejectsEmptyAndDuplicateNames) {
    PluginRegistry r;
    EXPECT_THROW(
        {
            try {
                r.add(writerEntry(""));
            } catch (const PluginError& e) {
                EXPECT_NE(std::string(e.what()).find("empty name"), std::string::npos) << e.what();
                throw;
            }
        },
        PluginError);
    r.add(writerEntry("nul"));
    try {
        r.add(writerEntry("nul"));
        FAIL() << "duplicate accepted";
    } catch (const PluginError& e) {
        EXPECT_NE(std::string(e.what()).find("duplicate writer plugin name 'nul'"), std::string::npos) << e.what();
    }
    // The same name in another kind is a different plugin... but needs its factory.
    PluginEntry m;
    m.name = "nul";
    m.kind = PluginKind::MuscleModel;
    EXPECT_THROW(r.add(m), PluginError);
}

TEST(PluginRegistry, ChoosesByExtensionCaseInsensitively) {
    PluginRegistry r;
    r.add(writerEntry("nul"));
    EXPECT_NO_THROW(r.writerFor("out/x.nul"));
    EXPECT_NO_THROW(r.writerFor("X.NUL"));
    try {
        r.writerFor("x.csv");
        FAIL();
    } catch (const PluginError& e) {
        EXPECT_NE(std::string(e.what()).find(".nul"), std::string::npos) << e.what();
    }
    EXPECT_THROW(r.importerFor("model.yaml"), PluginError);
}

TEST(PluginRegistry, LoadsTheBuiltPluginsFromTheirFolder) {
    PluginRegistry r;
    EXPECT_GE(r.loadFrom({SINEW_PLUGIN_DIR}), 2);
    ASSERT_NE(r.find(PluginKind::Writer, "csv"), nullptr);
    ASSERT_NE(r.find(PluginKind::ModelImporter, "yaml"), nullptr);
    EXPECT_NE(r.find(PluginKind::Writer, "csv")->library.find("sinew_csv"), std::string::npos);
    EXPECT_NO_THROW(r.importerFor("m.yml"));
    // Loading the same folder again loads nothing twice (no duplicate-name error).
    EXPECT_EQ(r.loadFrom({SINEW_PLUGIN_DIR}), 0);
    // A folder that does not exist is skipped.
    EXPECT_EQ(r.loadFrom({"/nonexistent/sinew/plugins"}), 0);
}

}  // namespace
}  // namespace sinew
