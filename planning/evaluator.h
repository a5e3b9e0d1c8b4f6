// The skeleton evaluator of a planning scene: solves the bound NLPs of grounded action sequences
// on real geometry (motion/bounds.h) for the search strategies of logic/. Results are cached per
// action prefix and level, so that a prefix is never solved twice at a level; the cache keeps
// only what a later solve needs (key configurations and switch values of pose and sequence
// bounds, verdicts and costs of paths, and the full solved path of feasible sequences only).
//   pose:     the parent's pose bound (cached, or solved first) fixes the earlier keys; an
//             infeasible parent decides without a solve;
//   sequence: all keys of the prefix jointly;
//   relaxed:  before a pose or sequence bound is solved, each action the domain relaxes to a
//             shorter sequence (Domain::action_relaxation, e.g. the first grasp of an object)
//             has that sequence's bound looked up (solved once, cached); an infeasible one
//             decides the bound without a solve (EvaluatorOptions::relax_actions);
//   path:     initialized from the sequence bound's keys (cached, or solved first); an
//             infeasible sequence bound decides without a path solve (it is a relaxation);
//             a feasible path must also pass the domain's independent goal check.
// Not thread-safe: one search at a time.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/bound_level.h"
#include "logic/interfaces.h"
#include "motion/bounds.h"
#include "planning/scene.h"

namespace dvr::planning {

struct EvaluatorCounters {
  std::array<long, core::kNumBoundLevels> solves{};      // NLPs actually solved per level
  std::array<long, core::kNumBoundLevels> infeasible{};  // of which infeasible
  std::array<double, core::kNumBoundLevels> seconds{};   // time in those solves
  std::array<long, core::kNumBoundLevels> cached{};      // requests answered from the cache
  std::array<long, core::kNumBoundLevels> decided{};     // decided without a solve: by an earlier level, an
                                                         // infeasible pose parent or an action relaxation
  long goal_check_failures = 0;                          // feasible paths that missed the goal
  long total_solves() const { return solves[0] + solves[1] + solves[2]; }
  double total_seconds() const { return seconds[0] + seconds[1] + seconds[2]; }
};

// What the evaluator itself does beyond the bound levels (a planner configuration's
// `evaluator:` section, planning/planner.h).
struct EvaluatorOptions {
  // Decide key bounds by the domain's action relaxations (see above). Off: every bound is solved
  // (the verdicts are the same unless a local solver's verdicts differ between the two problems).
  bool relax_actions = true;
};

class SceneEvaluator final : public logic::SkeletonEvaluator {
 public:
  // The scene and task must outlive the evaluator.
  SceneEvaluator(const PlanningScene& scene, const logic::Task& task, motion::BoundOptions options,
                 EvaluatorOptions evaluator = {});

  // Every solve of this call is capped by `deadline` (motion::BoundOptions::deadline); a result
  // it cut short is returned as stopped and not cached, so that a later call solves it again.
  logic::Evaluation evaluate(const logic::Task& task, const std::vector<logic::ActionId>& skeleton,
                             core::BoundLevel level, const core::Deadline& deadline) override;

  // The spec builder of a sequence (its first n actions), for callers that solve by hand.
  motion::SpecBuilder builder(const std::vector<logic::ActionId>& sequence) const;
  // The solved path of a path-feasible sequence evaluated before, or nullptr.
  std::shared_ptr<const motion::BoundResult> solved_path(const std::vector<logic::ActionId>& sequence) const;
  // The cached result of `sequence` at a key level (pose or sequence), or nullptr.
  const motion::BoundResult* cached_bound(const std::vector<logic::ActionId>& sequence, core::BoundLevel level) const;

  // BoundOptions::solve_infeasible_paths says the sequence bound decides no path.
  bool sequence_bound_is_relaxation() const override { return !options_.solve_infeasible_paths; }

  const EvaluatorCounters& counters() const { return counters_; }
  const motion::BoundOptions& options() const { return options_; }
  // Called after every NLP solve (for progress lines).
  void set_on_solve(std::function<void(const EvaluatorCounters&)> callback) { on_solve_ = std::move(callback); }

 private:
  struct Entry {
    std::shared_ptr<motion::BoundResult> pose, sequence;  // trimmed: no problem, no x
    bool has_path = false;
    logic::Evaluation path;
    std::shared_ptr<const motion::BoundResult> solved_path;  // feasible paths only
  };
  Entry& entry(const std::vector<logic::ActionId>& sequence);
  // The cached bound, or the solved one (cached unless stopped; a stopped one lives in stopped_
  // until the next call).
  const motion::BoundResult& key_bound(const std::vector<logic::ActionId>& sequence, core::BoundLevel level);
  // The first of the domain's action relaxations of `sequence` whose bound at `level` is
  // infeasible or stopped (solved or cached): that bound, the action k it relaxes and its
  // actions. bound == nullptr when none.
  struct Refutation {
    const motion::BoundResult* bound = nullptr;
    int k = -1;
    std::vector<logic::ActionId> actions;
  };
  Refutation refuting_relaxation(const std::vector<logic::ActionId>& sequence, core::BoundLevel level);
  logic::Evaluation evaluate_within(const std::vector<logic::ActionId>& skeleton, core::BoundLevel level);
  void count(core::BoundLevel level, const std::vector<logic::ActionId>& sequence, const motion::BoundResult& r);

  const PlanningScene& scene_;
  const logic::Task& task_;
  motion::BoundOptions options_;
  EvaluatorOptions evaluator_options_;
  std::map<std::vector<logic::ActionId>, Entry> cache_;
  std::shared_ptr<motion::BoundResult> stopped_;
  EvaluatorCounters counters_;
  std::function<void(const EvaluatorCounters&)> on_solve_;
};

// One-line reason of an infeasible bound (its first violated rows, or the solver status).
std::string infeasibility_reason(const motion::BoundResult& r);

}  // namespace dvr::planning
