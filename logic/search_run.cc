#include "logic/search_run.h"

#include <cmath>

#include "core/interrupt.h"

namespace dvr::logic {

const char* prediction_kind_name(PredictionKind kind) {
  switch (kind) {
    case PredictionKind::kFeasibility: return "feasibility";
    case PredictionKind::kClassifier: return "classifier";
    case PredictionKind::kCost: return "cost";
  }
  return "?";
}

SearchRun::SearchRun(const std::string& strategy, const SearchInputs& inputs, const SearchOptions& options,
                     bool needs_predictor, PredictionKind kind)
    : inputs_(inputs), options_(options), kind_(kind), deadline_(options.time_budget) {
  if (!inputs.task) throw core::Error("search '" + strategy + "': no task given");
  if (!inputs.evaluator) throw core::Error("search '" + strategy + "': no skeleton evaluator given");
  if (needs_predictor) {
    if (!inputs.predictor) throw core::Error("search '" + strategy + "' needs a predictor, none given");
    if (inputs.predictor->kind() != kind) {
      throw core::Error("search '" + strategy + "' needs a " + prediction_kind_name(kind) + " predictor, got a " +
                        prediction_kind_name(inputs.predictor->kind()) + " predictor");
    }
  }
  validate_search_options(options);
  result_.strategy = strategy;
  result_.options = options;
  tree_ = std::make_shared<Tree>(*inputs.task, options.max_length);
}

bool SearchRun::should_stop() {
  if (stopped_) return true;
  if (core::interrupt_requested()) {
    stopped_ = SearchStatus::kInterrupted;
  } else if (deadline_.expired()) {
    stopped_ = SearchStatus::kBudgetExhausted;
  }
  return stopped_.has_value();
}

void SearchRun::event(TraceKind kind, NodeId node, std::uint8_t level, bool feasible, double value) {
  if (!options_.trace) return;
  TraceEvent e;
  e.time = deadline_.elapsed();
  e.kind = kind;
  e.node = node;
  e.depth = node == kNoNode ? 0 : tree_->node(node).depth;
  e.level = level;
  e.feasible = feasible;
  e.value = value;
  result_.trace.push_back(e);
}

std::pair<NodeId, NodeId> SearchRun::expand(NodeId id) {
  auto range = tree_->expand(id);
  ++result_.counters.nodes_expanded;
  result_.counters.nodes_created += range.second - range.first;
  for (NodeId c = range.first; c < range.second; ++c) {
    if (tree_->node(c).is_leaf()) ++result_.counters.leaves;
  }
  event(TraceKind::kExpand, id, 0, false, range.second - range.first);
  return range;
}

bool SearchRun::evaluate(NodeId id, BoundLevel level, int* refuted_prefix, std::vector<int>* violated_actions) {
  if (refuted_prefix) *refuted_prefix = 0;
  if (violated_actions) violated_actions->clear();
  const Node& n = tree_->node(id);
  BoundStatus cached = n.bound(level);
  if (cached != BoundStatus::kUnknown) return cached == BoundStatus::kFeasible;
  tree_->sequence(id, scratch_);
  DVR_DEMAND(!scratch_.empty(), "the root has no skeleton to evaluate");
  const Evaluation evaluation = inputs_.evaluator->evaluate(*inputs_.task, scratch_, level, deadline_);
  const int l = static_cast<int>(level);
  ++result_.counters.nlps[l];
  result_.counters.nlp_seconds += evaluation.time;
  if (evaluation.stopped) {
    // No verdict: the node keeps an unknown bound and the search stops (prune() is a no-op now).
    stopped_ = core::interrupt_requested() ? SearchStatus::kInterrupted : SearchStatus::kBudgetExhausted;
    return false;
  }
  tree_->set_bound(id, level, evaluation);
  if (!evaluation.feasible) ++result_.counters.infeasible[l];
  if (!evaluation.feasible && refuted_prefix) *refuted_prefix = evaluation.refuted_prefix;
  if (!evaluation.feasible && violated_actions) *violated_actions = evaluation.violated_actions;
  event(TraceKind::kEvaluate, id, static_cast<std::uint8_t>(l), evaluation.feasible, evaluation.cost);
  return evaluation.feasible;
}

void SearchRun::start_predictor() {
  tree_->set_prediction(tree_->root(), kind_ == PredictionKind::kCost ? 0.0 : 1.0, inputs_.predictor->initial(*inputs_.task));
}

double SearchRun::predict(NodeId child) {
  const Node& n = tree_->node(child);
  DVR_DEMAND(n.parent != kNoNode, "the root is not predicted");
  return store_prediction(child, inputs_.predictor->step(*inputs_.task, tree_->predictor_state(n.parent), n.action));
}

const std::vector<double>& SearchRun::predict_children(NodeId first, NodeId last) {
  child_actions_.clear();
  child_values_.clear();
  if (first >= last) return child_values_;
  const NodeId parent = tree_->node(first).parent;
  DVR_DEMAND(parent != kNoNode, "the root is not predicted");
  for (NodeId c = first; c < last; ++c) {
    DVR_DEMAND(tree_->node(c).parent == parent, "predict_children: nodes of different parents");
    child_actions_.push_back(tree_->node(c).action);
  }
  std::vector<Prediction> predictions =
      inputs_.predictor->step_batch(*inputs_.task, tree_->predictor_state(parent), child_actions_);
  DVR_DEMAND(predictions.size() == child_actions_.size(),
             "step_batch returned " << predictions.size() << " predictions for " << child_actions_.size() << " actions");
  for (NodeId c = first; c < last; ++c) child_values_.push_back(store_prediction(c, std::move(predictions[c - first])));
  return child_values_;
}

double SearchRun::store_prediction(NodeId child, Prediction p) {
  const Node& n = tree_->node(child);
  if (kind_ == PredictionKind::kFeasibility) {
    DVR_DEMAND(std::isfinite(p.value) && p.value >= 0 && p.value <= 1,
               "predictor returned " << p.value << ", expected a probability in [0, 1]");
  } else {
    DVR_DEMAND(std::isfinite(p.value) && p.value >= 0, "cost predictor returned " << p.value << ", expected a cost >= 0");
  }
  ++result_.counters.predictor_queries;
  const double value = p.value;
  // Leaves and nodes at max_length are never expanded: their state is not needed.
  const bool keep_state = !n.is_leaf() && n.depth < tree_->max_length();
  tree_->set_prediction(child, value, keep_state ? std::move(p.state) : PredictorState{});
  if (!keep_state) tree_->release_predictor_state(child);
  event(TraceKind::kPredict, child, 0, false, value);
  return value;
}

void SearchRun::prune(NodeId id, bool proven) {
  if (stopped_) return;  // a stopped evaluation returned false without a verdict
  if (!proven) ++unproven_;
  tree_->prune_subtree(id);
  ++result_.counters.pruned;
  event(TraceKind::kPrune, id, 0, false, 0);
}

void SearchRun::relaxed(double threshold) {
  ++result_.counters.relaxations;
  event(TraceKind::kRelax, kNoNode, 0, false, threshold);
}

bool SearchRun::add_solution(NodeId id) {
  Solution s;
  s.node = id;
  s.actions = tree_->sequence(id);
  s.cost = tree_->node(id).cost[static_cast<int>(BoundLevel::kPath)];
  s.time_found = deadline_.elapsed();
  result_.solutions.push_back(std::move(s));
  event(TraceKind::kSolution, id, static_cast<std::uint8_t>(BoundLevel::kPath), true, result_.solutions.back().cost);
  return options_.max_solutions > 0 && static_cast<int>(result_.solutions.size()) >= options_.max_solutions;
}

SearchResult SearchRun::finish(SearchStatus status_if_not_stopped, double final_threshold) {
  result_.status = stopped_ ? *stopped_ : status_if_not_stopped;
  if (result_.status == SearchStatus::kExhausted && unproven_ > 0) result_.status = SearchStatus::kGaveUp;
  result_.seconds = deadline_.elapsed();
  result_.final_threshold = final_threshold;
  result_.tree_nodes = tree_->size();
  result_.tree_bytes = tree_->memory_bytes();
  result_.tree = tree_;
  return std::move(result_);
}

}  // namespace dvr::logic
