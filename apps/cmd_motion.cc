// `dvr motion solve SCENE` solves a motion scene (domains/pick_place/motion_scenes/*.yaml) at a bound level and
// prints the verdict (bound options and solver attempts per level: motion/configs/bounds.yaml,
// embedded, or --config FILE on top of it; --solver ID picks one backend for every level); `dvr motion render SCENE -o sheet.png` solves the path and writes the
// contact sheet of top-down key frames with the gripper paths. Exit code 0 when feasible, 3 when
// the scene is infeasible (a normal outcome, not an error), 2 for bad input.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "domains/pick_place/motion_scene.h"
#include "motion/bounds.h"
#include "motion/trajectory.h"

namespace dvr::apps {
namespace {

struct MotionArgs {
  std::string scene;
  std::string level = "path";
  std::string config;   // bound options file (default: the embedded motion/configs/bounds.yaml)
  std::string solver;   // empty: the config's levels
  int steps = 0;        // 0: the config's steps_per_phase
  std::string json;
  std::string png;
  int tile = 160;
  int verbosity = 0;
  int actions = 0;  // 0: all
  int max_iterations = 0;  // 0: the attempt's or the backend's own default
  std::vector<std::string> backend;  // key=value
  bool solve_infeasible_path = false;
};

motion::BoundLevel parse_level(const std::string& s) {
  if (s == "pose") return motion::BoundLevel::kPose;
  if (s == "sequence") return motion::BoundLevel::kSequence;
  if (s == "path") return motion::BoundLevel::kPath;
  throw core::InputError({"", 0, 0, "--level"}, core::expected_got("pose, sequence or path", "'" + s + "'"));
}

int run(const MotionArgs& a, bool render) {
  const domains::pick_place::MotionScene scene = domains::pick_place::load_motion_scene(a.scene);
  motion::BoundOptions options = a.config.empty() ? motion::default_bound_options() : motion::load_bound_options(a.config);
  if (!a.solver.empty()) options.use_backend(a.solver, "--solver");
  if (a.steps > 0) options.steps_per_phase = a.steps;
  options.solver_options.verbosity = a.verbosity;
  if (a.max_iterations > 0) options.solver_options.max_iterations = a.max_iterations;
  if (a.solve_infeasible_path) options.solve_infeasible_paths = true;
  for (const std::string& kv : a.backend) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw core::InputError({"", 0, 0, "--backend-option"}, core::expected_got("key=value", "'" + kv + "'"));
    }
    options.solver_options.backend[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  const int all = static_cast<int>(scene.actions.size());
  if (a.actions > all) {
    throw core::InputError({a.scene, 0, 0, "--actions"},
                           core::expected_got("at most " + std::to_string(all) + " actions", std::to_string(a.actions)));
  }
  const int n = a.actions > 0 ? a.actions : all;
  const motion::BoundLevel level = render ? motion::BoundLevel::kPath : parse_level(a.level);
  // Fail on an unwritable output before solving, not after.
  if (!a.json.empty()) core::require_writable(a.json);
  if (!a.png.empty()) core::require_writable(a.png);
  if (a.verbosity >= 1) {
    std::cout << "solver attempts (" << motion::to_string(level) << " level): " << options.levels.at(level).describe()
              << '\n';
  }
  const motion::BoundResult r = motion::solve_bound(level, scene.builder(), n, options);
  std::cout << scene.name << ":";
  for (int i = 0; i < n; ++i) std::cout << ' ' << scene.actions[static_cast<std::size_t>(i)].describe();
  std::cout << '\n' << r.summary() << '\n';
  if (!a.json.empty()) {
    motion::Trajectory t = motion::make_trajectory(r, scene.world, scene.name);
    for (int i = 0; i < n; ++i) t.actions.push_back(scene.actions[static_cast<std::size_t>(i)].describe());
    t.write_json(a.json);
    std::cout << "trajectory: " << a.json << '\n';
  }
  if (!a.png.empty()) {
    motion::render_contact_sheet(r, scene.world, a.png, a.tile);
    std::cout << "contact sheet: " << a.png << '\n';
  }
  return r.feasible ? 0 : 3;
}

void add_motion(CLI::App& root, CommandContext& context) {
  CLI::App* motion = root.add_subcommand("motion", "path optimization of motion scenes");
  motion->require_subcommand(1);
  auto args = std::make_shared<MotionArgs>();
  auto common = [args](CLI::App* c) {
    c->add_option("scene", args->scene, "scene file (domains/pick_place/motion_scenes/*.yaml)")->required()->check(CLI::ExistingFile);
    c->add_option("--config", args->config,
                  "bound options file (YAML, motion/configs/bounds.yaml format; default: that file, built in)")
        ->check(CLI::ExistingFile);
    c->add_option("--solver", args->solver,
                  "one NLP backend for every level (ipopt, nlopt/slsqp, ceres/auglag, ...), with the attempts "
                  "the config lists for it under `backends` (default: the config's `levels`)");
    c->add_option("--steps", args->steps, "slices per phase at the path level (default: the config's, 10)")
        ->check(CLI::Range(1, 100));
    c->add_option("--json", args->json, "write the trajectory as JSON");
    c->add_option("--actions", args->actions, "solve only the first N actions (default: all)")->check(CLI::Range(1, 1000));
    c->add_option("--verbosity", args->verbosity, "solver verbosity (0 silent, 1 summary, 2+ backend output)");
    c->add_option("--max-iterations", args->max_iterations,
                  "iteration limit of every solver attempt that sets none (default: the backend's own, "
                  "ipopt 1000 iterations, ceres/auglag 5000 inner steps, nlopt/* 3000 evaluations)")
        ->check(CLI::Range(1, 1000000));
    c->add_option("--backend-option", args->backend,
                  "backend option key=value for every solver attempt, replacing the attempt's value (repeatable)");
  };
  CLI::App* solve = motion->add_subcommand("solve", "solve a scene at a bound level and print the verdict");
  common(solve);
  solve->add_option("--level", args->level, "pose, sequence or path");
  solve->add_option("--render", args->png, "also write the contact sheet PNG (path level)");
  solve->add_flag("--solve-infeasible-path", args->solve_infeasible_path,
                  "solve the path even when its sequence bound is infeasible (default: that verdict decides)");
  solve->callback([args, &context] { context.exit_code = run(*args, false); });
  CLI::App* render = motion->add_subcommand("render", "solve the path and write a contact sheet PNG");
  common(render);
  render->add_option("-o,--output", args->png, "PNG file")->required();
  render->add_option("--tile", args->tile, "tile width in pixels")->check(CLI::Range(32, 1024));
  render->callback([args, &context] { context.exit_code = run(*args, true); });
}

}  // namespace
DVR_REGISTER_COMMAND(add_motion);
}  // namespace dvr::apps
