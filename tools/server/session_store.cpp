#include "session_store.h"

#include <cstdio>
#include <random>

#include "muscle/muscle_parameters.h"

namespace sinew::server {

ModelOptions sessionModelOptions() {
    ModelOptions options;
    options.muscleForces = true;
    return options;
}

void Session::replaceCurrent(ModelSpec spec) {
    auto built = std::make_unique<Model>(spec, sessionModelOptions());
    auto ws = std::make_unique<GeometryWorkspace>(*built);
    current = std::move(spec);
    workspace = std::move(ws);  // the old workspace refers to the old model: drop it first
    model = std::move(built);
}

void Session::editMuscle(int muscle, const MuscleSpec& edited) {
    // A parameter edit (the common one: dragging a slider) changes the model in
    // place, about a thousand times cheaper than building it again.
    if (model && setMuscleInPlace(*model, muscle, edited)) {
        current.muscles[muscle] = edited;
        return;
    }
    ModelSpec spec = current;
    spec.muscles[muscle] = edited;
    replaceCurrent(std::move(spec));
}

double Session::activationOf(const std::string& muscle) const {
    auto it = activation.find(muscle);
    return it == activation.end() ? 1.0 : it->second;
}

SessionStore::SessionStore(std::shared_ptr<const ModelSpec> original, size_t capacity)
    : original_(std::move(original)), capacity_(capacity ? capacity : 1) {}

namespace {
// 128 random bits: ids are not guessable by another page on the same machine.
std::string newSessionId() {
    static std::mutex m;
    static std::random_device device;
    static std::mt19937_64 engine(((uint64_t)device() << 32) ^ device());
    std::lock_guard<std::mutex> lock(m);
    char text[33];
    std::snprintf(text, sizeof text, "%016llx%016llx", (unsigned long long)engine(), (unsigned long long)engine());
    return text;
}
}  // namespace

std::shared_ptr<Session> SessionStore::create() {
    // Built outside the lock: building takes milliseconds and others may be posing.
    auto s = std::make_shared<Session>();
    s->original = original_;
    s->replaceCurrent(*original_);
    s->id = newSessionId();
    std::lock_guard<std::mutex> lock(mutex_);
    while (sessions_.size() >= capacity_) {
        auto oldest = sessions_.begin();
        for (auto it = sessions_.begin(); it != sessions_.end(); ++it)
            if (it->second.lastUsed < oldest->second.lastUsed) oldest = it;
        sessions_.erase(oldest);  // a handler still holding it keeps it alive until done
    }
    sessions_[s->id] = Entry{s, std::chrono::steady_clock::now()};
    return s;
}

std::shared_ptr<Session> SessionStore::find(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = sessions_.find(id);
    if (it == sessions_.end()) return nullptr;
    it->second.lastUsed = std::chrono::steady_clock::now();
    return it->second.session;
}

size_t SessionStore::size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return sessions_.size();
}

}  // namespace sinew::server
