// What differs between two models: what a surgery changed, or an edit. One
// comparison of ModelSpecs for every face (the server's surgery answer, the
// CLI, later Python), rather than each comparing its own JSON or text.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew {

/// One difference between two ModelSpecs.
struct ModelChange {
    enum class Kind { Changed, Added, Removed };
    Kind kind = Kind::Changed;
    /// What the element is: "muscle", "joint", "coordinate", "segment", "landmark",
    /// "marker", "curve", "coupling", "wrap surface", "group", or "model" for the model's own values.
    std::string elementKind;
    std::string element;    ///< its name ("soleus_r"; "" for the model's own values)
    /// What changed in it, in the model format's words: "tendon_slack_length",
    /// "path 'soleus_r-P2' location[1]", "rotation1 function y[3]", "path" (the
    /// points' names, when points were added, removed or reordered). "" for an
    /// element added or removed.
    std::string parameter;
    /// The numbers before and after, in SI (NaN where there is none, or for text).
    double before = std::numeric_limits<double>::quiet_NaN();
    double after = std::numeric_limits<double>::quiet_NaN();
    /// The values as text where they are not numbers ("calcn_r", "spline"); else "".
    std::string beforeText, afterText;
    /// The SI unit of `before` and `after`: "m", "rad", "N", "s", "1/s", "kg", "kg m^2", "m/s^2", or "" (a plain number).
    std::string unit;

    /// "muscle 'soleus_r': tendon_slack_length 0.288 m -> 0.298 m", for people.
    std::string str() const;
};

/// The differences between `before` and `after`, element by element (matched by
/// name), each number compared exactly. The order is fixed: the model's own
/// values, segments, joints, coordinates, couplings, curves, wrap surfaces,
/// muscles, landmarks, markers, groups; within a kind, the elements of `after` in their
/// order, then those only in `before` (removed). An empty list: nothing changed.
/// Source locations and import warnings are not compared.
std::vector<ModelChange> compareModels(const ModelSpec& before, const ModelSpec& after);

}  // namespace sinew
