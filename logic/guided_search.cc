// guided: the learned planner's search. Expandable nodes and leaves are kept by prediction; the
// expandable node with the highest prediction is expanded, its children scored together by one
// Predictor::step_batch call from the parent's stored state. Leaves whose prediction is at least
// the threshold get their path NLP, highest first. When no leaf passes (and no expandable node
// does either, or none is left), the threshold is relaxed by the discount factor; with nothing
// left to expand it is relaxed until the best leaf passes, so every leaf is eventually solved
// (completeness). Ablations: threshold_mode none (every leaf solved as soon as it is the best) and
// fixed (no relaxation: leaves below the threshold are never solved, and the search gives up,
// SearchStatus::kGaveUp, when only such leaves are left).
//
// Prefix refutation (SearchOptions::refute_prefixes, default): a leaf whose path is infeasible
// because its sequence bound is has its prefixes bounded upward; the shortest infeasible one is
// cut with its subtree (a relaxation: a proof). Where the refuting rows lie (Evaluation::
// refuted_prefix) decides which prefix is bounded. Nodes in the queues below a cut are skipped.
//
// Failure penalty (SearchOptions::failure_penalty < 1): an infeasible path records, for each
// action whose rows it left violated, the key (that action, the last earlier action that
// involves its first object-part argument, the earlier actions that do not involve it). A
// leaf's score is the prediction times the penalty to the power of its most often recorded key;
// with coarse_failure_penalty < 1, failures whose key differs from an action's only in the
// second element (another grasp of the same placement) count with that weaker factor. Scores in
// the leaf queue are brought up to date lazily when a leaf reaches the top (they only fall).
//
// cost: the same with a predicted cost, lowest first: a leaf passes when its predicted cost is
// at most the cost threshold, and relaxation raises the threshold (threshold / discount).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <unordered_map>

#include "logic/search_run.h"

namespace dvr::logic {
namespace {

// Higher score first; ties by creation order (smaller node id first).
struct ByScore {
  bool operator()(const std::pair<double, NodeId>& a, const std::pair<double, NodeId>& b) const {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  }
};
using MaxHeap = std::priority_queue<std::pair<double, NodeId>, std::vector<std::pair<double, NodeId>>, ByScore>;

class GuidedSearch : public SearchStrategy {
 public:
  GuidedSearch(const SearchOptions& options, bool by_cost) : options_(options), by_cost_(by_cost) {}
  std::string name() const override { return by_cost_ ? "cost" : "guided"; }
  bool needs_predictor() const override { return true; }
  PredictionKind prediction_kind() const override { return by_cost_ ? PredictionKind::kCost : PredictionKind::kFeasibility; }

  SearchResult search(const SearchInputs& inputs) override {
    SearchRun run(name(), inputs, options_, needs_predictor(), prediction_kind());
    Tree& tree = run.tree();
    // Scores are "higher is better": the probability, or minus the predicted cost.
    const double initial = by_cost_ ? -options_.cost_threshold : options_.threshold;
    double threshold = options_.threshold_mode == ThresholdMode::kNone ? -std::numeric_limits<double>::infinity() : initial;
    auto reported = [&] { return by_cost_ ? -threshold : threshold; };
    if (run.root_is_goal()) {
      run.add_solution(tree.root());
      return run.finish(SearchStatus::kSolved, reported());
    }
    run.start_predictor();
    MaxHeap expandable, leaves;
    if (tree.has_leaves()) expandable.emplace(std::numeric_limits<double>::infinity(), tree.root());
    const ThresholdMode mode = options_.threshold_mode;
    auto drop_pruned = [&tree](MaxHeap& heap) {
      while (!heap.empty() && tree.node(heap.top().second).pruned()) heap.pop();
    };
    Failures failures(run.task(), options_.failure_penalty, options_.coarse_failure_penalty);
    std::vector<int> violated;
    for (;;) {
      if (run.should_stop()) break;
      drop_pruned(leaves);
      failures.update_top(tree, leaves);
      drop_pruned(expandable);
      if (!leaves.empty() && leaves.top().first >= threshold) {
        const NodeId leaf = leaves.top().second;
        leaves.pop();
        if (run.evaluate(leaf, BoundLevel::kPath, nullptr, failures.active() ? &violated : nullptr)) {
          if (run.add_solution(leaf)) return run.finish(SearchStatus::kSolved, reported());
          continue;
        }
        failures.record(tree, leaf, violated);
        if (options_.refute_prefixes && run.sequence_bound_proves()) refute_prefixes(run, leaf);
        continue;
      }
      const bool may_expand = !expandable.empty() &&
                              (mode != ThresholdMode::kRelaxed || leaves.empty() || expandable.top().first >= threshold);
      if (may_expand) {
        const NodeId id = expandable.top().second;
        expandable.pop();
        const auto children = run.expand(id);
        // All siblings in one batched predictor call (a network shares the parent's work).
        const std::vector<double>& values = run.predict_children(children.first, children.second);
        for (NodeId c = children.first; c < children.second; ++c) {
          const double value = values[c - children.first];
          const double score = by_cost_ ? -value : value;
          if (tree.node(c).is_leaf()) {
            leaves.emplace(failures.penalized(tree, c, score), c);
          } else if (tree.can_expand(c)) {
            expandable.emplace(score, c);
          }
        }
        tree.release_predictor_state(id);  // only its children needed it
        continue;
      }
      if (leaves.empty() || mode != ThresholdMode::kRelaxed) {
        // Exhausted; with a fixed threshold, leaves or nodes below it were never tried.
        if (!leaves.empty() || !expandable.empty()) run.left_untried();
        break;
      }
      const double best = leaves.top().first;
      do {
        double next = threshold >= 0 ? threshold * options_.discount : threshold / options_.discount;
        if (!(next < threshold)) next = best;  // no progress possible (zero or underflow)
        threshold = next;
      } while (expandable.empty() && threshold > best);
      run.relaxed(reported());
    }
    return run.finish(SearchStatus::kExhausted, reported());
  }

 private:
  // The failure penalty's records (see the file comment). Inactive (penalty 1): no records, no
  // cost.
  class Failures {
   public:
    Failures(const Task& task, double penalty, double coarse_penalty)
        : task_(task), penalty_(penalty), coarse_penalty_(coarse_penalty) {}
    bool active() const { return penalty_ < 1.0 || coarse_penalty_ < 1.0; }

    // Records the key (and the coarse key) of each violated action of `leaf`.
    void record(const Tree& tree, NodeId leaf, const std::vector<int>& violated) {
      if (!active() || violated.empty()) return;
      tree.sequence(leaf, sequence_);
      for (int k : violated) {
        if (k < 1 || k > static_cast<int>(sequence_.size())) continue;
        ++counts_[key(static_cast<std::size_t>(k - 1))];
        ++counts_[coarse(key_)];
      }
    }

    // `score` (the leaf's prediction as a score) times the smallest factor over its actions.
    double penalized(const Tree& tree, NodeId leaf, double score) {
      if (!active()) return score;
      base_[leaf] = score;
      return apply(score, factor(tree, leaf));
    }

    // Brings the top of the leaf queue up to date (scores only fall, so a current top is the
    // best leaf).
    void update_top(const Tree& tree, MaxHeap& leaves) {
      if (!active() || counts_.empty()) return;
      while (!leaves.empty()) {
        const auto [score, leaf] = leaves.top();
        if (tree.node(leaf).pruned()) {
          leaves.pop();
          continue;
        }
        const double now = apply(base_.at(leaf), factor(tree, leaf));
        if (!(now < score)) return;
        leaves.pop();
        leaves.emplace(now, leaf);
      }
    }

   private:
    static double apply(double score, double f) { return score >= 0 ? score * f : score / f; }

    // Over the leaf's actions, the smallest penalty^exact * coarse_penalty^(coarse - exact): the
    // failures recorded under the action's key, and those under its coarse key only.
    double factor(const Tree& tree, NodeId leaf) {
      if (counts_.empty()) return 1.0;
      tree.sequence(leaf, sequence_);
      double f = 1.0;
      for (std::size_t j = 0; j < sequence_.size(); ++j) {
        const int exact = count(key(j));
        const int loose = count(coarse(key_)) - exact;
        if (exact == 0 && loose == 0) continue;
        f = std::min(f, std::pow(penalty_, exact) * std::pow(coarse_penalty_, loose));
      }
      return f;
    }

    int count(const std::vector<ActionId>& k) const {
      auto it = counts_.find(k);
      return it == counts_.end() ? 0 : it->second;
    }

    // sequence_[j], the last earlier action that involves its first object-part argument (how
    // that object came to be where it is: the grasp of a placement), or kNoAction, then the
    // earlier actions that do not involve it, in order.
    const std::vector<ActionId>& key(std::size_t j) {
      key_.assign({sequence_[j], kNoAction});
      const int object = first_object(sequence_[j]);
      for (std::size_t i = 0; i < j; ++i) {
        const std::vector<int>& args = task_.arguments(sequence_[i]);
        const std::vector<int>& params = task_.schema(sequence_[i]).object_params;
        const bool involves = object >= 0 && std::any_of(params.begin(), params.end(), [&](int p) {
                                return args[static_cast<std::size_t>(p)] == object;
                              });
        if (involves) {
          key_[1] = sequence_[i];
        } else {
          key_.push_back(sequence_[i]);
        }
      }
      return key_;
    }

    // The coarse key of `k`: its second element replaced by kCoarse (which no exact key holds).
    const std::vector<ActionId>& coarse(const std::vector<ActionId>& k) {
      coarse_key_ = k;
      coarse_key_[1] = kCoarse;
      return coarse_key_;
    }

    static constexpr ActionId kNoAction = std::numeric_limits<ActionId>::max();
    static constexpr ActionId kCoarse = std::numeric_limits<ActionId>::max() - 1;

    int first_object(ActionId a) const {
      const std::vector<int>& params = task_.schema(a).object_params;
      return params.empty() ? -1 : task_.arguments(a)[static_cast<std::size_t>(params.front())];
    }

    const Task& task_;
    double penalty_, coarse_penalty_;
    std::map<std::vector<ActionId>, int> counts_;  // exact and coarse keys (distinct by element 1)
    std::unordered_map<NodeId, double> base_;      // leaf -> unpenalized score (the tree keeps a float)
    std::vector<ActionId> sequence_, key_, coarse_key_;
  };

  // `leaf`'s path is infeasible. When its sequence bound is too (the evaluator solved it before the
  // path), its prefixes are bounded upward while infeasible and the shortest infeasible one is
  // cut. An evaluator's Evaluation::refuted_prefix says where the refuting rows lie: rows of the
  // last action (an occupied goal) say nothing of the shorter prefixes, which are not bounded;
  // rows of an earlier action (an impossible grasp) send the climb straight to the prefix that
  // ends with it. A verdict found by a solve names no rows: the parent is bounded next.
  static void refute_prefixes(SearchRun& run, NodeId leaf) {
    const Tree& tree = run.tree();
    int rows_within = 0;
    if (run.should_stop() || run.evaluate(leaf, BoundLevel::kSequence, &rows_within) || run.should_stop()) return;
    NodeId cut = kNoNode;
    NodeId a = next_prefix(tree, leaf, rows_within);
    while (a != kNoNode) {
      if (run.evaluate(a, BoundLevel::kSequence, &rows_within)) break;
      if (run.should_stop()) return;  // stopped without a verdict
      cut = a;
      a = next_prefix(tree, a, rows_within);
    }
    if (cut != kNoNode) run.prune(cut, true);
  }

  // The prefix of `id` to bound after `id`'s infeasible one: its ancestor of depth rows_within
  // when that is shorter, none when the rows are `id`'s own last action's, else the parent (none
  // at the root).
  static NodeId next_prefix(const Tree& tree, NodeId id, int rows_within) {
    const int depth = tree.node(id).depth;
    if (rows_within >= depth) return kNoNode;
    const int target = rows_within > 0 ? rows_within : depth - 1;
    NodeId a = id;
    while (a != kNoNode && tree.node(a).depth > target) a = tree.node(a).parent;
    return a == tree.root() ? kNoNode : a;
  }

  SearchOptions options_;
  bool by_cost_;
};

}  // namespace

void register_guided_search(SearchRegistry& registry) {
  registry.add("guided", [](const SearchOptions& o) { return std::make_unique<GuidedSearch>(o, false); },
               "best-first by predicted feasibility; path NLP above a relaxed threshold");
  registry.add("cost", [](const SearchOptions& o) { return std::make_unique<GuidedSearch>(o, true); },
               "best-first by predicted cost (lowest first); path NLP below a relaxed cost threshold");
}

}  // namespace dvr::logic
