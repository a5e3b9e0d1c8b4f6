// Strategy "dfs": depth first over the LGP tree, children in action-id order, solving the path NLP
// of every leaf when it is reached (no pose or sequence bounds, no predictor). Complete up to
// max_length like bfs, but its first solution need not be a shortest one: it is the first
// feasible goal-reaching sequence in lexicographic action order. Its frontier is one stack of
// at most max_length * branching nodes. All book-keeping (budget, Ctrl-C, counters, trace,
// solutions) is SearchRun's, as for the built-in strategies.
#include <vector>

#include "extension.h"
#include "logic/search_run.h"

namespace dvr_extension {
namespace {

using namespace dvr::logic;

class DepthFirstSearch final : public SearchStrategy {
 public:
  explicit DepthFirstSearch(const SearchOptions& options) : options_(options) {}
  std::string name() const override { return "dfs"; }

  SearchResult search(const SearchInputs& inputs) override {
    SearchRun run(name(), inputs, options_, needs_predictor());
    Tree& tree = run.tree();
    if (run.root_is_goal()) {
      run.add_solution(tree.root());
      return run.finish(SearchStatus::kSolved);
    }
    std::vector<NodeId> stack;
    if (tree.has_leaves()) stack.push_back(tree.root());
    while (!stack.empty()) {
      if (run.should_stop()) return run.finish(SearchStatus::kExhausted);
      const NodeId id = stack.back();
      stack.pop_back();
      if (tree.node(id).is_leaf()) {
        if (run.evaluate(id, BoundLevel::kPath) && run.add_solution(id)) return run.finish(SearchStatus::kSolved);
        continue;
      }
      if (!tree.can_expand(id)) continue;
      const auto children = run.expand(id);
      // Pushed last to first, so that the first child is explored first.
      for (NodeId c = children.second; c > children.first; --c) stack.push_back(c - 1);
    }
    return run.finish(SearchStatus::kExhausted);
  }

 private:
  SearchOptions options_;
};

}  // namespace

void register_depth_first_search(SearchRegistry& registry) {
  registry.add("dfs", [](const SearchOptions& o) { return std::make_unique<DepthFirstSearch>(o); },
               "depth first, children in action order; path NLP of every leaf (example extension)");
}

}  // namespace dvr_extension
