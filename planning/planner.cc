#include "planning/planner.h"

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/stopwatch.h"

namespace dvr::planning {

PlannerConfig parse_planner_config(const core::ConfigNode& root) {
  root.require_only_keys({"search", "bounds", "evaluator", "datagen"});
  PlannerConfig c;
  c.source = root.file();
  if (auto d = root.find("datagen")) {
    d->require_only_keys({"exhaustive"});
    c.datagen_exhaustive = d->get<bool>("exhaustive");
  }
  if (auto e = root.find("evaluator")) {
    e->require_only_keys({"relax_actions"});
    c.evaluator.relax_actions = e->get<bool>("relax_actions", c.evaluator.relax_actions);
  }
  c.search = logic::parse_search_options(root["search"]);
  if (auto b = root.find("bounds")) c.bounds = motion::parse_bound_options(*b);
  // The strategy must exist (checked here so that the error points at the file).
  const core::ConfigNode search = root["search"];
  if (auto s = search.find("strategy")) {
    if (!logic::search_strategies().contains(c.search.strategy)) {
      s->fail("unknown search strategy '" + c.search.strategy + "' (known: " + logic::search_strategies().joined_names() + ")");
    }
  }
  return c;
}

PlannerConfig load_planner_config(const std::string& path) { return parse_planner_config(core::ConfigNode::load_file(path)); }

PlannerConfig default_planner_config(const Domain& domain) {
  return parse_planner_config(
      core::ConfigNode::load_string(domain.default_planner_config(), domain.default_planner_config_source()));
}

PlanResult plan_scene(const PlanningScene& scene, const PlannerConfig& config, const PredictorFactory& make_predictor,
                      const PlanProgress& progress) {
  core::Stopwatch watch;
  PlanResult out;
  out.scene = scene.name;
  out.strategy = config.search.strategy;
  auto task = std::make_shared<logic::Task>(scene.domain->make_task(scene));
  out.task = task;
  SceneEvaluator evaluator(scene, *task, config.bounds, config.evaluator);
  if (progress) evaluator.set_on_solve([&](const EvaluatorCounters& c) { progress(c, watch.seconds()); });
  auto strategy = logic::make_search_strategy(config.search, core::InputLocation{config.source, 0, 0, "search.strategy"});
  std::unique_ptr<logic::Predictor> predictor;
  if (make_predictor) {
    core::Stopwatch predictor_watch;
    predictor = make_predictor(scene, *task);
    out.predictor_seconds = predictor_watch.seconds();
  }
  logic::SearchInputs inputs;
  inputs.task = task.get();
  inputs.evaluator = &evaluator;
  inputs.predictor = predictor.get();
  out.search = strategy->search(inputs);
  out.solved = out.search.solved();
  switch (out.search.status) {
    case logic::SearchStatus::kSolved: out.status = "solved"; break;
    case logic::SearchStatus::kExhausted: out.status = "infeasible"; break;
    case logic::SearchStatus::kBudgetExhausted: out.status = "budget"; break;
    case logic::SearchStatus::kInterrupted: out.status = "interrupted"; break;
    case logic::SearchStatus::kGaveUp: out.status = "gave_up"; break;
  }
  if (out.solved) {
    const logic::Solution& s = out.search.solutions.front();
    out.actions = s.actions;
    out.cost = s.cost;
    for (logic::ActionId a : s.actions) out.sequence.push_back(task->action_name(a));
    out.path = evaluator.solved_path(s.actions);
    // A goal that holds in the initial state needs no motion (the empty plan).
    DVR_DEMAND(out.path != nullptr || s.actions.empty(), "solution without a solved path");
  }
  out.nlps = evaluator.counters();
  out.nlp_seconds = out.nlps.total_seconds();
  out.seconds = watch.seconds();
  return out;
}

std::string plan_json(const PlanResult& r) {
  nlohmann::ordered_json j;
  j["scene"] = r.scene;
  j["strategy"] = r.strategy;
  j["solved"] = r.solved;
  j["status"] = r.status;
  j["length"] = r.solved ? nlohmann::ordered_json(r.length()) : nlohmann::ordered_json(nullptr);
  j["sequence"] = r.sequence;
  j["cost"] = r.solved ? nlohmann::ordered_json(r.cost) : nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json nlps, infeasible, seconds;
  for (int l = 0; l < core::kNumBoundLevels; ++l) {
    const char* name = core::bound_level_name(static_cast<core::BoundLevel>(l));
    nlps[name] = r.nlps.solves[static_cast<std::size_t>(l)];
    infeasible[name] = r.nlps.infeasible[static_cast<std::size_t>(l)];
    seconds[name] = r.nlps.seconds[static_cast<std::size_t>(l)];
  }
  j["nlps"] = nlps;
  j["nlps_infeasible"] = infeasible;
  j["nlp_seconds_per_level"] = seconds;
  j["seconds"] = r.seconds;
  j["nlp_seconds"] = r.nlp_seconds;
  j["search_seconds"] = r.seconds - r.nlp_seconds;
  j["predictor_seconds"] = r.predictor_seconds;
  j["predictor_queries"] = r.search.counters.predictor_queries;
  const logic::SearchCounters& c = r.search.counters;
  j["search"] = {{"nodes_expanded", c.nodes_expanded}, {"nodes_created", c.nodes_created}, {"leaves", c.leaves},
                 {"pruned", c.pruned}, {"predictor_queries", c.predictor_queries}, {"relaxations", c.relaxations}};
  j["goal_check_failures"] = r.nlps.goal_check_failures;
  return j.dump(2) + "\n";
}

int plan_exit_code(const PlanResult& r) {
  if (r.solved) return 0;
  if (r.status == "budget") return 4;
  if (r.status == "interrupted") return 130;
  if (r.status == "gave_up") return 5;
  return 3;
}

}  // namespace dvr::planning
