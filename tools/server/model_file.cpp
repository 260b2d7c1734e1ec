#include "model_file.h"

#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "plugin/registry.h"

namespace sinew::server {

TemporaryFolder::TemporaryFolder() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/sinew-serve-XXXXXX";
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot make a temporary folder in " + pattern);
    path_ = pattern;
}

TemporaryFolder::~TemporaryFolder() {
    if (DIR* d = ::opendir(path_.c_str())) {
        while (dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name != "." && name != "..") ::unlink((path_ + "/" + name).c_str());
        }
        ::closedir(d);
    }
    ::rmdir(path_.c_str());
}

std::string modelYamlText(const ModelSpec& spec) { return modelFileText(spec, ".yaml"); }

std::string modelFileText(const ModelSpec& spec, const std::string& extension) {
    TemporaryFolder folder;
    const std::string file = folder.path() + "/model" + extension;
    writeModelFile(spec, file);
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace sinew::server
