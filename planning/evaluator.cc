#include "planning/evaluator.h"

#include <sstream>

#include "core/log.h"
#include "core/stopwatch.h"

namespace dvr::planning {

using core::BoundLevel;

std::string infeasibility_reason(const motion::BoundResult& r) {
  std::ostringstream out;
  out << core::bound_level_name(r.level) << " bound infeasible";
  if (r.from_sequence_bound) out << " (decided by the sequence bound)";
  if (!r.relaxation.empty()) out << " (decided by the bound of its relaxation " << r.relaxation << ")";
  if (!r.violations.empty()) {
    out << ":";
    for (std::size_t i = 0; i < r.violations.size() && i < 3; ++i) {
      out << (i ? "; " : " ") << r.violations[i].label << " = " << r.violations[i].value;
    }
    if (r.violations.size() > 3) out << "; ... (" << r.violations.size() << " rows)";
  } else {
    out << " [" << solvers::to_string(r.solver.status) << (r.solver.message.empty() ? "" : ": " + r.solver.message) << "]";
  }
  return out.str();
}

SceneEvaluator::SceneEvaluator(const PlanningScene& scene, const logic::Task& task, motion::BoundOptions options,
                               EvaluatorOptions evaluator)
    : scene_(scene), task_(task), options_(std::move(options)), evaluator_options_(evaluator) {
  DVR_DEMAND(scene_.domain != nullptr, "planning scene '" << scene_.name << "' has no domain");
}

motion::SpecBuilder SceneEvaluator::builder(const std::vector<logic::ActionId>& sequence) const {
  return [this, sequence](int n) { return scene_.domain->spec(scene_, task_, sequence, n); };
}

SceneEvaluator::Entry& SceneEvaluator::entry(const std::vector<logic::ActionId>& sequence) { return cache_[sequence]; }

void SceneEvaluator::count(BoundLevel level, const std::vector<logic::ActionId>& sequence,
                           const motion::BoundResult& r) {
  const auto l = static_cast<std::size_t>(level);
  if (core::logger().should_log(spdlog::level::debug)) {
    std::string name;
    for (logic::ActionId a : sequence) name += (name.empty() ? "" : " ") + task_.action_name(a);
    core::logger().debug("{} {}: {}, {} iterations, {:.6f} s{}", core::bound_level_name(level), name,
                         r.feasible ? "feasible" : "infeasible", r.solver.iterations, r.seconds,
                         r.feasible ? "" : " (" + infeasibility_reason(r) + ")");
  }
  ++counters_.solves[l];
  if (!r.feasible && !r.stopped) ++counters_.infeasible[l];
  counters_.seconds[l] += r.seconds;
  if (on_solve_) on_solve_(counters_);
}

namespace {

// An infeasible bound's verdict for a longer sequence of n actions: violations, solver fields,
// refuted prefix and relaxation as they are; no keys (nothing continues from an infeasible bound).
motion::BoundResult inherited_verdict(const motion::BoundResult& from, int n) {
  motion::BoundResult r = from;
  r.num_actions = n;
  r.keys.clear();
  r.switch_values.clear();
  r.key_slices.clear();
  r.switch_keys.clear();
  return r;
}

}  // namespace

SceneEvaluator::Refutation SceneEvaluator::refuting_relaxation(const std::vector<logic::ActionId>& sequence,
                                                               BoundLevel level) {
  for (int k = 0; k < static_cast<int>(sequence.size()); ++k) {
    std::vector<logic::ActionId> relaxation = scene_.domain->action_relaxation(scene_, task_, sequence, k);
    if (relaxation.empty()) continue;
    // Strictly shorter than the prefix it relaxes: the recursion ends.
    DVR_DEMAND(relaxation.size() <= static_cast<std::size_t>(k),
               "domain " << scene_.domain->name() << ": the relaxation of action " << k << " is not shorter than its prefix");
    const motion::BoundResult& bound = key_bound(relaxation, level);
    if (bound.stopped || !bound.feasible) return {&bound, k, std::move(relaxation)};
  }
  return {};
}

const motion::BoundResult& SceneEvaluator::key_bound(const std::vector<logic::ActionId>& sequence, BoundLevel level) {
  DVR_DEMAND(!sequence.empty(), "a bound needs at least one action");
  DVR_DEMAND(level != BoundLevel::kPath, "key_bound is for the pose and sequence levels");
  const auto l = static_cast<std::size_t>(level);
  {
    Entry& e = entry(sequence);
    std::shared_ptr<motion::BoundResult>& slot = level == BoundLevel::kPose ? e.pose : e.sequence;
    if (slot) {
      ++counters_.cached[l];
      return *slot;
    }
  }
  const int n = static_cast<int>(sequence.size());
  motion::BoundResult r;
  bool solved = true;
  const Refutation relaxed = evaluator_options_.relax_actions ? refuting_relaxation(sequence, level) : Refutation{};
  if (relaxed.bound && relaxed.bound->stopped) return *relaxed.bound;
  if (relaxed.bound) {
    // Infeasible for every sequence whose first k + 1 actions map to it, so for that prefix too.
    r = inherited_verdict(*relaxed.bound, n);
    r.refuted_prefix = relaxed.k + 1;
    r.relaxation.clear();
    for (logic::ActionId a : relaxed.actions) r.relaxation += (r.relaxation.empty() ? "" : " ") + task_.action_name(a);
    solved = false;
    ++counters_.decided[l];
  } else if (level == BoundLevel::kPose) {
    const motion::BoundResult* parent = nullptr;
    if (n > 1) {
      const std::vector<logic::ActionId> prefix(sequence.begin(), sequence.end() - 1);
      parent = &key_bound(prefix, BoundLevel::kPose);
    }
    if (parent && !parent->feasible) {
      // The chain of pose bounds cannot continue from an infeasible parent.
      r = inherited_verdict(*parent, n);
      solved = false;
      ++counters_.decided[l];
    } else {
      r = motion::solve_pose_bound(builder(sequence), n, options_, parent);
    }
  } else {
    r = motion::solve_sequence_bound(builder(sequence), n, options_);
  }
  if (solved) count(level, sequence, r);
  // Keep what a child or the path needs: keys, switch values, verdict, violations.
  r.problem.reset();
  r.solver.x.clear();
  r.solver.x.shrink_to_fit();
  if (r.stopped) {
    stopped_ = std::make_shared<motion::BoundResult>(std::move(r));
    return *stopped_;
  }
  Entry& e = entry(sequence);
  std::shared_ptr<motion::BoundResult>& slot = level == BoundLevel::kPose ? e.pose : e.sequence;
  slot = std::make_shared<motion::BoundResult>(std::move(r));
  return *slot;
}

logic::Evaluation SceneEvaluator::evaluate(const logic::Task& task, const std::vector<logic::ActionId>& skeleton,
                                           BoundLevel level, const core::Deadline& deadline) {
  DVR_DEMAND(&task == &task_, "SceneEvaluator called with another task than its own");
  options_.deadline = deadline;
  logic::Evaluation out = evaluate_within(skeleton, level);
  options_.deadline = core::Deadline();
  stopped_.reset();
  return out;
}

namespace {

void mark_stopped(logic::Evaluation& out) {
  out.feasible = false;
  out.stopped = true;
  out.reason = "stopped before a verdict: the time budget ran out or an interrupt came";
}

}  // namespace

logic::Evaluation SceneEvaluator::evaluate_within(const std::vector<logic::ActionId>& skeleton, BoundLevel level) {
  core::Stopwatch watch;
  logic::Evaluation out;
  if (level != BoundLevel::kPath) {
    const motion::BoundResult& r = key_bound(skeleton, level);
    out.feasible = r.feasible;
    out.cost = r.cost;
    if (r.stopped) {
      mark_stopped(out);
    } else if (!r.feasible) {
      out.reason = infeasibility_reason(r);
      out.refuted_prefix = r.refuted_prefix;
    }
    out.time = watch.seconds();
    return out;
  }
  const auto l = static_cast<std::size_t>(BoundLevel::kPath);
  {
    Entry& e = entry(skeleton);
    if (e.has_path) {
      ++counters_.cached[l];
      out = e.path;
      out.time = 0;
      return out;
    }
  }
  const motion::BoundResult& sequence = key_bound(skeleton, BoundLevel::kSequence);
  std::shared_ptr<const motion::BoundResult> solved;
  if (sequence.stopped) {
    mark_stopped(out);
    out.time = watch.seconds();
    return out;
  }
  if (!sequence.feasible && !options_.solve_infeasible_paths) {
    out.feasible = false;
    out.cost = sequence.cost;
    out.reason = infeasibility_reason(sequence);
    out.refuted_prefix = sequence.refuted_prefix;
    // A bound inherited from an action relaxation numbers its rows by the relaxed sequence.
    out.violated_actions = sequence.relaxation.empty() ? sequence.violated_actions()
                                                       : std::vector<int>{sequence.refuted_prefix};
    ++counters_.decided[l];
  } else {
    auto r = std::make_shared<motion::BoundResult>(
        motion::solve_path(builder(skeleton), static_cast<int>(skeleton.size()), options_, &sequence));
    count(BoundLevel::kPath, skeleton, *r);
    out.feasible = r->feasible;
    out.cost = r->cost;
    if (r->stopped) {
      mark_stopped(out);
      out.time = watch.seconds();
      return out;
    }
    if (!r->feasible) {
      out.reason = infeasibility_reason(*r);
      out.refuted_prefix = r->refuted_prefix;
      out.violated_actions = r->violated_actions();
    } else {
      const std::string why = scene_.domain->check_solution(scene_, task_, skeleton, *r);
      if (!why.empty()) {
        out.feasible = false;
        out.reason = "path feasible but the goal check failed: " + why;
        ++counters_.goal_check_failures;
      } else {
        solved = r;
      }
    }
  }
  out.time = watch.seconds();
  Entry& e = entry(skeleton);
  e.has_path = true;
  e.path = out;
  e.solved_path = std::move(solved);
  return out;
}

std::shared_ptr<const motion::BoundResult> SceneEvaluator::solved_path(const std::vector<logic::ActionId>& sequence) const {
  auto it = cache_.find(sequence);
  return it == cache_.end() ? nullptr : it->second.solved_path;
}

const motion::BoundResult* SceneEvaluator::cached_bound(const std::vector<logic::ActionId>& sequence, BoundLevel level) const {
  auto it = cache_.find(sequence);
  if (it == cache_.end()) return nullptr;
  const auto& slot = level == BoundLevel::kPose ? it->second.pose : it->second.sequence;
  return slot.get();
}

}  // namespace dvr::planning
