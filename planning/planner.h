// Planning a scene end to end: a planner configuration (search strategy and options, bound-level
// options), the scene's grounded task, the skeleton evaluator on real geometry and a search
// strategy of logic/, joined by plan_scene(). The result names the plan in PDDL syntax, counts
// the NLPs actually solved per bound level and splits the time into NLPs and search.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "logic/search.h"
#include "motion/bounds.h"
#include "planning/evaluator.h"
#include "planning/scene.h"

namespace dvr::planning {

// A planner configuration file (domains/<name>/planner.yaml):
//   search: {strategy: multibound, max_length: 6, time_budget: 600, ...}   (logic/search.h)
//   bounds: {steps_per_phase: 10, levels: {pose: [nlopt/slsqp]}, ...}      (motion::parse_bound_options,
//                                                                           on top of motion/configs/bounds.yaml)
//   evaluator: {relax_actions: true}                                       (planning/evaluator.h)
struct PlannerConfig {
  std::string source;
  logic::SearchOptions search;
  motion::BoundOptions bounds;
  EvaluatorOptions evaluator;
  // `datagen: {exhaustive: true}`: dvr datagen labels every leaf up to max_length with its path
  // NLP, without sequence-bound pruning or stopping after the shortest length (planning/datagen.h;
  // pushing, whose key-level bounds are not relaxations).
  bool datagen_exhaustive = false;
};

PlannerConfig parse_planner_config(const core::ConfigNode& root);
PlannerConfig load_planner_config(const std::string& path);
// The domain's shipped configuration (embedded in the binary).
PlannerConfig default_planner_config(const Domain& domain);

struct PlanResult {
  std::string scene;
  std::string strategy;
  std::shared_ptr<const logic::Task> task;  // owns what the search tree refers to
  logic::SearchResult search;
  bool solved = false;
  // solved | infeasible (no feasible sequence up to max_length was found with the search
  // complete) | budget (time ran out first) | interrupted
  std::string status;
  std::vector<logic::ActionId> actions;
  std::vector<std::string> sequence;  // "(grasp right b1 m1)", ...
  double cost = 0;
  std::shared_ptr<const motion::BoundResult> path;  // the solution's solved path
  EvaluatorCounters nlps;
  double seconds = 0;      // wall clock of the whole plan (grounding, search, NLPs)
  double nlp_seconds = 0;  // of which solving NLPs
  double predictor_seconds = 0;  // building the predictor (rendering, loading) before the search
  int length() const { return static_cast<int>(actions.size()); }
};

using PlanProgress = std::function<void(const EvaluatorCounters& nlps, double seconds)>;
// Builds the learned strategies' predictor for the scene's grounded task (rendering the scene's
// images, for example); its time counts in the plan's time.
using PredictorFactory = std::function<std::unique_ptr<logic::Predictor>(const PlanningScene&, const logic::Task&)>;

// Plans `scene` with `config`. Throws core::InputError for configurations that do not fit (an
// unknown strategy, a learned strategy without a predictor).
PlanResult plan_scene(const PlanningScene& scene, const PlannerConfig& config, const PredictorFactory& predictor = {},
                      const PlanProgress& progress = {});

// The result as JSON: solved, status, length, sequence, nlps {pose, sequence, path}, seconds,
// nlp_seconds, search_seconds, cost, strategy, scene, and the search counters.
std::string plan_json(const PlanResult& result);

// Exit status of `dvr plan`: 0 solved, 3 infeasible, 4 time budget, 130 interrupted.
int plan_exit_code(const PlanResult& result);

}  // namespace dvr::planning
