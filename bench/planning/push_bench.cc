// Pushing path NLPs per backend (docs/benchmarks.md, "Pushing"): solves given action sequences of
// a pushing scene at the path level with each backend, every solve with a fresh evaluator (no
// cache), and prints per backend and sequence the verdict, the iterations and the seconds, then
// the median seconds per backend over all solves. "domain" is the scene's planner configuration
// (domains/pushing/planner.yaml) as dvr plan uses it; other ids run that backend's attempts from
// the bounds file's `backends:` section (BoundOptions::use_backend).
//   push_bench SCENE.yaml --sequence "(grasp hook);(push hook_shaft box box_f4);(final box)"
//              [--sequence ...] [--backends domain,ceres/auglag] [--repeat N] [--trace]
//              [--config PLANNER.yaml] [--log-level debug]
//   push_bench SCENE.yaml --list-actions      (the grounded actions, one per line, in id order)
//   push_bench SCENE.yaml --all-sequences 4   (every goal-reaching sequence of at most 4 actions,
//              depth first in action-id order, instead of --sequence; --list-sequences prints
//              them and exits)
// --evaluation-cost N solves each sequence's bounds again directly and then times (CPU) N rounds of
// what one Newton iteration asks of the program at the solved path (every row with its Jacobian,
// then the Lagrangian Hessian with every multiplier 1): milliseconds per round, the path's
// iterations and variables. The work is the same whatever route the iterates took, so two builds
// compare by it where their solves' iteration counts differ.
// --between-slices N solves each sequence's bounds again directly and checks the feasible path's
// motion between its slices at N - 1 interior points per interval (PathProblem::
// between_slice_collisions): the (interval, pair) counts closer than the margin and touching or
// penetrating (signed distance below 0), and the closest such point; a pair entering or leaving
// its contact counts only below the contact's penetration (ContactSpec::penetration).
// --trace solves each sequence's bounds again directly and prints the path's violated rows and,
// per slice, the pushed object's pose (x, y, yaw) and the summed contact force (the object is
// the argument of the sequence's last action); then, at the solved path, every evaluator's
// analytic Jacobian and the objective's gradient against central differences (steps 1e-4, 1e-6,
// 1e-8), with the evaluators that differ most.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <cmath>

#include "core/allocator.h"
#include "core/error.h"
#include "core/log.h"
#include "geometry/kinematics.h"
#include "motion/bounds.h"
#include "motion/path_problem.h"
#include "planning/evaluator.h"
#include "planning/planner.h"
#include "planning/scene.h"
#include "solvers/assembly.h"

using namespace dvr;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    const auto b = item.find_first_not_of(' '), e = item.find_last_not_of(' ');
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The object's pose and the summed contact force at every slice of a solved path.
void print_trace(const motion::BoundResult& r, const std::string& object) {
  const motion::PathProblem& p = *r.problem;
  const int frame = p.spec().frame(object);
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  std::printf("  slice        x        y      yaw       Fx       Fy   iterations %d\n", r.solver.iterations);
  for (int t = 0; t < p.num_slices(); ++t) {
    p.slice_kinematics(r.solver.x, t, tree, q);
    const Eigen::Isometry3d& pose = tree.pose(frame);
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int c = 0; c < p.num_contacts(); ++c) {
      if (t >= p.contact_first_slice(c) && t <= p.contact_last_slice(c)) f += p.contact_values(r.solver.x, c, t).tail<3>();
    }
    std::printf("  %5d %8.4f %8.4f %8.4f %8.4f %8.4f\n", t, pose.translation().x(), pose.translation().y(),
                std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)), f.x(), f.y());
  }
}


// Central differences (step h) of every evaluator's rows against its analytic Jacobian at x, and
// the spread of two evaluations at the same point: the evaluators with the largest mismatch.
void check_derivatives(const motion::PathProblem& p, const std::vector<double>& x, double h) {
  struct Worst {
    double error;
    std::string name;
    int var;
    double analytic, numeric;
  };
  std::vector<Worst> worst;
  double max_repeat = 0.0;
  for (const auto& e : p.program().evaluators()) {
    const std::vector<int>& vars = e->variables();
    std::vector<double> xl(vars.size());
    for (std::size_t i = 0; i < vars.size(); ++i) xl[i] = x[static_cast<std::size_t>(vars[i])];
    const auto sparsity = e->jacobian_sparsity();
    const int m = e->num_rows();
    std::vector<double> rows(static_cast<std::size_t>(m)), again(rows), plus(rows), minus(rows), jac(sparsity.size());
    e->evaluate(xl.data(), rows.data(), jac.data());
    e->evaluate(xl.data(), again.data(), nullptr);
    for (int r = 0; r < m; ++r) max_repeat = std::max(max_repeat, std::abs(rows[r] - again[r]));
    std::vector<double> dense(static_cast<std::size_t>(m) * vars.size(), 0.0);
    for (std::size_t k = 0; k < sparsity.size(); ++k) dense[sparsity[k].first * vars.size() + sparsity[k].second] = jac[k];
    Worst w{0.0, e->name(), 0, 0.0, 0.0};
    for (std::size_t v = 0; v < vars.size(); ++v) {
      const double x0 = xl[v];
      xl[v] = x0 + h;
      e->evaluate(xl.data(), plus.data(), nullptr);
      xl[v] = x0 - h;
      e->evaluate(xl.data(), minus.data(), nullptr);
      xl[v] = x0;
      for (int r = 0; r < m; ++r) {
        const double fd = (plus[r] - minus[r]) / (2 * h), a = dense[r * vars.size() + v];
        const double err = std::abs(fd - a) / std::max(1.0, std::abs(a));
        if (err > w.error) w = Worst{err, e->row_label(r), static_cast<int>(v), a, fd};
      }
    }
    e->evaluate(xl.data(), rows.data(), nullptr);
    worst.push_back(w);
  }
  std::sort(worst.begin(), worst.end(), [](const Worst& a, const Worst& b) { return a.error > b.error; });
  // The assembled objective's gradient against central differences of the objective.
  solvers::ProgramAssembly assembly(p.program());
  const int n = p.program().num_variables();
  std::vector<double> g(static_cast<std::size_t>(n)), xp = x;
  assembly.evaluate(x.data(), true);
  assembly.gradient(g.data());
  double gworst = 0.0;
  int gvar = -1;
  double ga = 0.0, gf = 0.0;
  for (int v = 0; v < n; ++v) {
    const double x0 = xp[static_cast<std::size_t>(v)];
    xp[static_cast<std::size_t>(v)] = x0 + h;
    assembly.evaluate(xp.data(), false);
    const double fp = assembly.objective();
    xp[static_cast<std::size_t>(v)] = x0 - h;
    assembly.evaluate(xp.data(), false);
    const double fm = assembly.objective();
    xp[static_cast<std::size_t>(v)] = x0;
    const double fd = (fp - fm) / (2 * h), err = std::abs(fd - g[static_cast<std::size_t>(v)]) / std::max(1.0, std::abs(g[static_cast<std::size_t>(v)]));
    if (err > gworst) { gworst = err; gvar = v; ga = g[static_cast<std::size_t>(v)]; gf = fd; }
  }
  assembly.evaluate(x.data(), true);
  std::printf("  objective gradient: worst var %d (%s) analytic %.6g fd %.6g rel %.3g\n", gvar,
              gvar >= 0 ? p.program().variable(gvar).name.c_str() : "-", ga, gf, gworst);
  std::printf("  derivative check (h %.0e): largest repeat spread %.3g; worst evaluators:\n", h, max_repeat);
  for (std::size_t i = 0; i < std::min<std::size_t>(12, worst.size()); ++i) {
    const Worst& w = worst[i];
    std::printf("    %-60s var %3d  analytic %12.5g  fd %12.5g  rel %.3g\n", w.name.c_str(), w.var, w.analytic,
                w.numeric, w.error);
  }
}

// Every sequence of at most max_length actions that reaches the goal for the first time at its
// last action, depth first in action-id order.
void goal_sequences(const logic::Task& task, const logic::Word* state, int max_length,
                    std::vector<logic::ActionId>& prefix, std::vector<std::vector<logic::ActionId>>& out) {
  if (static_cast<int>(prefix.size()) >= max_length) return;
  std::vector<logic::ActionId> actions;
  task.applicable_actions(state, actions);
  std::vector<logic::Word> next(static_cast<std::size_t>(task.words()));
  for (const logic::ActionId a : actions) {
    task.apply(state, a, next.data());
    prefix.push_back(a);
    if (task.is_goal(next.data())) {
      out.push_back(prefix);
    } else {
      goal_sequences(task, next.data(), max_length, prefix, out);
    }
    prefix.pop_back();
  }
}

// CPU milliseconds per round of every row with its Jacobian and then the Lagrangian Hessian with
// every multiplier 1, at the solved path (--evaluation-cost). Multipliers of 1 give every row its
// curvature except the collision rows beyond the curvature slack (BoundOptions::
// collision_curvature_slack), so the figure is an upper bound of a solver's round.
void print_evaluation_cost(const motion::BoundResult& path, int rounds) {
  solvers::ProgramAssembly assembly(path.problem->program());
  const std::vector<double> ones(static_cast<std::size_t>(assembly.num_constraints()), 1.0);
  std::vector<double> hessian(assembly.hessian_rows().size());
  std::clock_t jacobian_ticks = 0, hessian_ticks = 0;  // CPU time: other jobs may share the machine
  const long forward_before = path.problem->forward_count();
  // Alternate between the solved point and one moved by 1e-9 per variable: the assembly skips an
  // evaluation at the point it has just evaluated, and the timing must include every row's.
  std::vector<double> moved = path.solver.x;
  for (double& v : moved) v += 1e-9;
  for (int round = 0; round < rounds; ++round) {
    const std::clock_t start = std::clock();
    assembly.evaluate(round % 2 == 0 ? path.solver.x.data() : moved.data(), true);
    const std::clock_t mid = std::clock();
    assembly.hessian(1.0, ones.data(), hessian.data());
    jacobian_ticks += mid - start;
    hessian_ticks += std::clock() - mid;
  }
  const double forwards = static_cast<double>(path.problem->forward_count() - forward_before) / rounds;
  auto ms = [&](std::clock_t ticks) { return 1e3 * static_cast<double>(ticks) / CLOCKS_PER_SEC / rounds; };
  std::printf("  evaluation: %.3f ms per Jacobian + Hessian round (Jacobian %.3f, Hessian %.3f; %.0f forward "
              "kinematics; %d rounds), path %s after %d iterations, %d variables, %d constraints, %zu Hessian "
              "entries\n",
              ms(jacobian_ticks + hessian_ticks), ms(jacobian_ticks), ms(hessian_ticks), forwards, rounds,
              path.feasible ? "feasible" : "infeasible", path.solver.iterations, assembly.num_variables(),
              assembly.num_constraints(), hessian.size());
}

void print_between_slices(const motion::BoundResult& path, int substeps) {
  const motion::PathProblem& problem = *path.problem;
  const double margin = problem.spec().collisions.margin;
  const auto near = problem.between_slice_collisions(path.solver.x, substeps, margin);
  const motion::PathProblem::CollisionViolation* closest = nullptr;
  int touching = 0;
  for (const auto& v : near) {
    if (v.distance < 0.0) ++touching;
    if (!closest || v.distance < closest->distance) closest = &v;
  }
  std::printf("  between slices (%d substeps): %zu below the margin, %d below 0", substeps, near.size(), touching);
  if (closest) {
    std::printf("; closest %.4f m, %s at slice %.2f", closest->distance, closest->pair.c_str(),
                closest->slice + closest->fraction);
  }
  std::printf("\n");
  for (const auto& v : near) {
    if (v.distance < 0.0) {
      std::printf("    %s at slice %.3f: %.4f m%s\n", v.pair.c_str(), v.slice + v.fraction, v.distance,
                  v.has_row ? " (a row at the slice)" : "");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  dvr::core::keep_freed_memory();  // as dvr does (core/allocator.h)
  CLI::App app{"pushing path NLPs per backend"};
  std::string scene_file;
  std::vector<std::string> sequences;
  std::string backends = "domain";
  int repeat = 1;
  bool trace = false;
  int evaluation_rounds = 0;
  int between_substeps = 0;
  std::string log_level = "warn";
  std::string config_file;
  app.add_option("scene", scene_file, "pushing scene file")->required()->check(CLI::ExistingFile);
  bool list_actions = false, list_sequences = false;
  app.add_option("--sequence", sequences, "actions separated by ';'");
  int all_sequences = 0;
  app.add_option("--all-sequences", all_sequences, "solve every goal-reaching sequence of at most this many actions")
      ->check(CLI::Range(1, 6))
      ->excludes("--sequence");
  app.add_flag("--list-sequences", list_sequences, "print the sequences to solve, one per line, and exit");
  app.add_flag("--list-actions", list_actions, "print the grounded actions, one name per line in id order, and exit");
  app.add_option("--backends", backends, "comma-separated: domain (the planner config) or backend ids");
  app.add_option("--repeat", repeat, "solves per sequence and backend")->check(CLI::Range(1, 100));
  app.add_option("--evaluation-cost", evaluation_rounds, "time this many Jacobian + Hessian rounds at each solved path")
      ->check(CLI::Range(0, 100000));
  app.add_option("--between-slices", between_substeps, "check each feasible path between its slices at this many substeps")
      ->check(CLI::Range(0, 1000));
  app.add_flag("--trace", trace, "print violated rows, the object's pose and the contact force per slice of each path");
  app.add_option("--config", config_file, "planner configuration (default: the domain's planner.yaml)")->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "trace, debug (every NLP's verdict and violations), info, warn, error or off");
  CLI11_PARSE(app, argc, argv);
  core::set_log_level(log_level);
  try {
    const planning::PlanningScene scene = planning::load_planning_scene(scene_file);
    const logic::Task task = scene.domain->make_task(scene);
    std::map<std::string, logic::ActionId> by_name;
    for (logic::ActionId a = 0; a < static_cast<logic::ActionId>(task.num_actions()); ++a) by_name[task.action_name(a)] = a;
    if (list_actions) {
      for (logic::ActionId a = 0; a < static_cast<logic::ActionId>(task.num_actions()); ++a) std::printf("%s\n", task.action_name(a).c_str());
      return 0;
    }
    if (all_sequences > 0) {
      // Named like --sequence arguments, so that one parse below serves both.
      std::vector<std::vector<logic::ActionId>> found;
      std::vector<logic::ActionId> prefix;
      if (!task.is_goal(task.initial_state())) goal_sequences(task, task.initial_state(), all_sequences, prefix, found);
      if (found.empty()) throw core::InputError({"", 0, 0, "--all-sequences"}, "no sequence reaches the goal");
      for (const auto& seq : found) {
        std::string name;
        for (const logic::ActionId a : seq) name += (name.empty() ? "" : ";") + task.action_name(a);
        sequences.push_back(name);
      }
      std::printf("%zu sequences of at most %d actions\n", found.size(), all_sequences);
    }
    if (sequences.empty()) throw core::InputError({"", 0, 0, "--sequence"}, "expected at least one sequence");
    std::vector<std::vector<logic::ActionId>> seqs;
    for (const std::string& s : sequences) {
      std::vector<logic::ActionId> seq;
      for (const std::string& a : split(s, ';')) {
        const auto it = by_name.find(a);
        if (it == by_name.end()) throw core::InputError({"", 0, 0, "--sequence"}, "unknown action " + a);
        seq.push_back(it->second);
      }
      seqs.push_back(seq);
    }
    if (list_sequences) {
      for (const std::string& s : sequences) std::printf("%s\n", s.c_str());
      return 0;
    }
    const planning::PlannerConfig config =
        config_file.empty() ? planning::default_planner_config(*scene.domain) : planning::load_planner_config(config_file);
    std::printf("%-14s %-70s %-10s %9s %9s\n", "backend", "sequence", "verdict", "path s", "start s");
    for (const std::string& backend : split(backends, ',')) {
      motion::BoundOptions options = config.bounds;
      if (backend != "domain") options.use_backend(backend);
      std::vector<double> times;
      for (std::size_t k = 0; k < seqs.size(); ++k) {
        for (int r = 0; r < repeat; ++r) {
          planning::SceneEvaluator evaluator(scene, task, options);
          const logic::Evaluation e = evaluator.evaluate(task, seqs[k], core::BoundLevel::kPath, core::Deadline());
          // The path NLP, and the sequence bound that starts it (solved first by the evaluator).
          const double seconds = evaluator.counters().seconds[2];
          times.push_back(seconds);
          std::printf("%-14s %-70s %-10s %9.3f %9.3f\n", backend.c_str(), sequences[k].c_str(),
                      e.feasible ? "feasible" : "infeasible", seconds, evaluator.counters().seconds[1]);
          if (trace || evaluation_rounds > 0 || between_substeps > 1) {
            // The same bounds solved directly (the evaluator keeps feasible paths only), so that
            // an infeasible path's violations and trajectory show too.
            const motion::SpecBuilder build = evaluator.builder(seqs[k]);
            const int n = static_cast<int>(seqs[k].size());
            const motion::BoundResult key = motion::solve_sequence_bound(build, n, options);
            const motion::BoundResult path = motion::solve_path(build, n, options, &key);
            const bool solved = path.problem && !path.solver.x.empty();
            if (trace) {
              const std::vector<std::string> last = split(task.action_name(seqs[k].back()), ' ');
              std::string object = last.back();
              if (!object.empty() && object.back() == ')') object.pop_back();
              std::printf("  trace: sequence bound %s, path %s\n", key.feasible ? "feasible" : "infeasible",
                          path.feasible ? "feasible" : "infeasible");
              for (const solvers::Violation& v : path.violations) std::printf("  violated %s = %.4g\n", v.label.c_str(), v.value);
              if (solved) {
                print_trace(path, object);
                for (const double h : {1e-4, 1e-6, 1e-8}) check_derivatives(*path.problem, path.solver.x, h);
              }
            }
            if (evaluation_rounds > 0 && solved) print_evaluation_cost(path, evaluation_rounds);
            if (between_substeps > 1 && solved && path.feasible) print_between_slices(path, between_substeps);
          }
          std::fflush(stdout);
        }
      }
      std::printf("%-14s median %.3f s over %zu path solves\n", backend.c_str(), median(times), times.size());
    }
  } catch (const core::Error& e) {
    std::cerr << "push_bench: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
