// Path verdicts, fast settings vs a full-budget reference (docs/benchmarks.md, "Path verdicts").
// Samples pick-and-place scenes in three families (the sampler's default ranges; low boxes of
// 3-4.4 cm; flat, elongated boxes reachable by one arm with the goal at the other arm), picks
// action sequences per scene (direct pick-place in a random arm and mode, handovers, the
// occupied-goal sequences), and decides each sequence's path verdict twice, each time with a
// fresh SceneEvaluator (no cache shared between sequences):
//   fast:      the planner configuration (--config, default domains/pick_place/planner.yaml) as
//              the search uses it: sequence bound, then the path when the bound is feasible;
//   reference: the path always solved (solve_infeasible_paths), no key collisions, initialized
//              from the sequence bound's keys, --reference-iterations (3000) per attempt with
//              the tuned Ipopt options and then, when that is not feasible, Ipopt's defaults
//              (feasible when either is: at least as strong as the defaults alone).
// Prints a confusion matrix (fast vs reference) per category and overall, and the median and
// worst seconds of the fast infeasible and feasible verdicts. Reference results are cached in
// --reference FILE (tab-separated, appended as they are computed) so that several fast
// configurations can be compared against one reference run, and an interrupted run resumes.
//   verdict_bench --default 30 --low 8 --elongated 8 --seed 7 --reference ref.tsv [--config F]
//                 [--csv rows.tsv] [--only-reference]
#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/allocator.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/stopwatch.h"
#include "domains/pick_place/sampler.h"
#include "domains/pick_place/skills.h"
#include "planning/evaluator.h"
#include "planning/planner.h"
#include "planning/scene.h"

using namespace dvr;
namespace pp = dvr::domains::pick_place;

namespace {

struct Case {
  std::string scene_name;
  std::string family;
  std::string category;  // direct, occupied, handover, low, low-handover, flat-handover, ...
  std::string yaml;
  std::vector<std::string> actions;
  std::string key() const {
    std::string k = scene_name;
    for (const std::string& a : actions) k += " " + a;
    return k;
  }
};

struct Verdict {
  bool feasible = false;
  double seconds = 0.0;
  double cpu_seconds = 0.0;  // process CPU time (the machine is shared; single-threaded solves)
  long path_iterations = 0;  // of the path solve (0 when the sequence bound decided)
  bool decided_by_sequence = false;
  bool pose_feasible = true;  // the pose-bound chain (what multibound prunes with)
  bool fallback = false;      // decided by a later attempt than the first of the path plan
  std::string reason;
};

std::string action(const std::string& op, const std::string& arm, const std::string& object, const std::string& last) {
  return "(" + op + " " + arm + " " + object + " " + last + ")";
}
std::string mode(long k) { return "m" + std::to_string(k); }
std::string other(const std::string& arm) { return arm == "left" ? "right" : "left"; }
std::string arm(core::Rng& rng) { return rng.integer(0, 1) ? "right" : "left"; }

// A flat, elongated box b1 (long side 0.14-0.26 m, short side 0.03-0.06, height 0.03-0.08)
// reachable by one arm only, the goal square reachable by the other arm only: a handover scene.
pp::SceneParams elongated_scene(core::Rng& rng) {
  pp::SceneParams p;
  pp::ObjectParams o;
  auto q = [](double v) { return std::round(v * 1e4) / 1e4 + 0.0; };
  const bool left = rng.integer(0, 1) == 0;
  o.size = {q(rng.uniform(0.14, 0.26)), q(rng.uniform(0.03, 0.06)), q(rng.uniform(0.03, 0.08))};
  o.yaw = std::round(rng.uniform(-0.5, 0.5) * 1e3) / 1e3 + 0.0;
  o.x = q((left ? -1 : 1) * rng.uniform(0.85, 1.0));
  o.y = q(rng.uniform(0.0, 0.35));
  p.objects.push_back(o);
  p.goal_x = q((left ? 1 : -1) * rng.uniform(0.85, 1.0));
  p.goal_y = q(rng.uniform(0.0, 0.35));
  p.goal_half = 0.05;
  return p;
}

std::vector<Case> make_cases(int n_default, int n_low, int n_elongated, std::uint64_t seed) {
  std::vector<Case> out;
  core::Rng pick(seed * 7919 + 1);
  auto add = [&](const std::string& name, const std::string& family, const std::string& yaml, const std::string& category,
                 std::vector<std::string> actions) {
    out.push_back(Case{name, family, category, yaml, std::move(actions)});
  };
  auto direct = [&](const std::string& name, const std::string& family, const std::string& yaml, const std::string& cat) {
    const std::string a = arm(pick);
    add(name, family, yaml, cat, {action("grasp", a, "b1", mode(pick.integer(1, 4))), action("place", a, "b1", "goal")});
  };
  auto handover = [&](const std::string& name, const std::string& family, const std::string& yaml, const std::string& cat,
                      const std::string& first) {
    add(name, family, yaml, cat,
        {action("grasp", first, "b1", mode(pick.integer(1, 4))), action("grasp", other(first), "b1", mode(pick.integer(1, 4))),
         action("place", other(first), "b1", "goal")});
  };
  pp::SamplerOptions options;  // the sampler's default ranges, two boxes, half the goals occupied
  for (int i = 0; i < n_default; ++i) {
    const pp::SceneParams p = pp::sample_scene(options, seed, static_cast<std::uint64_t>(i));
    const std::string name = "default_" + pp::scene_name(seed, static_cast<std::uint64_t>(i));
    const std::string yaml = pp::scene_yaml(p, name);
    direct(name, "default", yaml, p.goal_occupied() ? "occupied-direct" : "direct");
    direct(name, "default", yaml, p.goal_occupied() ? "occupied-direct" : "direct");
    const pp::ArmReach r = pp::object_reach(p.objects[0]);
    handover(name, "default", yaml, "handover", r.left && !r.right ? "left" : r.right && !r.left ? "right" : arm(pick));
    if (p.goal_occupied()) {
      const std::string a = arm(pick), b = arm(pick);
      add(name, "default", yaml, "occupied-4",
          {action("grasp", a, "b2", mode(pick.integer(1, 4))), action("place", a, "b2", "table"),
           action("grasp", b, "b1", mode(pick.integer(1, 4))), action("place", b, "b1", "goal")});
      add(name, "default", yaml, "occupied-3",
          {action("grasp", a, "b2", mode(pick.integer(1, 4))), action("grasp", other(a), "b1", mode(pick.integer(1, 4))),
           action("place", other(a), "b1", "goal")});
    }
  }
  pp::SamplerOptions low = options;
  low.objects = 1;
  low.box_height = {0.03, 0.044};
  low.occupied_fraction = 0.0;
  for (int i = 0; i < n_low; ++i) {
    const pp::SceneParams p = pp::sample_scene(low, seed + 1, static_cast<std::uint64_t>(i));
    const std::string name = "low_" + pp::scene_name(seed + 1, static_cast<std::uint64_t>(i));
    const std::string yaml = pp::scene_yaml(p, name);
    const pp::ArmReach r = pp::object_reach(p.objects[0]);
    const pp::ArmReach g = pp::goal_reach(p);
    // A direct sequence with an arm that reaches both when there is one, so that low boxes are
    // tested where only the grasp can fail.
    const std::string a = r.left && g.left ? "left" : r.right && g.right ? "right" : arm(pick);
    add(name, "low", yaml, "low-direct", {action("grasp", a, "b1", mode(pick.integer(1, 4))), action("place", a, "b1", "goal")});
    direct(name, "low", yaml, "low-direct");
    handover(name, "low", yaml, "low-handover", r.left && !r.right ? "left" : r.right && !r.left ? "right" : arm(pick));
  }
  for (int i = 0; i < n_elongated; ++i) {
    core::Rng rng = core::Rng(seed + 2).fork(static_cast<std::uint64_t>(i));
    const pp::SceneParams p = elongated_scene(rng);
    const std::string name = "flat_" + pp::scene_name(seed + 2, static_cast<std::uint64_t>(i));
    const std::string yaml = pp::scene_yaml(p, name);
    const std::string first = p.objects[0].x < 0 ? "left" : "right";
    direct(name, "elongated", yaml, "flat-direct");
    // Both closing axes across the short side (modes 3, 4), in random directions, and one random.
    add(name, "elongated", yaml, "flat-handover",
        {action("grasp", first, "b1", mode(pick.integer(3, 4))), action("grasp", other(first), "b1", mode(pick.integer(3, 4))),
         action("place", other(first), "b1", "goal")});
    handover(name, "elongated", yaml, "flat-handover", first);
  }
  return out;
}

// prefixes: as breadth-first search with `prune: sequence` sees a sequence, infeasible when the
// sequence bound of any proper prefix is (its subtree is cut), else the path verdict.
Verdict decide(const Case& c, const motion::BoundOptions& options, bool prefixes = false) {
  const planning::PlanningScene scene = planning::planning_scene_from_string(c.yaml, c.scene_name, ".");
  const logic::Task task = scene.domain->make_task(scene);
  std::vector<logic::ActionId> sequence;
  for (const std::string& a : c.actions) sequence.push_back(task.find_action(a));
  planning::SceneEvaluator evaluator(scene, task, options);
  core::Stopwatch watch;
  const std::clock_t cpu = std::clock();
  Verdict v;
  bool pruned = false;
  for (std::size_t k = 1; prefixes && k < sequence.size() && !pruned; ++k) {
    const std::vector<logic::ActionId> prefix(sequence.begin(), sequence.begin() + static_cast<long>(k));
    const logic::Evaluation p = evaluator.evaluate(task, prefix, core::BoundLevel::kSequence, core::Deadline());
    if (!p.feasible) {
      v.reason = "prefix of " + std::to_string(k) + " actions: " + p.reason;
      v.decided_by_sequence = true;
      pruned = true;
    }
  }
  if (!pruned) {
    const logic::Evaluation e = evaluator.evaluate(task, sequence, core::BoundLevel::kPath, core::Deadline());
    v.feasible = e.feasible;
    v.reason = e.reason;
    v.decided_by_sequence = evaluator.counters().decided[static_cast<std::size_t>(core::BoundLevel::kPath)] > 0;
    if (auto solved = evaluator.solved_path(sequence)) {
      v.path_iterations = solved->solver.iterations;
      v.fallback = solved->deciding_attempt > 0;
    }
  }
  v.seconds = watch.seconds();
  v.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  // The pose-bound chain (what multibound prunes with), not part of the verdict's time.
  if (prefixes) v.pose_feasible = evaluator.evaluate(task, sequence, core::BoundLevel::kPose, core::Deadline()).feasible;
  return v;
}

// How often a handover is feasible: per scene, the 32 sequences (grasp A b1 mK) (grasp B b1 mL)
// (place B b1 goal), B != A, in order of their sequence-bound cost among the sequence-feasible
// ones, until one path is feasible (the planner's settings).
struct HandoverStats {
  int scenes = 0, feasible = 0, needed = 0, needed_feasible = 0, tall = 0, tall_feasible = 0;
};

void handover_frequency(const std::vector<std::pair<std::string, std::string>>& scenes, const motion::BoundOptions& options,
                        HandoverStats& stats) {
  for (const auto& [name, yaml] : scenes) {
    const planning::PlanningScene scene = planning::planning_scene_from_string(yaml, name, ".");
    const logic::Task task = scene.domain->make_task(scene);
    planning::SceneEvaluator evaluator(scene, task, options);
    std::vector<std::pair<double, std::vector<logic::ActionId>>> candidates;
    for (const std::string a : {"left", "right"}) {
      const std::string b = other(a);
      for (int k = 1; k <= 4; ++k) {
        for (int l = 1; l <= 4; ++l) {
          const std::vector<logic::ActionId> seq = {task.find_action(action("grasp", a, "b1", mode(k))),
                                                    task.find_action(action("grasp", b, "b1", mode(l))),
                                                    task.find_action(action("place", b, "b1", "goal"))};
          const logic::Evaluation e = evaluator.evaluate(task, seq, core::BoundLevel::kSequence, core::Deadline());
          if (e.feasible) candidates.emplace_back(e.cost, seq);
        }
      }
    }
    std::sort(candidates.begin(), candidates.end());
    bool found = false;
    for (const auto& [cost, seq] : candidates) {
      if (evaluator.evaluate(task, seq, core::BoundLevel::kPath, core::Deadline()).feasible) {
        found = true;
        break;
      }
    }
    // Whether a handover is needed (the reach model of the sampler: b1 and the goal each within
    // reach of one arm, not the same one) and whether b1 is tall enough for the side variant.
    const Eigen::Vector3d size = scene.world.object_size("b1");
    const bool tall = pp::side_handover_possible(scene.world, "b1", 0.01);
    const std::string line = yaml.substr(0, yaml.find("\nname:"));
    const bool needed = line.find("b1 by the left arm only, the goal by the right arm only") != std::string::npos ||
                        line.find("b1 by the right arm only, the goal by the left arm only") != std::string::npos;
    ++stats.scenes;
    stats.feasible += found;
    stats.needed += needed;
    stats.needed_feasible += needed && found;
    stats.tall += tall;
    stats.tall_feasible += tall && found;
    std::fprintf(stderr, "handover %s: %s (%zu sequence-feasible of 32; b1 %.3f x %.3f x %.3f%s%s)\n", name.c_str(),
                 found ? "feasible" : "infeasible", candidates.size(), size.x(), size.y(), size.z(), tall ? ", side" : ", top-top",
                 needed ? ", needed" : "");
  }
}

// The grasp model on boxes of every height (--grasp-sweep): a 5 x 4 cm box of height h at
// (0.45, 0.15), picked by the right arm in each mode and placed on the goal at (0.55, 0.35); per
// path: verdict, collision re-check, and from forward kinematics of the URDF's finger boxes
// (0.018 x 0.015 x 0.045 m, centred 0.0233 below and 0.0075 outside each finger joint) the
// smallest overlap of the fingers with the box's sides below its top and the smallest clearance
// of the fingertips above the table, over the slices from the grasp to the placement.
void grasp_sweep(const motion::BoundOptions& options) {
  std::printf("%-7s %-5s %-9s %-10s %-12s %-14s %s\n", "height", "mode", "path", "collisions", "overlap_min",
              "tip_above_table", "iterations");
  for (double h = 0.03; h <= 0.1201; h += 0.01) {
    char yaml[4096];
    std::snprintf(yaml, sizeof yaml,
                  "name: sweep\ndomain: pick_place\nworld:\n  name: sweep\n  frames:\n    - {name: table, parent: world, pose: "
                  "{xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, "
                  "1.24, 0.1]}}]}\n  robots:\n    - {urdf: \"dvr:panda.urdf\", prefix: left_, parent: table, pose: {xyz: "
                  "[-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n    - {urdf: "
                  "\"dvr:panda.urdf\", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, "
                  "1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n  objects:\n    - {name: b1, parent: "
                  "table, pose: {xyz: [0.45, 0.15, %.4f]}, shapes: [{shape: {type: box, size: [0.05, 0.04, %.4f]}}]}\n"
                  "regions:\n  goal: {surface: table, center: [0.55, 0.35], half: [0.05, 0.05]}\ngoal: {object: b1, region: "
                  "goal}\n",
                  0.5 * h, h);
    const planning::PlanningScene scene = planning::planning_scene_from_string(yaml, "sweep", ".");
    const logic::Task task = scene.domain->make_task(scene);
    for (int m = 1; m <= 4; ++m) {
      const std::vector<logic::ActionId> seq = {task.find_action(action("grasp", "right", "b1", mode(m))),
                                                task.find_action(action("place", "right", "b1", "goal"))};
      const motion::SpecBuilder build = [&](int n) { return scene.domain->spec(scene, task, seq, n); };
      const motion::BoundResult path = motion::solve_path(build, 2, options);
      double overlap = 1e9, tip = 1e9;
      bool clear = false;
      if (path.feasible) {
        clear = path.problem->collision_violations(path.solver.x, options.feasibility_tolerance).empty() &&
                scene.domain->check_solution(scene, task, seq, path).empty();
        for (int t = path.problem->switch_slice(0); t <= path.problem->switch_slice(1); ++t) {
          geometry::KinematicTree tree;
          Eigen::VectorXd q;
          path.problem->slice_kinematics(path.solver.x, t, tree, q);
          const Eigen::Isometry3d box = tree.pose(tree.frame_index("b1")).inverse(Eigen::Isometry);
          const double table = tree.pose(tree.frame_index("table")).translation().z();
          for (const auto& [finger, side] : {std::pair<const char*, double>{"right_finger_left", 1.0},
                                             std::pair<const char*, double>{"right_finger_right", -1.0}}) {
            const Eigen::Isometry3d f = tree.pose(tree.frame_index(finger));
            double lowest_box = 1e9, lowest_world = 1e9;
            for (double dx : {-0.009, 0.009}) {
              for (double dy : {-0.0075, 0.0075}) {
                for (double dz : {-0.0225, 0.0225}) {
                  const Eigen::Vector3d c = f * Eigen::Vector3d(dx, side * 0.0075 + dy, 0.0233 + dz);
                  lowest_box = std::min(lowest_box, (box * c).z());
                  lowest_world = std::min(lowest_world, c.z());
                }
              }
            }
            overlap = std::min(overlap, 0.5 * h - lowest_box);
            if (t == path.problem->switch_slice(0) || t == path.problem->switch_slice(1)) {
              tip = std::min(tip, lowest_world - table);
            }
          }
        }
      }
      std::printf("%-7.3f %-5d %-9s %-10s %-12s %-14s %d\n", h, m, path.feasible ? "feasible" : "infeasible",
                  path.feasible ? (clear ? "none" : "SOME") : "-",
                  path.feasible ? std::to_string(overlap).substr(0, 6).c_str() : "-",
                  path.feasible ? std::to_string(tip).substr(0, 6).c_str() : "-", path.solver.iterations);
    }
  }
}

std::map<std::string, Verdict> load_reference(const std::string& path) {
  std::map<std::string, Verdict> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string key, verdict, seconds;
    if (!std::getline(f, key, '\t') || !std::getline(f, verdict, '\t') || !std::getline(f, seconds, '\t')) continue;
    Verdict v;
    v.feasible = verdict == "feasible";
    v.seconds = std::stod(seconds);
    std::getline(f, v.reason);
    out[key] = v;
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double worst(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\t', ' ');
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  dvr::core::keep_freed_memory();  // as dvr does (core/allocator.h)
  CLI::App app{"path verdicts: fast planner settings vs a full-budget reference"};
  int n_default = 30, n_low = 8, n_elongated = 8;
  std::uint64_t seed = 7;
  std::string config, reference_path, csv;
  int reference_iterations = 3000;
  double reference_time_limit = 300.0;
  bool only_reference = false, list = false, prefixes = true;
  int handover_default = 0, handover_elongated = 0;
  bool sweep = false;
  std::string dump;
  std::string one_scene, one_actions;
  int one_level = 2, verbosity = 0;
  app.add_option("--default", n_default, "scenes with the sampler's default ranges")->check(CLI::Range(0, 100000));
  app.add_option("--low", n_low, "scenes with one low box (3-4.4 cm)")->check(CLI::Range(0, 100000));
  app.add_option("--elongated", n_elongated, "handover scenes with one flat, elongated box")->check(CLI::Range(0, 100000));
  app.add_option("--seed", seed, "seed of the scenes and the sequence choice");
  app.add_option("--config", config, "planner configuration of the fast verdicts (default: the domain's)");
  app.add_option("--reference", reference_path, "reference cache file (tab-separated; appended)");
  app.add_option("--reference-iterations", reference_iterations, "Ipopt iteration limit of the reference")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--reference-time-limit", reference_time_limit, "wall-clock seconds per reference solve attempt (0: none)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--csv", csv, "write one tab-separated row per sequence");
  app.add_flag("--only-reference", only_reference, "compute missing reference verdicts only");
  app.add_option("--prefixes", prefixes, "fast verdicts: infeasible when a proper prefix's sequence bound is (bfs pruning; default 1)");
  app.add_option("--handover-default", handover_default, "handover frequency on this many default-range scenes (then exit)");
  app.add_option("--handover-elongated", handover_elongated, "... and on this many flat, elongated-box scenes");
  app.add_flag("--grasp-sweep", sweep, "the grasp model on 3-12 cm boxes in every mode (then exit)");
  app.add_option("--dump", dump, "with --list: write each scene as DIR/<scene>.yaml");
  app.add_flag("--list", list, "list the sequences (category, scene, actions) and the scene files' text to stdout");
  app.add_option("--one", one_scene, "investigate one sequence of this planning scene file (with --actions)");
  app.add_option("--actions", one_actions, "the sequence for --one, e.g. \"(grasp right b1 m1) (place right b1 goal)\"");
  app.add_option("--level", one_level, "--one: 1 sequence bound, 2 path (default)");
  app.add_option("--verbosity", verbosity, "--one: solver verbosity");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!one_scene.empty()) {
      const planning::PlanningScene scene = planning::load_planning_scene(one_scene);
      const planning::PlannerConfig planner =
          config.empty() ? planning::default_planner_config(*scene.domain) : planning::load_planner_config(config);
      motion::BoundOptions o = planner.bounds;
      o.solver_options.verbosity = verbosity;
      o.solve_infeasible_paths = true;
      const logic::Task task = scene.domain->make_task(scene);
      std::vector<logic::ActionId> sequence;
      std::istringstream in(one_actions);
      std::string token, current;
      while (in >> token) {
        current += (current.empty() ? "" : " ") + token;
        if (token.back() == ')') {
          sequence.push_back(task.find_action(current));
          current.clear();
        }
      }
      const motion::SpecBuilder build = [&](int n) { return scene.domain->spec(scene, task, sequence, n); };
      const int n = static_cast<int>(sequence.size());
      const motion::BoundResult seq = motion::solve_sequence_bound(build, n, o);
      std::printf("%s\n", seq.summary().c_str());
      auto report = [&](const motion::BoundResult& r) {
        if (!r.problem || r.solver.x.empty()) return;
        for (const auto& v : r.problem->collision_violations(r.solver.x, o.feasibility_tolerance)) {
          std::printf("  collision %s @%d: %.4f%s\n", v.pair.c_str(), v.slice, v.distance, v.has_row ? " (row)" : "");
        }
      };
      report(seq);
      if (one_level >= 2) {
        const motion::BoundResult path = motion::solve_path(build, n, o, &seq);
        std::printf("%s\n", path.summary().c_str());
        report(path);
      }
      return 0;
    }
    if (sweep) {
      grasp_sweep((config.empty() ? planning::default_planner_config(*planning::find_domain("pick_place"))
                                  : planning::load_planner_config(config))
                      .bounds);
      return 0;
    }
    if (handover_default > 0 || handover_elongated > 0) {
      const planning::PlannerConfig planner =
          config.empty() ? planning::default_planner_config(*planning::find_domain("pick_place"))
                         : planning::load_planner_config(config);
      std::vector<std::pair<std::string, std::string>> def, flat;
      pp::SamplerOptions options;
      options.objects = 1;  // b1 alone: whether the handover itself is possible
      for (int i = 0; i < handover_default; ++i) {
        const std::string name = "hdefault_" + pp::scene_name(seed + 3, static_cast<std::uint64_t>(i));
        def.emplace_back(name, pp::scene_yaml(pp::sample_scene(options, seed + 3, static_cast<std::uint64_t>(i)), name));
      }
      for (int i = 0; i < handover_elongated; ++i) {
        core::Rng rng = core::Rng(seed + 4).fork(static_cast<std::uint64_t>(i));
        const std::string name = "hflat_" + pp::scene_name(seed + 4, static_cast<std::uint64_t>(i));
        flat.emplace_back(name, pp::scene_yaml(elongated_scene(rng), name));
      }
      HandoverStats a, b;
      handover_frequency(def, planner.bounds, a);
      handover_frequency(flat, planner.bounds, b);
      std::printf("handover feasible (one box b1; 32 handover sequences per scene, seed %llu):\n",
                  static_cast<unsigned long long>(seed));
      std::printf("  default ranges: %d of %d scenes; of the %d that need one (b1 and the goal each reachable by "
                  "the other arm only) %d; of the %d with b1 >= 9 cm (side variant) %d\n",
                  a.feasible, a.scenes, a.needed, a.needed_feasible, a.tall, a.tall_feasible);
      std::printf("  flat, elongated boxes (top-top variant): %d of %d scenes\n", b.feasible, b.scenes);
      return 0;
    }
    const std::vector<Case> cases = make_cases(n_default, n_low, n_elongated, seed);
    if (list) {
      for (std::size_t i = 0; i < cases.size(); ++i) {
        std::printf("%zu\t%s\t%s\n", i + 1, cases[i].category.c_str(), cases[i].key().c_str());
        if (!dump.empty()) std::ofstream(dump + "/" + cases[i].scene_name + ".yaml") << cases[i].yaml;
      }
      return 0;
    }
    const planning::PlannerConfig planner =
        config.empty() ? planning::default_planner_config(*planning::find_domain("pick_place"))
                       : planning::load_planner_config(config);
    motion::BoundOptions ref_options = planner.bounds;
    ref_options.solve_infeasible_paths = true;
    ref_options.key_collisions = false;
    // The reference: the shipped default attempts (Ipopt; tuned path options, then Ipopt's
    // defaults), no stall detection, no kept iterates, a large iteration limit.
    ref_options.levels = motion::default_bound_options().levels;
    ref_options.solver_options.max_iterations = reference_iterations;
    ref_options.solver_options.time_limit_seconds = reference_time_limit;
    ref_options.solver_options.backend.clear();

    if (reference_path.empty()) throw core::InputError({"", 0, 0, "--reference"}, "the verdict table needs --reference FILE");
    std::map<std::string, Verdict> reference = load_reference(reference_path);
    std::ofstream ref_out(reference_path, std::ios::app);
    std::fprintf(stderr, "%zu sequences, %zu reference verdicts cached\n", cases.size(), reference.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const Case& c = cases[i];
      if (reference.count(c.key())) continue;
      const Verdict v = decide(c, ref_options);
      reference[c.key()] = v;
      ref_out << c.key() << '\t' << (v.feasible ? "feasible" : "infeasible") << '\t' << v.seconds << '\t'
              << one_line(v.reason) << '\n';
      ref_out.flush();
      std::fprintf(stderr, "reference %zu/%zu: %s: %s, %.1f s\n", i + 1, cases.size(), c.key().c_str(),
                   v.feasible ? "feasible" : "infeasible", v.seconds);
    }
    if (only_reference) return 0;

    std::ofstream rows;
    if (!csv.empty()) {
      rows.open(csv);
      rows << "scene\tcategory\tsequence\tfast\tfast_s\tdecided_by_sequence\tpose\treference\treference_s\tpath_iterations\tfallback\tfast_cpu_s\tfast_reason\n";
    }
    // [category][fast][reference]
    std::map<std::string, std::array<std::array<int, 2>, 2>> matrix;
    std::vector<double> infeasible_s, feasible_s, infeasible_cpu, feasible_cpu;
    std::vector<std::string> lost, missed;
    int pose_lost = 0, pose_infeasible = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const Case& c = cases[i];
      const Verdict f = decide(c, planner.bounds, prefixes);
      const Verdict& r = reference.at(c.key());
      for (const std::string& cat : {c.category, std::string("all")}) ++matrix[cat][f.feasible][r.feasible];
      (f.feasible ? feasible_s : infeasible_s).push_back(f.seconds);
      (f.feasible ? feasible_cpu : infeasible_cpu).push_back(f.cpu_seconds);
      if (!f.feasible && r.feasible) lost.push_back(c.key() + ": " + f.reason);
      if (f.feasible && !r.feasible) missed.push_back(c.key());
      pose_infeasible += !f.pose_feasible;
      pose_lost += !f.pose_feasible && (r.feasible || f.feasible);
      std::fprintf(stderr, "fast %zu/%zu: %s: %s, %.2f s (reference %s)\n", i + 1, cases.size(), c.key().c_str(),
                   f.feasible ? "feasible" : "infeasible", f.seconds, r.feasible ? "feasible" : "infeasible");
      if (rows.is_open()) {
        std::string seq;
        for (const std::string& a : c.actions) seq += (seq.empty() ? "" : " ") + a;
        rows << c.scene_name << '\t' << c.category << '\t' << seq << '\t' << (f.feasible ? "feasible" : "infeasible") << '\t'
             << f.seconds << '\t' << f.decided_by_sequence << '\t' << (f.pose_feasible ? "feasible" : "infeasible") << '\t'
             << (r.feasible ? "feasible" : "infeasible") << '\t'
             << r.seconds << '\t' << f.path_iterations << '\t' << f.fallback << '\t' << f.cpu_seconds << '\t' << one_line(f.reason) << '\n';
      }
    }
    std::printf("path verdicts: %zu sequences (seed %llu; %d default, %d low, %d elongated scenes), fast = %s\n",
                cases.size(), static_cast<unsigned long long>(seed), n_default, n_low, n_elongated,
                config.empty() ? "domains/pick_place/planner.yaml" : config.c_str());
    std::printf("%-16s %9s %9s %9s %9s\n", "category", "F/ref F", "F/ref I", "I/ref F", "I/ref I");
    for (const auto& [cat, m] : matrix) {
      std::printf("%-16s %9d %9d %9d %9d\n", cat.c_str(), m[1][1], m[1][0], m[0][1], m[0][0]);
    }
    std::printf("fast infeasible verdicts: %zu, median %.2f s, worst %.2f s (CPU: median %.2f s, worst %.2f s)\n",
                infeasible_s.size(), median(infeasible_s), worst(infeasible_s), median(infeasible_cpu), worst(infeasible_cpu));
    std::printf("fast feasible verdicts:   %zu, median %.2f s, worst %.2f s (CPU: median %.2f s, worst %.2f s)\n",
                feasible_s.size(), median(feasible_s), worst(feasible_s), median(feasible_cpu), worst(feasible_cpu));
    std::vector<double> ref_inf, ref_feas;
    for (const Case& c : cases) {
      const Verdict& r = reference.at(c.key());
      (r.feasible ? ref_feas : ref_inf).push_back(r.seconds);
    }
    std::printf("reference infeasible:     %zu, median %.2f s, worst %.2f s\n", ref_inf.size(), median(ref_inf), worst(ref_inf));
    std::printf("reference feasible:       %zu, median %.2f s, worst %.2f s\n", ref_feas.size(), median(ref_feas),
                worst(ref_feas));
    std::printf("pose-bound chain infeasible: %d sequences, of which %d path-feasible (multibound would prune them)\n",
                pose_infeasible, pose_lost);
    for (const std::string& l : lost) std::printf("LOST (fast infeasible, reference feasible): %s\n", l.c_str());
    for (const std::string& m : missed) std::printf("reference missed (fast feasible, verified): %s\n", m.c_str());
    return lost.empty() ? 0 : 1;
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
