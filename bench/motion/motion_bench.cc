// Path-optimization benchmark. First a speed table of small solves: the fixed cost of one solve
// of a 2-variable program and the pose bound as a search calls it (parent given), per backend,
// for pick-place, handover and every prefix of the shipped scenes (--pose-repeat N, 0: none;
// --pose-detail 1; --variant ID:key=value rows; --tables 0: only this table). Then: solve time
// (median of --repeat runs), iterations, variables and Jacobian non-zeros of the pick-place (2
// actions) and handover (4 actions) scenes at several steps per phase, per backend side by side; pose and sequence bound times; growth with the
// number of phases (the handover's first 1..4 actions and a chain of 2..8 pick-place actions at
// 10 steps per phase). `motion_bench --help` lists the options, e.g.
//   motion_bench [--repeat N] [--steps 5,10,20] [--solvers ipopt,nlopt/slsqp,ceres/auglag]
//   Experiments: --config F (bound options file, motion/configs/bounds.yaml format; --solvers
//   then picks each backend's attempts from it), --tuned 0 (one attempt per level with the
//   backend's defaults, none of the configured options), --backend k=v,... (backend
//   options), --only scene/level[/actions], --collision-curvature 0|1, --cutoff M,
//   --max-iter N (path), --show-violations 1, --verbosity N, --growth 0, --collisions 0,
//   --key-collisions 1.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "motion/bounds.h"
#include "core/stopwatch.h"
#include "domains/pick_place/motion_scene.h"
#include "solvers/solver.h"

using namespace dvr;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::map<std::string, std::string> g_backend;  // --backend k=v,...: backend options for experiments
std::string g_only;                            // --only scene/level: run only these rows
int g_verbosity = 0;
int g_collision_curvature = -1;                // --collision-curvature 0|1: override the scene's
double g_cutoff = -1.0;
int g_max_iter = -1;                           // --max-iter N (with --show-violations 1: the x0 report)
bool g_show = false;
bool g_tuned = true;                           // --tuned 0: each backend's defaults only
motion::BoundOptions g_base;                   // --config F, else the shipped defaults

// The bound options of one row: the base with every level solved by `solver` (its configured
// attempts, or with --tuned 0 one attempt with its defaults).
motion::BoundOptions options_for(const std::string& solver) {
  motion::BoundOptions o = g_base;
  o.use_backend(solver);
  if (!g_tuned) {
    for (motion::BoundLevel l : {motion::BoundLevel::kPose, motion::BoundLevel::kSequence, motion::BoundLevel::kPath}) {
      o.levels.at(l) = solvers::SolverPlan::single(solver);
    }
  }
  return o;
}
bool g_collisions = true;                      // --collisions 0: no collision rows at any level
bool g_pose_detail = false;                    // --pose-detail 1: a row per pose bound of the shipped scenes
bool g_key_collisions = false;                 // --key-collisions 1: BoundOptions::key_collisions

motion::SpecBuilder builder(const domains::pick_place::MotionScene& s) {
  return [&s](int n) {
    motion::PathSpec spec = s.spec(n);
    if (g_collision_curvature >= 0) spec.collisions.curvature = g_collision_curvature != 0;
    if (g_cutoff > 0.0) spec.collisions.cutoff = g_cutoff;
    return spec;
  };
}

void row(const char* scene, const char* level, int steps, const std::string& solver, const domains::pick_place::MotionScene& s, int n,
         int repeat) {
  const std::string id = std::string(scene) + "/" + level;
  if (!g_only.empty() && g_only != id && g_only != id + "/" + std::to_string(n)) return;
  motion::BoundOptions o = options_for(solver);
  o.solver_options.verbosity = g_verbosity;
  o.collisions = g_collisions;
  o.key_collisions = g_key_collisions;
  o.solve_infeasible_paths = true;  // the path rows measure path solves
  o.solver_options.backend = g_backend;
  o.steps_per_phase = steps;
  std::vector<double> times;
  motion::BoundResult r;
  for (int i = 0; i < repeat; ++i) {
    if (std::string(level) == "path") {
      const motion::BoundResult seq = motion::solve_sequence_bound(builder(s), n, o);
      motion::BoundOptions op = o;
      if (g_max_iter >= 0) op.solver_options.max_iterations = g_max_iter;
      r = motion::solve_path(builder(s), n, op, &seq);  // path time excludes its sequence init
    } else {
      r = motion::solve_bound(std::string(level) == "pose" ? motion::BoundLevel::kPose : motion::BoundLevel::kSequence,
                              builder(s), n, o);
    }
    times.push_back(r.seconds);
  }
  if (g_show) {
    std::printf("%s\n", r.summary().c_str());
    std::vector<solvers::Violation> v = r.violations;
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.value > b.value; });
    for (std::size_t i = 0; i < v.size() && i < 40; ++i) std::printf("  %-60s %9.4f\n", v[i].label.c_str(), v[i].value);
  }
  const double ms = median(times) * 1e3;
  std::printf("%-11s %-8s %2d %5d %-13s %9.1f %6d %8.2f %6d %8d  %s%s\n", scene, level, n, steps, solver.c_str(), ms,
              r.solver.iterations, ms / std::max(1, r.solver.iterations), r.num_variables, r.jacobian_nonzeros,
              r.feasible ? "feasible" : "INFEASIBLE",
              r.deciding_attempt > 0 ? (" (attempt " + std::to_string(r.deciding_attempt + 1) + " decided)").c_str() : "");
  std::fflush(stdout);
}

// min (x0 - 1)^2 + (x1 - 2)^2  s.t.  x0 + x1 <= 2: two variables, one active inequality. Solved
// many times it shows a backend's fixed cost per solve (set-up, option handling, allocation).
class TinyResiduals : public solvers::Evaluator {
 public:
  TinyResiduals() : Evaluator("tiny_residuals", solvers::RowType::kSumOfSquares, 2, {0, 1}) {}
  std::vector<solvers::SparsityEntry> jacobian_sparsity() const override { return {{0, 0}, {1, 1}}; }
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] - 1.0;
    rows[1] = x[1] - 2.0;
    if (jac) jac[0] = jac[1] = 1.0;
  }
};
class TinySum : public solvers::Evaluator {
 public:
  TinySum() : Evaluator("x0+x1<=2", solvers::RowType::kInequality, 1, {0, 1}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] + x[1] - 2.0;
    if (jac) jac[0] = jac[1] = 1.0;
  }
};

// `count` solves of the tiny program in a row: median wall and median process CPU milliseconds
// per solve (CPU time is robust on a shared machine).
void fixed_cost_row(const std::string& solver, const std::string& label, const std::map<std::string, std::string>& backend,
                    int count) {
  solvers::Program p("tiny");
  p.add_variables("x", 2, -10.0, 10.0);
  p.emplace<TinyResiduals>();
  p.emplace<TinySum>();
  solvers::Options o;
  o.tolerance = 1e-6;
  o.feasibility_tolerance = 1e-3;
  o.backend = backend;
  auto s = solvers::make_solver(solver);
  std::vector<double> times;
  solvers::Result r;
  std::vector<double> cpu;
  for (int i = 0; i < count; ++i) {
    const double c0 = process_cpu_seconds();
    core::Stopwatch w;
    r = s->solve(p, {0.0, 0.0}, o);
    times.push_back(w.seconds());
    cpu.push_back(process_cpu_seconds() - c0);
  }
  std::printf("%-34s %-34s %6d %9.3f %9.3f %6d  %s\n", "tiny (2 vars, 1 ineq)", label.c_str(), count,
              median(times) * 1e3, median(cpu) * 1e3, r.iterations, solvers::to_string(r.status));
  std::fflush(stdout);
}

// The pose bound as a search solves it: the parent's pose bound given (computed once), only the
// newest key solved, `count` times. Returns the times; prints median wall and CPU milliseconds
// (set-up included) unless `print` is false.
struct PoseTimes {
  std::vector<double> wall, cpu;  // per solve, seconds
  int feasible = 0, bounds = 0;
};


PoseTimes pose_row(const char* scene, const std::string& solver, const domains::pick_place::MotionScene& s, int n, int count,
                   const std::string& label = "", bool print = true) {
  motion::BoundOptions o = options_for(solver);
  o.collisions = g_collisions;
  o.solver_options.backend = g_backend;
  const motion::BoundResult parent = n > 1 ? motion::solve_pose_bound(builder(s), n - 1, o) : motion::BoundResult{};
  PoseTimes t;
  motion::BoundResult r;
  for (int i = 0; i < count; ++i) {
    const double c0 = process_cpu_seconds();
    r = motion::solve_pose_bound(builder(s), n, o, n > 1 ? &parent : nullptr);
    t.cpu.push_back(process_cpu_seconds() - c0);
    t.wall.push_back(r.seconds);
  }
  t.bounds = 1;
  t.feasible = r.feasible ? 1 : 0;
  if (print) {
    std::printf("%-34s %-34s %6d %9.3f %9.3f %6d  %s\n",
                (std::string(scene) + " pose bound, " + std::to_string(n) + " actions").c_str(),
                (label.empty() ? solver : solver + " " + label).c_str(), count, median(t.wall) * 1e3,
                median(t.cpu) * 1e3, r.solver.iterations, r.feasible ? "feasible" : "INFEASIBLE");
    std::fflush(stdout);
  }
  return t;
}

// Every prefix of every given scene, `count` solves each: median, 90th percentile and mean CPU
// time over all those pose bounds, and how many were feasible.
void all_pose_bounds(const std::vector<domains::pick_place::MotionScene>& scenes, const std::string& solver, int count,
                     const std::string& label = "") {
  PoseTimes all;
  for (const domains::pick_place::MotionScene& s : scenes) {
    for (int n = 1; n <= static_cast<int>(s.actions.size()); ++n) {
      const PoseTimes t = pose_row(s.name.c_str(), solver, s, n, count, label, g_pose_detail);
      all.wall.insert(all.wall.end(), t.wall.begin(), t.wall.end());
      all.cpu.insert(all.cpu.end(), t.cpu.begin(), t.cpu.end());
      all.feasible += t.feasible;
      all.bounds += t.bounds;
    }
  }
  std::vector<double> sorted = all.wall;
  std::sort(sorted.begin(), sorted.end());
  const double p90 = sorted[sorted.size() * 9 / 10];
  std::printf("%-34s %-34s %6d %9.3f %9.3f %6s  %d of %d feasible, 90th percentile %.3f ms\n",
              ("all " + std::to_string(all.bounds) + " pose bounds").c_str(),
              (label.empty() ? solver : solver + " " + label).c_str(), static_cast<int>(all.wall.size()),
              median(all.wall) * 1e3, median(all.cpu) * 1e3, "", all.feasible, all.bounds, p90 * 1e3);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  int max_dense_path = 300;
  std::vector<int> steps = {5, 10, 20};
  std::vector<std::string> solvers = {"ipopt", "nlopt/slsqp", "ceres/auglag"};
  int growth = 1, tuned = 1, show = 0, collisions = 1, key_collisions = 0, pose_repeat = 200, tables = 1;
  std::vector<std::string> backend;
  std::string config;
  std::vector<std::string> variants = {"ipopt:reuse_application=no"};
  CLI::App app{"path-optimization benchmark: bound levels and paths per backend, growth with the phases"};
  app.add_option("--repeat", repeat, "runs per row (the median is printed)")->check(CLI::PositiveNumber);
  app.add_option("--steps", steps, "steps per phase of the path rows")->delimiter(',')->check(CLI::Range(1, 100));
  app.add_option("--solvers", solvers, "backend ids")->delimiter(',');
  app.add_option("--max-path-variables", max_dense_path, "nlopt backends (dense): skip larger paths");
  app.add_option("--growth", growth, "1: the growth rows (handover prefixes, pick-place chain)")->check(CLI::Range(0, 1));
  app.add_option("--only", g_only, "only rows scene/level or scene/level/actions");
  app.add_option("--collision-curvature", g_collision_curvature, "0|1: override CollisionSpec::curvature")
      ->check(CLI::Range(0, 1));
  app.add_option("--cutoff", g_cutoff, "collision selection distance override (m)")->check(CLI::PositiveNumber);
  app.add_option("--max-iter", g_max_iter, "path-level iteration limit")->check(CLI::NonNegativeNumber);
  app.add_option("--collisions", collisions, "0: no collision rows (to isolate their cost)")->check(CLI::Range(0, 1));
  app.add_option("--key-collisions", key_collisions, "1: collision rows at the sequence bound's keys")
      ->check(CLI::Range(0, 1));
  app.add_option("--config", config, "bound options file (motion/configs/bounds.yaml format)")->check(CLI::ExistingFile);
  app.add_option("--tuned", tuned, "0: one attempt per level with the backend's defaults")->check(CLI::Range(0, 1));
  app.add_option("--show-violations", show, "1: print each row's summary and largest violations")->check(CLI::Range(0, 1));
  app.add_option("--verbosity", g_verbosity, "solver verbosity")->check(CLI::Range(0, 12));
  app.add_option("--pose-repeat", pose_repeat, "solves per row of the fixed-cost and pose-bound speed table (0: no table)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--variant", variants, "extra rows ID:key=value in the speed table for backends in --solvers (default ipopt:reuse_application=no)")
      ->delimiter(',');
  app.add_option("--pose-detail", g_pose_detail, "1: one row per pose bound of the shipped scenes' prefixes");
  app.add_option("--tables", tables, "0: only the fixed-cost and pose-bound speed table")->check(CLI::Range(0, 1));
  app.add_option("--backend", backend, "backend options key=value")->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  g_tuned = tuned != 0;
  if (!config.empty()) {
    try {
      g_base = motion::load_bound_options(config);
    } catch (const core::InputError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
  }
  g_collisions = collisions != 0;
  g_key_collisions = key_collisions != 0;
  g_show = show != 0;
  for (const std::string& kv : backend) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "--backend: expected key=value, got '%s'\n", kv.c_str());
      return 2;
    }
    g_backend[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  const std::string root = DVR_SOURCE_ROOT;
  const domains::pick_place::MotionScene pick = domains::pick_place::load_motion_scene(root + "/domains/pick_place/motion_scenes/pick_place.yaml");
  const domains::pick_place::MotionScene hand = domains::pick_place::load_motion_scene(root + "/domains/pick_place/motion_scenes/handover.yaml");
  const domains::pick_place::MotionScene infeasible = domains::pick_place::load_motion_scene(root + "/domains/pick_place/motion_scenes/infeasible.yaml");
  if (pose_repeat > 0) {
    struct PoseVariant {
      std::string id;
      std::map<std::string, std::string> backend;
      std::string label;
    };
    std::vector<PoseVariant> pose_variants;
    const std::map<std::string, std::string> saved_backend = g_backend;
    // Fixed cost per solve and the pose bound as a search solves it, per backend.
    std::printf("%-34s %-34s %6s %9s %9s %6s\n", "problem", "solver", "solves", "ms(med)", "cpu(med)", "iters");
    for (const std::string& solver : solvers) {
      if (!solvers::solver_available(solver)) continue;
      fixed_cost_row(solver, solver, g_backend, pose_repeat);
    }
    // Variants ID:key=value side by side (default: Ipopt registering its options per solve, as
    // before the shared registry).
    for (const std::string& v : variants) {
      const auto colon = v.find(':'), eq = v.find('=');
      if (colon == std::string::npos || eq == std::string::npos || eq < colon) {
        std::fprintf(stderr, "--variant: expected ID:key=value, got '%s'\n", v.c_str());
        return 2;
      }
      const std::string id = v.substr(0, colon);
      if (!solvers::solver_available(id) || std::find(solvers.begin(), solvers.end(), id) == solvers.end()) continue;
      std::map<std::string, std::string> b = g_backend;
      b[v.substr(colon + 1, eq - colon - 1)] = v.substr(eq + 1);
      fixed_cost_row(id, id + " " + v.substr(colon + 1), b, pose_repeat);
      pose_variants.push_back({id, b, v.substr(colon + 1)});
    }
    std::vector<domains::pick_place::MotionScene> shipped;
    for (const char* name : {"pick_place", "handover", "infeasible", "cylinder", "obstacle", "shelf"}) {
      shipped.push_back(domains::pick_place::load_motion_scene(root + "/domains/pick_place/motion_scenes/" + name + ".yaml"));
    }
    const int per_bound = std::max(1, pose_repeat / 4);
    for (const std::string& solver : solvers) {
      if (!solvers::solver_available(solver)) continue;
      pose_row("pick_place", solver, pick, 2, pose_repeat);
      pose_row("handover", solver, hand, 4, pose_repeat);
      all_pose_bounds(shipped, solver, per_bound);
    }
    for (const auto& pv : pose_variants) {
      g_backend = pv.backend;
      pose_row("pick_place", pv.id, pick, 2, pose_repeat, pv.label);
      pose_row("handover", pv.id, hand, 4, pose_repeat, pv.label);
      all_pose_bounds(shipped, pv.id, per_bound, pv.label);
    }
    g_backend = saved_backend;
    std::printf("\n");
  }
  if (tables == 0) return 0;
  std::printf("%-11s %-8s %2s %5s %-13s %9s %6s %8s %6s %8s\n", "scene", "level", "n", "steps", "solver", "ms(med)",
              "iters", "ms/iter", "vars", "nnz");
  for (const std::string& solver : solvers) {
    if (!solvers::solver_available(solver)) {
      std::printf("%s: not available in this build\n", solver.c_str());
      continue;
    }
    row("pick_place", "pose", 1, solver, pick, 2, repeat);
    row("pick_place", "sequence", 1, solver, pick, 2, repeat);
    row("handover", "pose", 1, solver, hand, 4, repeat);
    row("handover", "sequence", 1, solver, hand, 4, repeat);
    row("infeasible", "pose", 1, solver, infeasible, 2, repeat);
    row("infeasible", "sequence", 1, solver, infeasible, 2, repeat);
    row("infeasible", "path", 10, solver, infeasible, 2, repeat);
    const bool dense = solver.rfind("nlopt/", 0) == 0;
    for (int s : steps) {
      if (dense && 2 * s * 14 > max_dense_path) continue;
      row("pick_place", "path", s, solver, pick, 2, repeat);
    }
    for (int s : steps) {
      if (dense && 4 * s * 14 > max_dense_path) continue;
      row("handover", "path", s, solver, hand, 4, repeat);
    }
  }
  if (growth != 0 && solvers::solver_available("ipopt")) {
    // Growth with the number of phases. (a) The handover's first 1..4 actions: different
    // actions, so iteration counts differ with the geometry of each prefix. (b) A chain of the
    // same pick-place repeated: the right arm moves the box to the goal and back to its start
    // square, 2..8 actions; the per-iteration time isolates the cost of the problem size.
    for (int n = 1; n <= 4; ++n) row("handover", "path", 10, "ipopt", hand, n, repeat);
    domains::pick_place::MotionScene chain = pick;
    chain.name = "chain";
    motion::Region home;
    home.surface = "table";
    home.center = Eigen::Vector2d(0.7, 0.1);
    home.half = Eigen::Vector2d(0.06, 0.06);
    chain.regions["home"] = home;
    chain.actions.clear();
    for (int k = 0; k < 4; ++k) {
      domains::pick_place::Action grasp = pick.actions[0], place = pick.actions[1];
      place.region = k % 2 == 0 ? "goal" : "home";
      chain.actions.push_back(grasp);
      chain.actions.push_back(place);
    }
    for (int n = 2; n <= 8; n += 2) row("chain", "path", 10, "ipopt", chain, n, repeat);
  }
  return 0;
}
