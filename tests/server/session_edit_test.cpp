// Session::editMuscle (tools/server/session_store.h): an edit of values only
// changes the session's model in place, with the results of a rebuilt one; an
// edit of structure rebuilds; a refused edit leaves the session as it was.
#include <gtest/gtest.h>

#include <memory>

#include "muscle/muscle_model.h"
#include "session_store.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew::server {
namespace {

TEST(SessionEdit, ValuesChangeInPlaceAndStructureRebuilds) {
    SessionStore store(std::make_shared<const ModelSpec>(test::delp1990Spec()));
    auto s = store.create();
    const Model* before = s->model.get();
    const int m = s->model->findMuscle("soleus_r");
    MuscleSpec edited = s->current.muscles[m];
    edited.parameters["tendon_slack_length"] *= 1.05;
    edited.path[0].location[1] += 0.01;
    s->editMuscle(m, edited);
    EXPECT_EQ(s->model.get(), before);  // not rebuilt
    EXPECT_EQ(s->current.muscles[m].parameters, edited.parameters);
    EXPECT_EQ(s->model->spec().muscles[m].path[0].location, edited.path[0].location);

    const Model rebuilt(s->current, sessionModelOptions());
    GeometryWorkspace ws(rebuilt);
    ws.setPose(s->workspace->pose());
    EXPECT_EQ(s->workspace->length(m), ws.length(m));
    EXPECT_EQ(s->model->muscleModel(m).equilibrium(ws.length(m), 1.0).tendonForce,
              rebuilt.muscleModel(m).equilibrium(ws.length(m), 1.0).tendonForce);

    MuscleSpec bad = edited;
    bad.parameters["tendon_slack_length"] = -1.0;
    EXPECT_THROW(s->editMuscle(m, bad), ModelError);
    EXPECT_EQ(s->current.muscles[m].parameters, edited.parameters);
    EXPECT_EQ(s->model->spec().muscles[m].parameters, edited.parameters);

    MuscleSpec restructured = edited;
    restructured.path.push_back(restructured.path.back());
    restructured.path.back().name = "extra";
    s->editMuscle(m, restructured);
    EXPECT_NE(s->model.get(), before);  // rebuilt
    EXPECT_EQ(s->model->spec().muscles[m].path.size(), restructured.path.size());
}

}  // namespace
}  // namespace sinew::server
