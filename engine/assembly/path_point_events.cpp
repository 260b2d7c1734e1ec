#include "assembly/path_point_events.h"

#include <set>
#include <tuple>

#include "path/musculotendon_path.h"

namespace sinew {

namespace {

// A conditional path point enters or leaves the path where its coordinate
// crosses a range end, and the path length jumps there. An event at each
// crossing makes the integrator stop exactly at it and restart on the other
// side, instead of shrinking its steps against the jump (and then, at the
// smallest step, crossing it with an unseen error).
class PathPointCrossing final : public SimTK::TriggeredEventHandler {
public:
    PathPointCrossing(const Model::Impl& m, int muscle, int point, bool upper)
        : SimTK::TriggeredEventHandler(SimTK::Stage::Position), m_(m), muscle_(muscle), point_(point), upper_(upper) {
        getTriggerInfo().setTriggerOnRisingSignTransition(true).setTriggerOnFallingSignTransition(true);
    }
    SimTK::Real getValue(const SimTK::State& s) const override {
        const CompiledPathPoint& cp = m_.paths[muscle_].points[point_];
        if (cp.activeCoordinate < 0) return 1.0;
        // A point on a dependent coordinate switches where that coordinate's
        // value g(q) crosses the range end, which is a smooth function of q.
        return cp.activeValue(s.getQ()[m_.qIndex[cp.activeCoordinate]]) - (upper_ ? cp.activeMax : cp.activeMin);
    }
    void handleEvent(SimTK::State&, SimTK::Real, bool& shouldTerminate) const override { shouldTerminate = false; }

private:
    const Model::Impl& m_;
    int muscle_, point_;
    bool upper_;
};

}  // namespace

void addPathPointEvents(Model::Impl& m) {
    const ModelSpec& spec = m.spec;
    // One event per distinct (coordinate, range) of the conditional points.
    std::set<std::tuple<std::string, double, double>> seen;
    for (size_t i = 0; i < spec.muscles.size(); ++i)
        for (size_t k = 0; k < spec.muscles[i].path.size(); ++k) {
            const PathPointSpec& p = spec.muscles[i].path[k];
            if (p.kind != PathPointKind::Conditional || !seen.insert({p.coordinate, p.rangeMin, p.rangeMax}).second)
                continue;
            for (bool upper : {false, true})
                m.system.addEventHandler(new PathPointCrossing(m, static_cast<int>(i), static_cast<int>(k), upper));
        }
}

}  // namespace sinew
