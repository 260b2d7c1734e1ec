// The server's answers carry the readers' warnings (the request's own, from a
// collecting DiagnosticPolicy), naming the file as the client named it.
#include <gtest/gtest.h>

#include "server_fixture.h"

namespace sinew::test {
namespace {

TEST(ServerDiagnostics, AMotionAnswerCarriesTheReadersWarningsWithFileAndLine) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const std::string mot = "walk\nversion=1\nnRows=5\ninDegrees=yes\nendheader\n"
                            "time\tknee_angle_r\n0\t-10\n0.1\t-20\n";
    const Reply r = s.post("/api/motion", {{"text", mot}, {"name", "walk.mot"}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    ASSERT_TRUE(r.body.contains("warnings")) << r.text;
    ASSERT_EQ(r.body["warnings"].size(), 1u) << r.text;
    const std::string w = r.body["warnings"][0].get<std::string>();
    EXPECT_EQ(w.rfind("walk.mot:3: the header says nRows=5 but the file has 2 rows of data", 0), 0u) << w;
    // Counts that agree: none.
    const Reply quiet = s.post("/api/motion", {{"text", "nRows=1\nendheader\ntime\tknee_angle_r\n0\t-10\n"},
                                               {"name", "one.mot"}}, id);
    ASSERT_EQ(quiet.status, 200) << quiet.text;
    EXPECT_EQ(quiet.body["warnings"], Json::array()) << quiet.text;
}

}  // namespace
}  // namespace sinew::test
