// plan_scene on the shipped pick-and-place scenes: bfs finds each scene's hand-derived shortest
// length (see the comment at the top of each scene file) or reports that none exists; multibound
// returns plans whose path is feasible and whose final object pose lies in the goal region,
// upright and resting on the table, checked here from the trajectory, independently of the NLP.
#include "planning/planner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domains/pick_place/domain.h"
#include "planning/datagen.h"
#include "motion/trajectory.h"
#include "tests/planning/plan_checks.h"
#include "tests/testing/test_paths.h"

namespace dvr::planning {
namespace {

using testing::expect_on_goal;

PlanningScene scene(const std::string& name) {
  return load_planning_scene(dvr::testing::source_dir() + "/domains/pick_place/scenes/" + name + ".yaml");
}

PlannerConfig config(const PlanningScene& s, const std::string& strategy) {
  PlannerConfig c = default_planner_config(*s.domain);
  c.search.strategy = strategy;
  c.search.time_budget = 0;  // none: the verdicts must not depend on the machine's speed
  return c;
}

struct Expected {
  const char* scene;
  int length;  // 0: no solution
};

class BfsShortest : public ::testing::TestWithParam<Expected> {};

TEST_P(BfsShortest, FindsTheHandDerivedShortestLength) {
  const Expected e = GetParam();
  const PlanningScene s = scene(e.scene);
  const PlanResult r = plan_scene(s, config(s, "bfs"));
  if (e.length == 0) {
    EXPECT_FALSE(r.solved) << r.sequence.size();
    EXPECT_EQ(r.status, "infeasible");
    EXPECT_EQ(plan_exit_code(r), 3);
    EXPECT_EQ(r.nlps.solves[2], 0);  // the sequence bounds decide
    return;
  }
  ASSERT_TRUE(r.solved) << r.status;
  EXPECT_EQ(r.length(), e.length);
  EXPECT_EQ(plan_exit_code(r), 0);
  // The plan ends by placing b1 on the goal.
  EXPECT_EQ(r.sequence.back().rfind("(place ", 0), 0u) << r.sequence.back();
  EXPECT_NE(r.sequence.back().find(" b1 goal)"), std::string::npos) << r.sequence.back();
  expect_on_goal(s, r);
}

INSTANTIATE_TEST_SUITE_P(Shipped, BfsShortest,
                         ::testing::Values(Expected{"direct", 2}, Expected{"cylinder", 2}, Expected{"handover", 3},
                                           Expected{"occupied", 3}, Expected{"five_boxes", 2},
                                           Expected{"handover_flat", 3},
                                           // The slowest test of the suite (about 5,000 sequence
                                           // bounds, 4-6 minutes on 2 cores): every sequence of
                                           // length <= 4 is ruled out before the 5-action plan.
                                           Expected{"handover_occupied", 5},
                                           Expected{"too_wide", 0}, Expected{"out_of_reach", 0}),
                         [](const auto& info) { return std::string(info.param.scene); });

TEST(Multibound, PlansAreFeasibleAndPutTheTargetOnTheGoal) {
  for (const char* name : {"direct", "cylinder", "handover"}) {
    SCOPED_TRACE(name);
    const PlanningScene s = scene(name);
    const PlanResult r = plan_scene(s, config(s, "multibound"));
    expect_on_goal(s, r);
    EXPECT_GE(r.nlps.solves[0], r.length());  // a pose bound per action of the plan at least
    EXPECT_GE(r.nlps.solves[2], 1);
    // The JSON says the same as the result.
    const nlohmann::json j = nlohmann::json::parse(plan_json(r));
    EXPECT_TRUE(j.at("solved").get<bool>());
    EXPECT_EQ(j.at("status").get<std::string>(), "solved");
    EXPECT_EQ(j.at("length").get<int>(), r.length());
    EXPECT_EQ(j.at("sequence").get<std::vector<std::string>>(), r.sequence);
    EXPECT_EQ(j.at("nlps").at("pose").get<long>(), r.nlps.solves[0]);
    EXPECT_EQ(j.at("nlps").at("path").get<long>(), r.nlps.solves[2]);
    EXPECT_NEAR(j.at("seconds").get<double>(), r.seconds, 1e-9);
  }
}

TEST(Multibound, ReportsNoSolutionForUngraspableObjects) {
  const PlanningScene s = scene("too_wide");
  const PlanResult r = plan_scene(s, config(s, "multibound"));
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.status, "infeasible");
  EXPECT_EQ(r.nlps.solves[2], 0);
}

TEST(PlannerConfig, BadFilesNameTheKey) {
  auto error = [](const std::string& text) -> std::string {
    try {
      parse_planner_config(core::ConfigNode::load_string(text, "planner.yaml"));
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  };
  std::string e = error("search: {strategy: dfs, max_length: 4}\n");
  EXPECT_NE(e.find("planner.yaml:1"), std::string::npos) << e;
  EXPECT_NE(e.find("dfs"), std::string::npos) << e;
  e = error("search: {strategy: bfs}\n");
  EXPECT_NE(e.find("max_length"), std::string::npos) << e;
  e = error("search: {strategy: bfs, max_length: 4, prune: maybe}\n");
  EXPECT_NE(e.find("prune"), std::string::npos) << e;
  e = error("search: {strategy: bfs, max_length: 4}\nbounds: {steps_per_phase: 0}\n");
  EXPECT_NE(e.find("planner.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("steps_per_phase"), std::string::npos) << e;
  e = error("search: {strategy: bfs, max_length: 4}\nbounds: {levels: {pose: [magic]}}\n");
  EXPECT_NE(e.find("magic"), std::string::npos) << e;
  e = error("search: {strategy: bfs, max_length: 4}\nplanner: 1\n");
  EXPECT_NE(e.find("planner"), std::string::npos) << e;
  e = error("search: {strategy: bfs, max_length: 4}\nevaluator: {relax_actions: sometimes}\n");
  EXPECT_NE(e.find("planner.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("relax_actions"), std::string::npos) << e;
  e = error("search: {strategy: bfs, max_length: 4}\nevaluator: {relax: true}\n");
  EXPECT_NE(e.find("relax"), std::string::npos) << e;
  EXPECT_EQ(error("search: {strategy: bfs, max_length: 4}\n"), "");
  EXPECT_FALSE(parse_planner_config(core::ConfigNode::load_string(
                   "search: {strategy: bfs, max_length: 4}\nevaluator: {relax_actions: false}\n", "planner.yaml"))
                   .evaluator.relax_actions);
}

// The labelling's budget counts CPU seconds (planning/datagen.h): a budget of 1 us has run out
// before the first node is labelled, whatever the machine's load; without a budget the same
// scene labels its prefixes and says the budget was not spent.
TEST(LabelScene, CpuBudgetStopsTheLabellingAndSaysSo) {
  const PlanningScene s = scene("handover");
  const PlannerConfig c = config(s, "bfs");
  LabelOptions o;
  o.max_length = 2;
  o.time_budget = 1e-6;
  LabelStats spent;
  EXPECT_TRUE(label_scene(s, c, o, 0, {}, &spent).sequences.empty());
  EXPECT_TRUE(spent.budget_spent);
  o.time_budget = 0;
  LabelStats full;
  EXPECT_FALSE(label_scene(s, c, o, 0, {}, &full).sequences.empty());
  EXPECT_FALSE(full.budget_spent);
}

}  // namespace
}  // namespace dvr::planning
