// Runs one problem through each plug-in of this example and checks the answer; prints what it
// did and exits 1 when any check fails (2 on an unexpected exception).
//   1. shapes: an ellipsoid and a compound containing one, parsed from YAML through the shape
//      registry: volume against 4/3 pi abc, world AABB at a rotated pose, footprint area, and the
//      one-line error (file:line: key) for a negative semi-axis;
//   2. solver: example/projected_gradient through solvers::make_solver on a bound-constrained
//      least-squares program with a known optimum (and Ipopt on the same program when built);
//      a program with an equality row is refused as unsupported;
//   3. search: dfs through logic::make_search_strategy on a small courier task whose direct
//      route is (by a toy evaluator) geometrically infeasible; the plan is replayed and checked,
//      and compared with bfs;
//   4. domains: the shipped domains are registered (dvr::domains linked whole).
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "extension.h"
#include "logic/pddl.h"
#include "logic/search.h"
#include "logic/task.h"
#include "planning/domain.h"
#include "solvers/program.h"
#include "solvers/solver.h"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::cout << (ok ? "  ok      " : "  FAILED  ") << what << "\n";
  if (!ok) ++failures;
}

bool near(double a, double b, double tol) { return std::abs(a - b) <= tol; }

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

// ---- 1. shapes --------------------------------------------------------------------------------

constexpr const char* kShapes = R"(ellipsoid: {type: ellipsoid, semi_axes: [0.3, 0.2, 0.1]}
compound:
  type: compound
  parts:
    - {name: body, shape: {type: ellipsoid, semi_axes: [0.3, 0.2, 0.1]}}
    - {name: knob, pose: {xyz: [0, 0, 0.12]}, shape: {type: sphere, radius: 0.05}}
bad: {type: ellipsoid, semi_axes: [0.3, -0.2, 0.1]}
)";

void run_shapes() {
  using namespace dvr;
  std::cout << "shape registry: " << geometry::shape_registry().joined_names() << "\n";
  const core::ConfigNode root = core::ConfigNode::load_string(kShapes, "extension_shapes.yaml");
  const double pi = std::acos(-1.0);

  const geometry::ShapePtr e = geometry::shape_from_config(root["ellipsoid"]);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(1.0, 2.0, 0.5));
  pose.rotate(Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitZ()));
  const geometry::Aabb box = e->aabb(pose);
  std::cout << "ellipsoid: volume " << e->volume() << ", AABB at (1, 2, 0.5) turned 90 deg about z: "
            << vec(box.lo) << " .. " << vec(box.hi) << "\n";
  check(e->type() == "ellipsoid", "the registry built an ellipsoid");
  check(near(e->volume(), 4.0 / 3.0 * pi * 0.3 * 0.2 * 0.1, 1e-12), "volume is 4/3 pi abc");
  check((box.lo - Eigen::Vector3d(0.8, 1.7, 0.4)).norm() < 1e-12 && (box.hi - Eigen::Vector3d(1.2, 2.3, 0.6)).norm() < 1e-12,
        "world AABB from the support points (semi-axes swapped by the turn)");
  const std::vector<Eigen::Vector2d> outline = e->footprint(pose);
  const double area = geometry::polygon_area(outline);
  std::cout << "ellipsoid: footprint of " << outline.size() << " points, area " << area << " (ellipse " << pi * 0.3 * 0.2 << ")\n";
  check(area < pi * 0.3 * 0.2 && area > 0.99 * pi * 0.3 * 0.2, "footprint is inscribed in the ellipse, within 1%");

  const geometry::ShapePtr c = geometry::shape_from_config(root["compound"]);
  const geometry::Aabb cbox = c->aabb(Eigen::Isometry3d::Identity());
  std::cout << "compound: " << c->parts().size() << " parts, volume " << c->volume() << ", height span "
            << cbox.lo.z() << " .. " << cbox.hi.z() << "\n";
  check(c->parts().size() == 2 && c->parts()[0].shape->type() == "ellipsoid", "an ellipsoid works as a compound part");
  check(near(c->volume(), e->volume() + 4.0 / 3.0 * pi * 0.05 * 0.05 * 0.05, 1e-12), "compound volume is the sum of its parts");
  check(near(cbox.lo.z(), -0.1, 1e-12) && near(cbox.hi.z(), 0.17, 1e-12), "compound AABB spans both parts");

  try {
    geometry::shape_from_config(root["bad"]);
    check(false, "a negative semi-axis is rejected");
  } catch (const core::InputError& error) {
    std::cout << "bad ellipsoid: " << error.what() << "\n";
    const std::string text = error.what();
    check(text.find("extension_shapes.yaml:7") != std::string::npos && text.find("semi_axes") != std::string::npos,
          "a negative semi-axis is rejected with file, line and key");
  }
}

// ---- 2. solver --------------------------------------------------------------------------------

// r = (x0 - 3, x1 + 1, x0 - x1); f = |r|^2.
class Residuals final : public dvr::solvers::Evaluator {
 public:
  Residuals() : Evaluator("residuals", dvr::solvers::RowType::kSumOfSquares, 3, {0, 1}) {}
  void evaluate(const double* x, double* rows, double* jacobian) const override {
    rows[0] = x[0] - 3.0;
    rows[1] = x[1] + 1.0;
    rows[2] = x[0] - x[1];
    if (jacobian) {  // dense, row-major
      const double j[6] = {1, 0, 0, 1, 1, -1};
      for (int i = 0; i < 6; ++i) jacobian[i] = j[i];
    }
  }
};

class Pin final : public dvr::solvers::Evaluator {  // x0 + x1 == 1
 public:
  Pin() : Evaluator("pin", dvr::solvers::RowType::kEquality, 1, {0, 1}) {}
  void evaluate(const double* x, double* rows, double* jacobian) const override {
    rows[0] = x[0] + x[1] - 1.0;
    if (jacobian) jacobian[0] = jacobian[1] = 1.0;
  }
};

void run_solver() {
  using namespace dvr::solvers;
  const std::string id = "example/projected_gradient";
  std::cout << "solver backends: " << solver_registry().joined_names() << "\n";
  check(solver_available(id), id + " is registered and available");

  // Bounds 0 <= x0 <= 1.2, 0 <= x1 <= 5. The unconstrained minimum (5/3, 1/3) lies beyond
  // x0 <= 1.2, so x0 = 1.2 is active and df/dx1 = 2(x1 + 1) - 2(1.2 - x1) = 0 gives x1 = 0.1:
  // f* = 1.8^2 + 1.1^2 + 1.1^2 = 5.66.
  Program program("bounded_least_squares");
  program.add_variable("x0", 0.0, 1.2);
  program.add_variable("x1", 0.0, 5.0);
  program.emplace<Residuals>();
  Options options;
  options.tolerance = 1e-10;
  options.max_iterations = 0;  // the backend's default
  const std::vector<double> x0 = {0.0, 4.0};

  const auto solver = make_solver(id);
  const Result r = solver->solve(program, x0, options);
  std::cout << id << ": " << to_string(r.status) << " (" << r.message << "), x = [" << r.x[0] << ", " << r.x[1]
            << "], f = " << r.cost << ", " << r.iterations << " steps, stationarity " << r.stationarity << "\n";
  check(r.success(), "status success after the shared feasibility and first-order re-check");
  check(near(r.cost, 5.66, 1e-8) && near(r.x[0], 1.2, 1e-6) && near(r.x[1], 0.1, 1e-6), "reaches x* = (1.2, 0.1), f* = 5.66");

  if (solver_available("ipopt")) {
    const Result ri = make_solver("ipopt")->solve(program, x0, options);
    std::cout << "ipopt on the same program: " << to_string(ri.status) << ", f = " << ri.cost << "\n";
    check(ri.success() && near(ri.cost, r.cost, 1e-6), "Ipopt agrees");
  }

  Program pinned("pinned");
  pinned.add_variables("x", 2, 0.0, 5.0);
  pinned.emplace<Residuals>();
  pinned.emplace<Pin>();
  const Result ru = solver->solve(pinned, x0, options);
  std::cout << id << " with an equality row: " << to_string(ru.status) << " (" << ru.message << ")\n";
  check(ru.status == Status::kUnsupported, "an equality row is refused as unsupported");

  try {
    solver->validate_options({{"step", "1"}});
    check(false, "an unknown backend option is an InputError");
  } catch (const dvr::core::InputError& error) {
    std::cout << "unknown option: " << error.what() << "\n";
    check(true, "an unknown backend option is an InputError");
  }
}

// ---- 3. search --------------------------------------------------------------------------------

constexpr const char* kCourierDomain = R"((define (domain courier)
  (:requirements :strips :typing)
  (:types room parcel)
  (:predicates (at ?r - room) (parcel-at ?p - parcel ?r - room) (holding ?p - parcel) (free)
               (connected ?a - room ?b - room))
  (:action move :parameters (?a - room ?b - room)
    :precondition (and (at ?a) (connected ?a ?b))
    :effect (and (at ?b) (not (at ?a))))
  (:action pick :parameters (?p - parcel ?r - room)
    :precondition (and (at ?r) (parcel-at ?p ?r) (free))
    :effect (and (holding ?p) (not (parcel-at ?p ?r)) (not (free))))
  (:action drop :parameters (?p - parcel ?r - room)
    :precondition (and (at ?r) (holding ?p))
    :effect (and (parcel-at ?p ?r) (free) (not (holding ?p)))))
)";

constexpr const char* kCourierProblem = R"((define (problem deliver) (:domain courier)
  (:objects a b c - room p - parcel)
  (:init (at a) (parcel-at p a) (free)
         (connected a b) (connected b a) (connected b c) (connected c b) (connected a c) (connected c a))
  (:goal (parcel-at p c)))
)";

// Stands in for the geometric side: the door from a to c is too narrow, so any sequence that
// moves a -> c has an infeasible path; every other sequence is feasible with cost = its length.
class DoorEvaluator final : public dvr::logic::SkeletonEvaluator {
 public:
  dvr::logic::Evaluation evaluate(const dvr::logic::Task& task, const std::vector<dvr::logic::ActionId>& skeleton,
                                  dvr::logic::BoundLevel level, const dvr::core::Deadline&) override {
    dvr::logic::Evaluation e;
    e.feasible = true;
    for (auto a : skeleton) e.feasible = e.feasible && task.action_name(a) != "(move a c)";
    e.cost = static_cast<double>(skeleton.size());
    if (!e.feasible) e.reason = "door a-c too narrow";
    return e;
  }
};

std::string plan_text(const dvr::logic::Task& task, const std::vector<dvr::logic::ActionId>& plan) {
  std::string out;
  for (auto a : plan) out += (out.empty() ? "" : " ") + task.action_name(a);
  return out;
}

void run_search() {
  using namespace dvr::logic;
  std::cout << "search strategies: " << search_strategies().joined_names() << "\n";
  const Domain domain = parse_domain(kCourierDomain, "courier.pddl");
  const Problem problem = parse_problem(kCourierProblem, "deliver.pddl", domain);
  const Task task = Task::ground(domain, problem);
  DoorEvaluator evaluator;
  SearchInputs inputs;
  inputs.task = &task;
  inputs.evaluator = &evaluator;

  auto run = [&](const std::string& strategy) {
    SearchOptions options;
    options.strategy = strategy;
    options.max_length = 4;
    options.time_budget = 10;
    validate_search_options(options);
    return make_search_strategy(options)->search(inputs);
  };
  const SearchResult dfs = run("dfs");
  const SearchResult bfs = run("bfs");
  for (const SearchResult* r : {&dfs, &bfs}) {
    std::cout << r->strategy << ": " << search_status_name(r->status) << ", "
              << r->counters.nlps[static_cast<int>(BoundLevel::kPath)] << " path NLPs ("
              << r->counters.infeasible[static_cast<int>(BoundLevel::kPath)] << " infeasible), "
              << r->counters.nodes_expanded << " expansions"
              << (r->solved() ? ", plan: " + plan_text(task, r->solutions[0].actions) : std::string()) << "\n";
  }
  check(dfs.strategy == "dfs" && dfs.solved(), "dfs finds a plan");
  if (!dfs.solved()) return;
  const std::vector<ActionId>& plan = dfs.solutions[0].actions;
  // Replay the plan symbolically: every action applicable, the goal reached at the end only.
  std::vector<Word> state(task.initial_state(), task.initial_state() + task.words()), next(state.size());
  bool valid = !task.is_goal(state.data());
  for (auto a : plan) {
    valid = valid && task.is_applicable(state.data(), a);
    task.apply(state.data(), a, next.data());
    state.swap(next);
  }
  check(valid && task.is_goal(state.data()), "the plan replays to the goal");
  check(plan_text(task, plan) == "(pick p a) (move a b) (move b c) (drop p c)", "the plan goes round the narrow door");
  check(bfs.solved() && bfs.solutions[0].actions == plan, "bfs finds the same plan");
}

// ---- 4. domains -------------------------------------------------------------------------------

void run_domains() {
  const auto& registry = dvr::planning::domain_registry();
  std::cout << "domains: " << registry.joined_names() << "\n";
  check(registry.contains("pick_place") && registry.contains("pushing"),
        "the shipped domains registered themselves (dvr::domains is linked whole)");
}

}  // namespace

int main() {
  try {
    dvr_extension::register_ellipsoid_shape(dvr::geometry::shape_registry());
    dvr_extension::register_projected_gradient_backend(dvr::solvers::solver_registry());
    dvr_extension::register_depth_first_search(dvr::logic::search_strategies());
    run_shapes();
    run_solver();
    run_search();
    run_domains();
  } catch (const std::exception& e) {
    std::cerr << "dvr_extension: error: " << e.what() << "\n";
    return 2;
  }
  std::cout << (failures == 0 ? "all checks passed\n" : std::to_string(failures) + " check(s) FAILED\n");
  return failures == 0 ? 0 : 1;
}
