#include "solvers/attempts.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace dvr::solvers {

Options SolverAttempt::resolve(const Options& base) const {
  Options o = base;
  if (max_iterations) o.max_iterations = *max_iterations;
  if (tolerance) o.tolerance = *tolerance;
  if (time_limit_seconds) o.time_limit_seconds = *time_limit_seconds;
  o.backend = options;
  for (const auto& [key, value] : base.backend) o.backend[key] = value;
  return o;
}

std::string SolverAttempt::describe() const {
  std::ostringstream out;
  out << solver;
  if (!options.empty()) {
    out << " {";
    bool first = true;
    for (const auto& [key, value] : options) {
      out << (first ? "" : ", ") << key << ": " << value;
      first = false;
    }
    out << "}";
  }
  if (max_iterations) out << ", max_iterations " << *max_iterations;
  if (tolerance) out << ", tolerance " << *tolerance;
  if (time_limit_seconds) out << ", time_limit_seconds " << *time_limit_seconds;
  return out.str();
}

SolverPlan SolverPlan::single(const std::string& solver_id) {
  SolverPlan plan;
  plan.attempts.push_back(SolverAttempt{solver_id, {}, std::nullopt, std::nullopt, std::nullopt});
  return plan;
}

std::string SolverPlan::describe() const {
  std::string out;
  for (const auto& a : attempts) out += (out.empty() ? "" : " -> ") + a.describe();
  return out;
}

std::vector<AttemptReport> run_plan(const SolverPlan& plan, const Options& base, const AttemptFunction& run) {
  DVR_DEMAND(!plan.attempts.empty(), "a solver plan needs at least one attempt");
  std::vector<AttemptReport> reports;
  reports.reserve(plan.attempts.size());
  for (const SolverAttempt& attempt : plan.attempts) {
    AttemptReport report = run(attempt, attempt.resolve(base));
    report.solver = attempt.solver;
    reports.push_back(report);
    if (report.feasible) break;
  }
  return reports;
}

namespace {

void validate_attempt(const SolverAttempt& attempt) {
  // make_solver throws InputError (key "solver") for an unregistered id, listing the known ones.
  make_solver(attempt.solver)->validate_options(attempt.options);
}

}  // namespace

void validate_plan(const SolverPlan& plan) {
  if (plan.attempts.empty()) throw core::InputError({"", 0, 0, "solver"}, "expected at least one solver attempt");
  for (const SolverAttempt& a : plan.attempts) validate_attempt(a);
}

SolverAttempt parse_attempt(const core::ConfigNode& node) {
  SolverAttempt attempt;
  std::optional<core::ConfigNode> options_node;
  if (node.is_scalar()) {
    attempt.solver = node.as<std::string>();
  } else if (node.is_map()) {
    node.require_only_keys({"solver", "options", "max_iterations", "tolerance", "time_limit_seconds"});
    attempt.solver = node.get<std::string>("solver");
    if (auto o = node.find("options"); o && !o->is_null()) {
      options_node = o;
      for (const std::string& key : o->keys()) {
        const core::ConfigNode value = (*o)[key];
        if (!value.is_scalar()) value.fail(core::expected_got("a scalar backend option value", "a map or sequence"));
        attempt.options[key] = value.scalar_text();
      }
    }
    if (auto v = node.find("max_iterations")) {
      const int n = v->as<int>();
      if (n < 1) v->fail(core::expected_got("an integer >= 1", std::to_string(n)));
      attempt.max_iterations = n;
    }
    if (auto v = node.find("tolerance")) {
      const double t = v->as<double>();
      if (!(t > 0.0) || !std::isfinite(t)) v->fail(core::expected_got("a positive number", v->scalar_text()));
      attempt.tolerance = t;
    }
    if (auto v = node.find("time_limit_seconds")) {
      const double t = v->as<double>();
      if (!(t > 0.0)) v->fail(core::expected_got("a positive number of seconds", v->scalar_text()));
      attempt.time_limit_seconds = t;
    }
  } else {
    node.fail(core::expected_got("a solver backend id or a map {solver: id, options: {...}}",
                                 node.is_null() ? "nothing" : "a sequence"));
  }
  if (!solver_registry().contains(attempt.solver)) {
    const core::ConfigNode at = node.is_map() ? node["solver"] : node;
    at.fail("unknown solver backend '" + attempt.solver + "' (known: " + solver_registry().joined_names() + ")");
  }
  try {
    validate_attempt(attempt);
  } catch (const core::InputError& e) {
    // Point at the offending option's line when the backend named it.
    if (options_node && !e.location().key.empty() && options_node->has(e.location().key)) {
      (*options_node)[e.location().key].fail(e.message());
    }
    (options_node ? *options_node : node).fail(e.message());
  }
  return attempt;
}

SolverPlan parse_plan(const core::ConfigNode& node) {
  SolverPlan plan;
  if (node.is_sequence()) {
    for (const core::ConfigNode& item : node.items()) plan.attempts.push_back(parse_attempt(item));
    if (plan.attempts.empty()) node.fail(core::expected_got("at least one solver attempt", "an empty sequence"));
  } else {
    plan.attempts.push_back(parse_attempt(node));
  }
  return plan;
}

}  // namespace dvr::solvers
