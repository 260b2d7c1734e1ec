#include "util/atomic_file.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace sinew {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    try {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write '" + path + "': cannot create " + tmp);
        write(out);
        out.flush();
        if (!out) throw std::runtime_error("cannot write '" + path + "': write failed");
        out.close();
        if (std::rename(tmp.c_str(), path.c_str()) != 0)
            throw std::runtime_error("cannot write '" + path + "': rename failed");
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
}

std::string formatExact(double value) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    return buf;
}

}  // namespace sinew
