// `sinew serve` as a user runs it: it prints its URL, answers, and stops
// cleanly on Ctrl-C (SIGINT); a host other than loopback is warned about.
#include <csignal>
#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <httplib.h>

namespace {

struct Child {
    pid_t pid = -1;
    FILE* out = nullptr;  // its stdout and stderr
};

Child start(const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe(fds) != 0) return {};
    Child c;
    c.pid = ::fork();
    if (c.pid == 0) {
        ::dup2(fds[1], 1);
        ::dup2(fds[1], 2);
        ::close(fds[0]);
        std::vector<char*> argv;
        std::string bin = std::string(SINEW_BIN_DIR) + "/sinew";
        argv.push_back(bin.data());
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(bin.c_str(), argv.data());
        ::_exit(127);
    }
    ::close(fds[1]);
    c.out = ::fdopen(fds[0], "r");
    return c;
}

// Lines of output until one holds `marker` (returned), or the end ("").
std::string readUntil(FILE* f, const std::string& marker, std::string& all) {
    char line[1024];
    while (std::fgets(line, sizeof line, f)) {
        all += line;
        if (std::string(line).find(marker) != std::string::npos) return line;
    }
    return "";
}

int waitExit(pid_t pid) {
    for (int i = 0; i < 500; ++i) {
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        ::usleep(10000);
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return -2;  // did not stop within 5 s
}

TEST(ServeCommand, PrintsItsUrlAnswersAndStopsOnCtrlC) {
    Child c = start({"serve", "delp1990", "--port", "0", "--web-root", "/nonexistent-web-root"});
    ASSERT_GT(c.pid, 0);
    std::string all;
    const std::string line = readUntil(c.out, "http://127.0.0.1:", all);
    ASSERT_FALSE(line.empty()) << all;
    EXPECT_NE(all.find("no front end"), std::string::npos) << all;
    const int port = std::stoi(line.substr(line.find("127.0.0.1:") + 10));
    httplib::Client client("127.0.0.1", port);
    auto r = client.Post("/api/sessions", "{}", "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_NE(r->body.find("session"), std::string::npos);
    ::kill(c.pid, SIGINT);
    EXPECT_EQ(waitExit(c.pid), 0);
    readUntil(c.out, "\x01", all);
    EXPECT_NE(all.find("stopped"), std::string::npos) << all;
    std::fclose(c.out);
}

TEST(ServeCommand, WarnsAboutANonLoopbackHost) {
    // 192.0.2.1 (TEST-NET-1) is no address of this machine: the warning, then a clear failure.
    Child c = start({"serve", "delp1990", "--port", "0", "--host", "192.0.2.1"});
    ASSERT_GT(c.pid, 0);
    std::string all;
    readUntil(c.out, "\x01", all);
    EXPECT_EQ(waitExit(c.pid), 1) << all;
    EXPECT_NE(all.find("warning: listening on 192.0.2.1"), std::string::npos) << all;
    EXPECT_NE(all.find("cannot listen"), std::string::npos) << all;
    std::fclose(c.out);
}

TEST(ServeCommand, RefusesABadPortAndAMissingGeometryFolder) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"serve", "delp1990", "--port", "70000"},
          std::vector<std::string>{"serve", "delp1990", "--geometry", "/no/such/folder"}}) {
        Child c = start(args);
        std::string all;
        readUntil(c.out, "\x01", all);
        EXPECT_EQ(waitExit(c.pid), 1) << all;
        EXPECT_NE(all.find("error:"), std::string::npos) << all;
        std::fclose(c.out);
    }
}

}  // namespace
