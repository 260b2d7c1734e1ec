#include "support/command.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace sinew::test {

CommandResult sinew(const std::string& args, const std::string& environment) {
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
    char tmpl[] = "/tmp/sinew_test_XXXXXX";
    return ::mkdtemp(tmpl);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

}  // namespace sinew::test
