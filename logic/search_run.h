// Book-keeping shared by the search strategies (internal to logic/): the tree, the deadline,
// cached and counted NLP evaluations and predictor steps, the trace, and the result.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/stopwatch.h"
#include "logic/search.h"

namespace dvr::logic {

class SearchRun {
 public:
  // Throws core::Error when inputs lack a task or an evaluator, or (needs_predictor: pass the
  // strategy's needs_predictor()) a predictor of `kind`.
  SearchRun(const std::string& strategy, const SearchInputs& inputs, const SearchOptions& options,
            bool needs_predictor, PredictionKind kind = PredictionKind::kFeasibility);

  Tree& tree() { return *tree_; }
  const Task& task() const { return *inputs_.task; }
  const SearchOptions& options() const { return options_; }
  // Whether an infeasible sequence bound is a proof (SkeletonEvaluator::sequence_bound_is_relaxation).
  bool sequence_bound_proves() const { return inputs_.evaluator->sequence_bound_is_relaxation(); }

  // True once the budget is spent or an interrupt was requested; finish() then reports it.
  bool should_stop();
  // A goal at the root is solved by the empty sequence (no NLP).
  bool root_is_goal() const { return tree_->node(tree_->root()).is_leaf(); }

  // Expands and records counters and the trace. Precondition: tree().can_expand(id).
  std::pair<NodeId, NodeId> expand(NodeId id);
  // The bound of `id` at `level`, solved once (cached in the node) and counted; the evaluator gets
  // the search's deadline. An evaluation stopped by it (or by an interrupt) returns false, records
  // no bound and makes should_stop() true. `refuted_prefix` (optional) receives the evaluator's
  // Evaluation::refuted_prefix of an infeasible verdict solved now, 0 otherwise (also when the
  // node's bound was known). `violated_actions` (optional) likewise receives the verdict's
  // Evaluation::violated_actions (empty unless infeasible and solved now).
  bool evaluate(NodeId id, BoundLevel level, int* refuted_prefix = nullptr, std::vector<int>* violated_actions = nullptr);
  // Encodes the scene for the root (once).
  void start_predictor();
  // One predictor step from the parent's stored state; the value is stored in the child.
  double predict(NodeId child);
  // The same for all children [first, last) of one node in one Predictor::step_batch call; returns
  // their values in order. Counted and traced per child like predict().
  const std::vector<double>& predict_children(NodeId first, NodeId last);
  // Prunes the subtree of `id`; does nothing once the search is stopped (see evaluate()). `proven`:
  // by an infeasible relaxation (the sequence bound); false for a test that proves nothing (a
  // prediction, a pose bound), after which finish(kExhausted) reports kGaveUp.
  void prune(NodeId id, bool proven);
  // Nodes were left untried for a reason that proves nothing (a fixed threshold): the same.
  void left_untried() { ++unproven_; }
  void relaxed(double threshold);
  // Records a path-feasible node; true when max_solutions are reached.
  bool add_solution(NodeId id);

  SearchResult finish(SearchStatus status_if_not_stopped, double final_threshold = 0);

 private:
  void event(TraceKind kind, NodeId node, std::uint8_t level, bool feasible, double value);
  double store_prediction(NodeId child, Prediction p);

  SearchInputs inputs_;
  SearchOptions options_;
  PredictionKind kind_;
  std::shared_ptr<Tree> tree_;
  core::Deadline deadline_;
  SearchResult result_;
  std::optional<SearchStatus> stopped_;
  std::int64_t unproven_ = 0;  // unproven prunes and untried nodes
  std::vector<ActionId> scratch_;
  std::vector<ActionId> child_actions_;
  std::vector<double> child_values_;
};

// Registration of the built-in strategies (one function per file).
void register_bfs_search(SearchRegistry& registry);
void register_multibound_search(SearchRegistry& registry);
void register_guided_search(SearchRegistry& registry);  // guided and cost
void register_classifier_search(SearchRegistry& registry);

}  // namespace dvr::logic
