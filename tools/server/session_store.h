// Each browser client edits its own copy of the model: a Session, found by id.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_spec.h"

namespace sinew::server {

/// One client's models. Handlers hold `mutex` while they read or change it
/// (cpp-httplib serves requests on a thread pool).
struct Session {
    std::mutex mutex;
    std::string id;
    std::shared_ptr<const ModelSpec> original;   ///< as loaded from the command line's model
    ModelSpec current;                           ///< with this client's edits
    std::unique_ptr<Model> model;                ///< built from `current`, with muscle forces
    std::unique_ptr<GeometryWorkspace> workspace;///< for poses of `model`
    std::map<std::string, double> activation;    ///< per muscle, in [0, 1]; absent: 1
    std::unique_ptr<ModelSpec> postopSpec;       ///< the last surgery's result, or null
    std::unique_ptr<Model> postop;

    /// Builds `spec` (validating it) and only then makes it the current model,
    /// so that an edit the builder refuses leaves the session as it was.
    /// Throws ModelError naming the element.
    void replaceCurrent(ModelSpec spec);
    /// Makes muscle `muscle` of the current model `edited`: in place, without
    /// rebuilding, when only parameter values, point locations or moving-point
    /// knots differ (setMuscleInPlace), else through replaceCurrent. Either
    /// way a refused edit leaves the session as it was. Throws ModelError.
    void editMuscle(int muscle, const MuscleSpec& edited);
    double activationOf(const std::string& muscle) const;
};

/// The sessions, at most `capacity`; beyond that the least recently used goes.
class SessionStore {
public:
    explicit SessionStore(std::shared_ptr<const ModelSpec> original, size_t capacity = 32);

    /// A new session with its own copy of the original model; returns its id.
    std::shared_ptr<Session> create();
    /// The session with this id (marking it used), or null.
    std::shared_ptr<Session> find(const std::string& id);
    size_t size() const;

private:
    struct Entry {
        std::shared_ptr<Session> session;
        std::chrono::steady_clock::time_point lastUsed;
    };
    std::shared_ptr<const ModelSpec> original_;
    size_t capacity_;
    mutable std::mutex mutex_;
    std::map<std::string, Entry> sessions_;
};

/// ModelOptions every session model is built with (muscle forces on).
ModelOptions sessionModelOptions();

}  // namespace sinew::server
