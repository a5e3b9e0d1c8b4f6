// The learned planner end to end with a real network: a small CNN + GRU (random weights from a
// fixed seed, not a stand-in) reads the rendered images of shipped pick-and-place scenes and
// guides the tree search. Whatever it predicts, the relaxed threshold keeps the search complete,
// so every shipped solvable scene gets a plan; the plan is checked from its trajectory (path
// feasible, b1 resting on the goal square), independently of the network and the NLP.
#include <gtest/gtest.h>

#include <memory>

#include "core/config.h"
#include "learning/model_config.h"
#include "learning/model_file.h"
#include "learning/network.h"
#include "learning/predictor.h"
#include "planning/planner.h"
#include "planning/scene.h"
#include "tests/planning/plan_checks.h"
#include "tests/testing/test_paths.h"

namespace dvr::learning {
namespace {

// The shipped pick-and-place network configuration at a smaller scale (32 px, narrow layers).
Model small_model() {
  const core::ConfigNode root =
      core::ConfigNode::load_file(dvr::testing::source_dir() + "/learning/configs/pick_place.yaml");
  Model m;
  m.config = parse_model_config(root["model"]);
  m.config.image.resolution = 32;
  m.config.encoder_width = 24;
  m.config.step_width = 24;
  m.config.hidden_size = 16;
  m.config.head_widths = {16};
  m.network = std::make_shared<Network>(m.config, 7);
  return m;
}

planning::PredictorFactory factory(const Model& model) {
  return [&model](const planning::PlanningScene& s, const logic::Task& task) -> std::unique_ptr<logic::Predictor> {
    return std::make_unique<NetworkPredictor>(model, s.domain->scene_images(s, task, model.config.image));
  };
}

struct Shipped {
  const char* scene;
  int shortest;  // hand-derived (the scene file's header; bfs checks it in tests/planning)
};

TEST(LearningGuidedPlan, ARealNetworkGuidesTheSearchToFeasiblePlans) {
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build";
  const Model model = small_model();
  for (const Shipped e : {Shipped{"direct", 2}, Shipped{"handover", 3}}) {
    SCOPED_TRACE(e.scene);
    const planning::PlanningScene s = planning::load_planning_scene(dvr::testing::source_dir() +
                                                                    "/domains/pick_place/scenes/" + e.scene + ".yaml");
    planning::PlannerConfig config = planning::default_planner_config(*s.domain);
    config.search.strategy = "guided";
    config.search.time_budget = 0;  // the verdict must not depend on the machine's speed
    const planning::PlanResult r = planning::plan_scene(s, config, factory(model));
    EXPECT_EQ(r.status, "solved");
    dvr::testing::expect_on_goal(s, r);
    EXPECT_GE(r.length(), e.shortest);  // nothing shorter than the shortest plan exists
    EXPECT_GT(r.search.counters.predictor_queries, 0);  // the network was asked
    EXPECT_GE(r.nlps.solves[2], 1);
    EXPECT_GT(r.predictor_seconds, 0.0);  // rendering the scene's images (the network encodes them in the search)
  }
}

}  // namespace
}  // namespace dvr::learning
