#include "support/urdf_files.h"

#include <fstream>
#include <stdexcept>

#include "support/command.h"

namespace sinew::test {

std::string writeTempFile(const std::string& name, const std::string& text) {
    const std::string path = tempDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

namespace {
void replaceAll(std::string& s, const std::string& from, const std::string& to) {
    size_t n = 0;
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()), ++n)
        s.replace(at, from.size(), to);
    if (n == 0) throw std::runtime_error("repairedPr2: '" + from + "' not found");
}
}  // namespace

std::string repairedPr2(const std::string& folder) {
    std::string text = slurp(folder + "/urdfdom_pr2_desc.urdf");
    replaceAll(text, R"(iyy="0.001" iyz="0.0" izz="0.01")", R"(iyy="0.001" iyz="0.0" izz="0.001")");
    for (const char* side : {"r", "l"}) {
        const std::string link = std::string(side) + "_gripper_l_finger_tip_frame";
        replaceAll(text, "<link name=\"" + link + "\"/>",
                   "<link name=\"" + link + "\"><inertial><mass value=\"0.01\"/>"
                   "<inertia ixx=\"1e-6\" ixy=\"0\" ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-6\"/></inertial></link>");
    }
    return writeTempFile("pr2_repaired.urdf", text);
}

}  // namespace sinew::test
