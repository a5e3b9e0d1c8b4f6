// LGP tree expansion rate and memory per stored node (pick-and-place, 2 and 5 boxes), and the
// cost of `dvr count` (depth-first counting without a tree). Run:
//   build/bench/logic/dvr_logic_bench
#include <benchmark/benchmark.h>

#include <deque>

#include "domains/pick_place/problem.h"
#include "logic/count.h"
#include "logic/tree.h"

namespace {

using namespace dvr;

logic::Task boxes_task(int boxes) {
  std::vector<std::string> names;
  for (int i = 1; i <= boxes; ++i) names.push_back("b" + std::to_string(i));
  return domains::pick_place::make_task(names, "b1");
}

// Expands the whole tree breadth-first (every node on a path to a leaf of length <= L).
void BM_TreeExpandAll(benchmark::State& state) {
  const int boxes = static_cast<int>(state.range(0));
  const int max_length = static_cast<int>(state.range(1));
  const logic::Task task = boxes_task(boxes);
  std::int64_t expansions = 0, created = 0;
  std::size_t nodes = 0, node_bytes = 0, all_bytes = 0;
  for (auto _ : state) {
    logic::Tree tree(task, max_length);
    std::int64_t local = 0;
    for (logic::NodeId id = 0; id < tree.size(); ++id) {
      if (tree.can_expand(id)) {
        tree.expand(id);
        ++local;
      }
    }
    expansions += local;
    created += static_cast<std::int64_t>(tree.size()) - 1;
    nodes = tree.size();
    node_bytes = tree.node_bytes();
    all_bytes = tree.memory_bytes();
    benchmark::DoNotOptimize(tree.node(tree.size() - 1));
  }
  state.counters["expansions/s"] = benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kIsRate);
  state.counters["nodes/s"] = benchmark::Counter(static_cast<double>(created), benchmark::Counter::kIsRate);
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["sizeof(Node)"] = sizeof(logic::Node);
  state.counters["node_B/node"] = static_cast<double>(node_bytes) / static_cast<double>(nodes);
  state.counters["all_B/node"] = static_cast<double>(all_bytes) / static_cast<double>(nodes);
}
BENCHMARK(BM_TreeExpandAll)->Args({2, 6})->Args({5, 5})->Args({5, 6})->Unit(benchmark::kMillisecond);

void BM_CountWithoutTree(benchmark::State& state) {
  const int boxes = static_cast<int>(state.range(0));
  const int max_length = static_cast<int>(state.range(1));
  const logic::Task task = boxes_task(boxes);
  std::uint64_t visited = 0, last = 0;
  for (auto _ : state) {
    const logic::CountResult r = logic::count_goal_sequences(task, max_length);
    visited += r.nodes_visited;
    last = r.per_length.back();
    benchmark::DoNotOptimize(last);
  }
  state.counters["nodes_visited/s"] = benchmark::Counter(static_cast<double>(visited), benchmark::Counter::kIsRate);
  state.counters["count_at_L"] = static_cast<double>(last);
}
BENCHMARK(BM_CountWithoutTree)->Args({2, 6})->Args({5, 6})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
