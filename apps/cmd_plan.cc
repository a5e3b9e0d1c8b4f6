// `dvr plan SCENE.yaml`: plans a planning scene end to end (planning/planner.h) with the scene's
// domain configuration or --config, prints the plan in PDDL syntax, its length, the NLPs solved
// per bound level and the time split into NLPs and search, and writes the result JSON, the
// trajectory JSON (with the actions and the goal's shapes), a contact sheet and the 3-D viewer
// page (docs/viewer.md) on request. Exit 0 solved, 3 no feasible sequence up to the
// maximum length, 4 time budget spent first, 130 interrupted, 2 bad input.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "core/progress.h"
#include "motion/trajectory.h"
#include "apps/model_predictor.h"
#include "planning/planner.h"
#include "viewer/page.h"

namespace dvr::apps {
namespace {

struct PlanArgs {
  std::string scene;
  std::string config;
  std::string strategy;
  std::string solver;  // one NLP backend for every bound level (BoundOptions::use_backend)
  int max_length = 0;
  double time_budget = -1;
  std::string json, trajectory, render, view;
  std::string model;
  int tile = 320;  // contact sheet tile width (pixels; the window is fitted to the scene)
  bool quiet = false;
};

// A one-line status on an interactive terminal, redrawn at most ten times a second.
class StatusLine {
 public:
  explicit StatusLine(bool enabled) : enabled_(enabled && isatty(fileno(stderr))) {}
  void update(const planning::EvaluatorCounters& c, double seconds) {
    if (!enabled_ || seconds - last_ < 0.1) return;
    last_ = seconds;
    std::fprintf(stderr, "\rplanning: NLPs pose %ld, sequence %ld, path %ld; %s   ", c.solves[0], c.solves[1],
                 c.solves[2], core::format_duration(seconds).c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  double last_ = -1;
};

int run(const PlanArgs& a) {
  const planning::PlanningScene scene = planning::load_planning_scene(a.scene);
  planning::PlannerConfig config =
      a.config.empty() ? planning::default_planner_config(*scene.domain) : planning::load_planner_config(a.config);
  if (!a.strategy.empty()) {
    if (!logic::search_strategies().contains(a.strategy)) {
      throw core::InputError({"", 0, 0, "--strategy"}, "unknown search strategy '" + a.strategy + "' (known: " +
                                                           logic::search_strategies().joined_names() + ")");
    }
    config.search.strategy = a.strategy;
  }
  if (a.max_length > 0) config.search.max_length = a.max_length;
  if (a.time_budget >= 0) config.search.time_budget = a.time_budget;
  if (!a.solver.empty()) config.bounds.use_backend(a.solver, "--solver");
  if (!a.view.empty()) viewer::require_available();  // before planning, not after
  for (const std::string& out : {a.json, a.trajectory, a.render, a.view}) {
    if (!out.empty()) core::require_writable(out);
  }
  const std::string model = model_for(config.search.strategy, scene.domain->name(), a.model);
  const planning::PredictorFactory predictor = model_predictor(model);
  StatusLine status(!a.quiet);
  const planning::PlanResult r = planning::plan_scene(
      scene, config, predictor, [&](const planning::EvaluatorCounters& c, double s) { status.update(c, s); });
  status.finish();

  std::cout << "scene: " << scene.name << " (" << scene.domain->name() << "), strategy " << r.strategy
            << ", max length " << config.search.max_length << (model.empty() ? "" : ", model " + model) << '\n';
  if (r.solved) {
    std::cout << "plan (" << r.length() << " actions, cost " << r.cost << "):\n";
    for (const std::string& s : r.sequence) std::cout << "  " << s << '\n';
    if (r.path) std::cout << "path solved by " << r.path->solver.solver_id << '\n';
  } else if (r.status == "infeasible") {
    std::cout << "no feasible action sequence of length <= " << config.search.max_length << '\n';
  } else if (r.status == "gave_up") {
    std::cout << "no plan found: strategy " << r.strategy << " cut sequences by a test that proves nothing (a"
              << " prediction or a pose bound), so one may still exist; a complete strategy (guided with a relaxed"
              << " threshold, multibound, bfs) decides\n";
  } else {
    std::cout << "no plan: " << (r.status == "budget" ? "the time budget ran out" : "interrupted") << " after "
              << core::format_duration(r.seconds) << '\n';
  }
  std::cout << "NLPs: pose " << r.nlps.solves[0] << ", sequence " << r.nlps.solves[1] << ", path " << r.nlps.solves[2]
            << " (infeasible " << r.nlps.infeasible[0] << " / " << r.nlps.infeasible[1] << " / " << r.nlps.infeasible[2]
            << ")\n";
  std::printf("time: %.3f s total, %.3f s in NLPs, %.3f s search", r.seconds, r.nlp_seconds, r.seconds - r.nlp_seconds);
  if (!model.empty()) {
    std::printf(" (of which %.3f s rendering the scene images, %lld predictor steps)", r.predictor_seconds,
                static_cast<long long>(r.search.counters.predictor_queries));
  }
  std::printf("\n");
  if (!a.json.empty()) {
    core::write_file_atomically(a.json, planning::plan_json(r));
    std::cout << "result: " << a.json << '\n';
  }
  if (r.solved && r.path) {
    if (!a.trajectory.empty() || !a.view.empty()) {
      motion::Trajectory t = motion::make_trajectory(*r.path, scene.world, scene.name);
      t.actions = r.sequence;
      t.goal = scene.domain->goal_shapes(scene);
      if (!a.trajectory.empty()) {
        t.write_json(a.trajectory);
        std::cout << "trajectory: " << a.trajectory << '\n';
      }
      if (!a.view.empty()) {
        viewer::write_page(t.to_json(), scene.name, a.view);
        std::cout << "viewer: " << a.view << '\n';
      }
    }
    if (!a.render.empty()) {
      motion::render_contact_sheet(*r.path, scene.world, a.render, a.tile);
      std::cout << "contact sheet: " << a.render << '\n';
    }
  }
  return planning::plan_exit_code(r);
}

void add_plan(CLI::App& root, CommandContext& context) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* plan = root.add_subcommand("plan", "plan a scene: action sequence and trajectory");
  plan->add_option("scene", args->scene, "planning scene file (e.g. domains/pick_place/scenes/direct.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  plan->add_option("--config", args->config, "planner configuration (default: the domain's planner.yaml)")
      ->check(CLI::ExistingFile);
  plan->add_option("--strategy", args->strategy, "search strategy (bfs, multibound, ...)");
  plan->add_option("--solver", args->solver,
                   "one NLP backend for every bound level (ipopt, ceres/auglag, nlopt/slsqp, ...), with the attempts "
                   "the config lists for it under bounds.backends (default: the config's levels)");
  plan->add_option("--max-length", args->max_length, "longest action sequence considered")->check(CLI::Range(1, 20));
  plan->add_option("--time-budget", args->time_budget, "seconds of wall clock (0: none)")
      ->check(CLI::Range(0.0, 1e7));
  plan->add_option("--json", args->json, "write the result as JSON");
  plan->add_option("--trajectory", args->trajectory, "write the solution's trajectory as JSON");
  plan->add_option("--render", args->render, "write a contact sheet PNG of the solution");
  plan->add_option("--tile", args->tile, "contact sheet tile width in pixels")->check(CLI::Range(32, 1024));
  plan->add_option("--view", args->view, "write the 3-D viewer page (HTML) of the solution (docs/viewer.md)");
  plan->add_option("--model", args->model, "trained model (dvr train) for the learned strategies (guided, classifier, cost)")
      ->check(CLI::ExistingFile);
  plan->add_flag("--quiet", args->quiet, "no progress line");
  plan->callback([args, &context] { context.exit_code = run(*args); });
}

}  // namespace
DVR_REGISTER_COMMAND(add_plan);
}  // namespace dvr::apps
