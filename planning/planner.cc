#include "planning/planner.h"

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/stopwatch.h"

namespace dvr::planning {

namespace {

// The `bounds:` section (motion::BoundOptions).
motion::BoundOptions parse_bounds(const core::ConfigNode& b) {
  b.require_only_keys({"solver", "max_iterations", "steps_per_phase", "phase_duration", "feasibility_tolerance",
                       "collisions", "key_collisions", "solve_infeasible_paths", "tuned_ipopt",
                       "sequence_stall_iterations", "path_stall_iterations", "stall_reduction",
                       "sequence_max_iterations", "path_max_iterations"});
  motion::BoundOptions o;
  o.solver = b.get<std::string>("solver", o.solver);
  o.solver_options.max_iterations = b.get<int>("max_iterations", o.solver_options.max_iterations);
  o.steps_per_phase = b.get<int>("steps_per_phase", o.steps_per_phase);
  o.phase_duration = b.get<double>("phase_duration", o.phase_duration);
  o.feasibility_tolerance = b.get<double>("feasibility_tolerance", o.feasibility_tolerance);
  o.collisions = b.get<bool>("collisions", o.collisions);
  o.key_collisions = b.get<bool>("key_collisions", o.key_collisions);
  o.solve_infeasible_paths = b.get<bool>("solve_infeasible_paths", o.solve_infeasible_paths);
  o.tuned_ipopt = b.get<bool>("tuned_ipopt", o.tuned_ipopt);
  // Fast verdicts (motion::BoundOptions, docs/benchmarks.md "Path verdicts").
  o.sequence_stall_iterations = b.get<int>("sequence_stall_iterations", o.sequence_stall_iterations);
  o.path_stall_iterations = b.get<int>("path_stall_iterations", o.path_stall_iterations);
  o.stall_reduction = b.get<double>("stall_reduction", o.stall_reduction);
  o.sequence_max_iterations = b.get<int>("sequence_max_iterations", o.sequence_max_iterations);
  o.path_max_iterations = b.get<int>("path_max_iterations", o.path_max_iterations);
  for (const char* k : {"sequence_stall_iterations", "path_stall_iterations", "sequence_max_iterations", "path_max_iterations"}) {
    if (b.get<int>(k, 0) < 0) b[k].fail("expected an integer >= 0 (0: off)");
  }
  if (!(o.stall_reduction > 0.0 && o.stall_reduction < 1.0)) b["stall_reduction"].fail("expected a number in (0, 1)");
  if (o.steps_per_phase < 1 || o.steps_per_phase > 100) b["steps_per_phase"].fail(core::expected_got("an integer in 1..100", std::to_string(o.steps_per_phase)));
  if (!(o.phase_duration > 0)) b["phase_duration"].fail("expected a positive duration in seconds");
  if (!(o.feasibility_tolerance > 0)) b["feasibility_tolerance"].fail("expected a positive tolerance");
  if (o.solver_options.max_iterations < 1) b["max_iterations"].fail("expected a positive integer");
  if (!solvers::solver_registry().contains(o.solver)) {
    b["solver"].fail("unknown solver backend '" + o.solver + "' (known: " + solvers::solver_registry().joined_names() + ")");
  }
  return o;
}

}  // namespace

PlannerConfig parse_planner_config(const core::ConfigNode& root) {
  root.require_only_keys({"search", "bounds"});
  PlannerConfig c;
  c.source = root.file();
  c.search = logic::parse_search_options(root["search"]);
  if (auto b = root.find("bounds")) c.bounds = parse_bounds(*b);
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

PlanResult plan_scene(const PlanningScene& scene, const PlannerConfig& config, logic::Predictor* predictor,
                      const PlanProgress& progress) {
  core::Stopwatch watch;
  PlanResult out;
  out.scene = scene.name;
  out.strategy = config.search.strategy;
  auto task = std::make_shared<logic::Task>(scene.domain->make_task(scene));
  out.task = task;
  SceneEvaluator evaluator(scene, *task, config.bounds);
  if (progress) evaluator.set_on_solve([&](const EvaluatorCounters& c) { progress(c, watch.seconds()); });
  auto strategy = logic::make_search_strategy(config.search, core::InputLocation{config.source, 0, 0, "search.strategy"});
  logic::SearchInputs inputs;
  inputs.task = task.get();
  inputs.evaluator = &evaluator;
  inputs.predictor = predictor;
  out.search = strategy->search(inputs);
  out.solved = out.search.solved();
  switch (out.search.status) {
    case logic::SearchStatus::kSolved: out.status = "solved"; break;
    case logic::SearchStatus::kExhausted: out.status = "infeasible"; break;
    case logic::SearchStatus::kBudgetExhausted: out.status = "budget"; break;
    case logic::SearchStatus::kInterrupted: out.status = "interrupted"; break;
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
  return 3;
}

}  // namespace dvr::planning
