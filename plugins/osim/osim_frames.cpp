#include "osim_frames.h"

#include <cmath>
#include <cstring>

#include "spec/frame_math.h"

namespace sinew::osim {
namespace {

std::vector<std::string> split(const std::string& path) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t i = 0; i <= path.size(); ++i)
        if (i == path.size() || path[i] == '/') {
            if (i > start) out.push_back(path.substr(start, i - start));
            start = i + 1;
        }
    return out;
}

// "/a/b" + "../c" -> "/a/c"; an absolute path is kept (normalized).
std::string absolutePath(const std::string& path, const std::string& owner) {
    std::vector<std::string> parts = path.empty() || path[0] != '/' ? split(owner) : std::vector<std::string>{};
    for (const std::string& p : split(path)) {
        if (p == "..") {
            if (!parts.empty()) parts.pop_back();
        } else if (p != ".") {
            parts.push_back(p);
        }
    }
    std::string out;
    for (const auto& p : parts) out += "/" + p;
    return out.empty() ? "/" : out;
}

void indexFrames(const XMLElement* list, const std::string& owner, std::map<std::string, const XMLElement*>& out) {
    for (const XMLElement* f = list ? list->FirstChildElement("PhysicalOffsetFrame") : nullptr; f;
         f = f->NextSiblingElement("PhysicalOffsetFrame"))
        out[owner + "/" + nameOf(f)] = f;
}

}  // namespace

bool isIdentity(const FrameSpec& f) {
    return f.translation == Vec3d{0, 0, 0} && f.orientation == Vec3d{0, 0, 0};
}

Vec3d transformPoint(const FrameSpec& X, const Vec3d& p) {
    if (X.orientation == Vec3d{0, 0, 0})
        return {X.translation[0] + p[0], X.translation[1] + p[1], X.translation[2] + p[2]};
    const Vec3d r = times(frameRotation(X.orientation), p);
    return {X.translation[0] + r[0], X.translation[1] + r[1], X.translation[2] + r[2]};
}

FrameSpec compose(const FrameSpec& X_AB, const FrameSpec& X_BC) {
    // Keep the numbers bit for bit in the usual case of one offset on a body.
    if (isIdentity(X_AB)) return X_BC;
    if (isIdentity(X_BC)) return X_AB;
    FrameSpec out;
    out.translation = transformPoint(X_AB, X_BC.translation);
    if (X_AB.orientation == Vec3d{0, 0, 0}) out.orientation = X_BC.orientation;
    else if (X_BC.orientation == Vec3d{0, 0, 0}) out.orientation = X_AB.orientation;
    else out.orientation = frameOrientation(multiply(frameRotation(X_AB.orientation), frameRotation(X_BC.orientation)));
    return out;
}

FrameResolver::FrameResolver(Context& ctx, const XMLElement* model) : ctx_(ctx) {
    if (const XMLElement* g = child(model, "Ground")) {
        frames_["/ground"] = g;
        indexFrames(child(g, "components"), "/ground", frames_);
    }
    for (const XMLElement* b = child(child(child(model, "BodySet"), "objects"), "Body"); b;
         b = b->NextSiblingElement("Body")) {
        const std::string path = "/bodyset/" + nameOf(b);
        frames_[path] = b;
        indexFrames(child(b, "components"), path, frames_);
    }
    for (const XMLElement* j = child(child(model, "JointSet"), "objects") ? child(child(model, "JointSet"), "objects")->FirstChildElement()
                                                                         : nullptr;
         j; j = j->NextSiblingElement())
        indexFrames(child(j, "frames"), "/jointset/" + nameOf(j), frames_);
    // Frames a force element owns (a BushingForce's <frames>, OpenSim's TwoFrameLinker).
    const XMLElement* forces = child(child(model, "ForceSet"), "objects");
    for (const XMLElement* f = forces ? forces->FirstChildElement() : nullptr; f; f = f->NextSiblingElement())
        indexFrames(child(f, "frames"), "/forceset/" + nameOf(f), frames_);
}

bool FrameResolver::resolve(const std::string& path, const std::string& owner, const XMLElement* socket,
                            const std::string& element, Placement& out) const {
    if (path.empty()) {
        ctx_.error(socket, element, std::string("<") + (socket ? socket->Name() : "socket") + "> is empty");
        return false;
    }
    return resolveAbsolute(absolutePath(path, owner), socket, element, 0, out);
}

bool FrameResolver::resolveAbsolute(const std::string& path, const XMLElement* socket, const std::string& element,
                                    int depth, Placement& out) const {
    const auto it = frames_.find(path);
    const std::string tag = socket ? socket->Name() : "socket";
    if (it == frames_.end()) {
        ctx_.error(socket, element, "<" + tag + ">: no body or frame at '" + path + "'");
        return false;
    }
    const XMLElement* f = it->second;
    if (std::strcmp(f->Name(), "Ground") == 0) {
        out = {"ground", FrameSpec{}};
        return true;
    }
    if (std::strcmp(f->Name(), "Body") == 0) {
        out = {nameOf(f), FrameSpec{}};
        return true;
    }
    if (depth > 16) {
        ctx_.error(f, element, "PhysicalOffsetFrames form a cycle at '" + path + "'");
        return false;
    }
    // A PhysicalOffsetFrame: its own transform on its socket_parent.
    const XMLElement* parent = child(f, "socket_parent");
    const std::string framePath = path.substr(0, path.find_last_of('/'));
    Placement base;
    if (!parent) {
        ctx_.error(f, element, describe(f) + " has no <socket_parent>");
        return false;
    }
    if (!resolveAbsolute(absolutePath(textOf(parent), framePath + "/" + nameOf(f)), parent, element, depth + 1,
                         base))
        return false;
    FrameSpec own;
    own.translation = childVec3(ctx_, f, "translation", element);
    own.orientation = childVec3(ctx_, f, "orientation", element);
    out = {base.segment, compose(base.frame, own)};
    return true;
}

}  // namespace sinew::osim
