// bfs: breadth-first over goal-reaching sequences in order of length, solving the path NLP of
// every leaf as soon as it is created. All leaves of length d are solved before any of length
// d + 1, so the first feasible one is a shortest feasible sequence (ground truth for data sets).
// With SearchOptions::prune, every new node first gets that bound and an infeasible one cuts its
// subtree (a leaf whose bound is infeasible is not path-solved).
#include <deque>

#include "logic/search_run.h"

namespace dvr::logic {
namespace {

class BfsSearch : public SearchStrategy {
 public:
  explicit BfsSearch(const SearchOptions& options) : options_(options) {}
  std::string name() const override { return "bfs"; }

  SearchResult search(const SearchInputs& inputs) override {
    SearchRun run(name(), inputs, options_, needs_predictor());
    Tree& tree = run.tree();
    if (run.root_is_goal()) {
      run.add_solution(tree.root());
      return run.finish(SearchStatus::kSolved);
    }
    std::deque<NodeId> frontier;
    if (tree.has_leaves()) frontier.push_back(tree.root());
    while (!frontier.empty()) {
      if (run.should_stop()) return run.finish(SearchStatus::kExhausted);
      const NodeId id = frontier.front();
      frontier.pop_front();
      const auto children = run.expand(id);
      for (NodeId c = children.first; c < children.second; ++c) {
        if (options_.prune != SearchOptions::Prune::kNone) {
          if (run.should_stop()) return run.finish(SearchStatus::kExhausted);
          const BoundLevel level =
              options_.prune == SearchOptions::Prune::kPose ? BoundLevel::kPose : BoundLevel::kSequence;
          if (!run.evaluate(c, level)) {
            // A pose bound proves nothing; a sequence bound does when it is a relaxation.
            run.prune(c, level == BoundLevel::kSequence && run.sequence_bound_proves());
            continue;
          }
        }
        if (!tree.node(c).is_leaf()) {
          if (tree.can_expand(c)) frontier.push_back(c);
          continue;
        }
        if (run.should_stop()) return run.finish(SearchStatus::kExhausted);
        if (run.evaluate(c, BoundLevel::kPath) && run.add_solution(c)) return run.finish(SearchStatus::kSolved);
      }
    }
    return run.finish(SearchStatus::kExhausted);
  }

 private:
  SearchOptions options_;
};

}  // namespace

void register_bfs_search(SearchRegistry& registry) {
  registry.add("bfs", [](const SearchOptions& o) { return std::make_unique<BfsSearch>(o); },
               "breadth-first over leaves by length; path NLP for every leaf");
}

}  // namespace dvr::logic
