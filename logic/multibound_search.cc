// multibound: multi-bound LGP tree search. Breadth-first expansion; every new node gets its pose
// bound. Among pose-feasible leaves, the one with the lowest pose cost gets its sequence bound;
// among sequence-feasible leaves, the one with the lowest sequence cost gets its path NLP. One
// step of each per round; stop at max_solutions path-feasible leaves. A node whose pose bound is
// infeasible is deferred (SearchOptions::pose_infeasible, default): once nothing else is left,
// deferred nodes are taken in creation order; a deferred node whose sequence bound is infeasible
// is cut with its subtree (a relaxation: a proof when SkeletonEvaluator::
// sequence_bound_is_relaxation(), else the search gives up rather than proves), a deferred leaf with a feasible one joins the path
// queue, a deferred inner node is expanded (its children inherit the infeasible pose chain and
// are deferred in turn). So every sequence up to max_length is reachable: complete. With
// pose_infeasible: prune, an infeasible pose bound cuts the subtree at once (the rai code), and an
// exhausted search gave up (SearchStatus::kGaveUp) rather than proved that no plan exists.
//
// classifier (baseline): the same loop with a goal-independent feasibility classifier in place
// of the pose and sequence bounds: a new node whose prediction is below classifier_threshold is
// pruned; leaves get their path NLP in order of decreasing prediction. Incomplete: once a
// prediction pruned a node, an exhausted search reports kGaveUp.
#include <deque>
#include <queue>

#include "logic/search_run.h"

namespace dvr::logic {
namespace {

// (key, node): the smallest key first, ties by creation order.
using MinItem = std::pair<double, NodeId>;
using MinHeap = std::priority_queue<MinItem, std::vector<MinItem>, std::greater<MinItem>>;

class MultiboundSearch : public SearchStrategy {
 public:
  MultiboundSearch(const SearchOptions& options, bool classifier) : options_(options), classifier_(classifier) {}
  std::string name() const override { return classifier_ ? "classifier" : "multibound"; }
  bool needs_predictor() const override { return classifier_; }
  PredictionKind prediction_kind() const override { return PredictionKind::kClassifier; }

  SearchResult search(const SearchInputs& inputs) override {
    SearchRun run(name(), inputs, options_, needs_predictor(), prediction_kind());
    Tree& tree = run.tree();
    if (run.root_is_goal()) {
      run.add_solution(tree.root());
      return run.finish(SearchStatus::kSolved);
    }
    if (classifier_) run.start_predictor();
    std::deque<NodeId> frontier;
    if (tree.has_leaves()) frontier.push_back(tree.root());
    MinHeap pose_leaves;      // pose-feasible leaves by pose cost (multibound)
    MinHeap sequence_leaves;  // sequence-feasible leaves by sequence cost; classifier: by -prediction
    deferred_.clear();
    for (;;) {
      bool progressed = false;
      if (run.should_stop()) break;
      if (frontier.empty() && pose_leaves.empty() && sequence_leaves.empty() && !deferred_.empty()) {
        // Every pose-feasible alternative is exhausted: the oldest deferred node.
        const NodeId id = deferred_.front();
        deferred_.pop_front();
        if (!run.evaluate(id, BoundLevel::kSequence)) {
          run.prune(id, run.sequence_bound_proves());
        } else if (tree.node(id).is_leaf()) {
          sequence_leaves.emplace(tree.node(id).cost[static_cast<int>(BoundLevel::kSequence)], id);
        } else if (tree.can_expand(id)) {
          frontier.push_back(id);
        }
        continue;
      }
      if (!frontier.empty()) {
        progressed = true;
        const NodeId id = frontier.front();
        frontier.pop_front();
        if (tree.can_expand(id)) {
          const auto children = run.expand(id);
          for (NodeId c = children.first; c < children.second; ++c) {
            if (run.should_stop()) break;
            if (!admit(run, c)) continue;
            const Node& n = tree.node(c);
            if (n.is_leaf()) {
              if (classifier_) {
                sequence_leaves.emplace(-static_cast<double>(n.prediction), c);
              } else {
                pose_leaves.emplace(n.cost[static_cast<int>(BoundLevel::kPose)], c);
              }
            } else if (tree.can_expand(c)) {
              frontier.push_back(c);
            }
          }
          tree.release_predictor_state(id);
        }
      }
      if (run.should_stop()) break;
      if (!pose_leaves.empty()) {
        progressed = true;
        const NodeId leaf = pose_leaves.top().second;
        pose_leaves.pop();
        if (run.evaluate(leaf, BoundLevel::kSequence)) {
          sequence_leaves.emplace(tree.node(leaf).cost[static_cast<int>(BoundLevel::kSequence)], leaf);
        } else {
          run.prune(leaf, run.sequence_bound_proves());  // its path is never solved
        }
      }
      if (run.should_stop()) break;
      if (!sequence_leaves.empty()) {
        progressed = true;
        const NodeId leaf = sequence_leaves.top().second;
        sequence_leaves.pop();
        if (run.evaluate(leaf, BoundLevel::kPath) && run.add_solution(leaf)) return run.finish(SearchStatus::kSolved);
      }
      if (!progressed) break;
    }
    return run.finish(SearchStatus::kExhausted);
  }

 private:
  // The cheap test of a new node: its pose bound, or the classifier's prediction.
  bool admit(SearchRun& run, NodeId c) {
    const bool ok = classifier_ ? run.predict(c) >= options_.classifier_threshold : run.evaluate(c, BoundLevel::kPose);
    if (ok) return true;
    if (!classifier_ && options_.pose_infeasible == SearchOptions::PoseInfeasible::kDefer) {
      deferred_.push_back(c);
    } else {
      run.prune(c, false);  // a prediction or a pose bound proves nothing
    }
    return false;
  }

  SearchOptions options_;
  bool classifier_;
  std::deque<NodeId> deferred_;  // pose-infeasible nodes, in creation order (kDefer)
};

}  // namespace

void register_multibound_search(SearchRegistry& registry) {
  registry.add("multibound", [](const SearchOptions& o) { return std::make_unique<MultiboundSearch>(o, false); },
               "multi-bound LGP tree search: pose bound per node, sequence then path bound per leaf");
}

void register_classifier_search(SearchRegistry& registry) {
  registry.add("classifier", [](const SearchOptions& o) { return std::make_unique<MultiboundSearch>(o, true); },
               "multi-bound search with a goal-independent feasibility classifier instead of pose/sequence bounds");
}

}  // namespace dvr::logic
