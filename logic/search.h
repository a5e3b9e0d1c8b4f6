// Search strategies over the LGP tree, registered by name and chosen by configuration:
// bfs, multibound, guided, classifier, cost (see docs/extending.md, "Adding a search strategy").
// Every strategy honours a time budget (seconds, wall clock), a maximum sequence length and a
// number of wanted solutions, counts NLPs per bound level, predictor queries and expansions, and
// records a trace that trace_json() / write_trace_json() turn into JSON.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/registry.h"
#include "logic/interfaces.h"
#include "logic/tree.h"

namespace dvr::logic {

enum class ThresholdMode { kRelaxed, kNone, kFixed };

struct SearchOptions {
  std::string strategy = "guided";
  double time_budget = std::numeric_limits<double>::infinity();  // seconds; <= 0 or inf: none
  int max_length = 0;    // longest action sequence considered (>= 1)
  int max_solutions = 1; // stop after this many path-feasible sequences; 0 = all
  // guided and cost: solve a leaf once its prediction passes the threshold; when none passes,
  // relax the threshold by `discount` (guided: threshold *= discount; cost: threshold /= discount).
  ThresholdMode threshold_mode = ThresholdMode::kRelaxed;
  double threshold = 0.5;        // guided: probability in [0, 1]
  double cost_threshold = 1.0;   // cost: predicted cost (>= 0)
  double discount = 0.5;         // in (0, 1)
  double classifier_threshold = 0.5;  // classifier: prune when the prediction is below
  // bfs: solve this bound on every new node and cut the subtree of an infeasible one (none: solve
  // only the leaves' paths). The sequence bound of a prefix is a relaxation of every completion,
  // so pruning by it keeps bfs complete (given a solver that finds feasible points); the pose
  // bound fixes earlier keys greedily and is not (see docs/architecture.md).
  enum class Prune { kNone, kPose, kSequence };
  Prune prune = Prune::kNone;
  // multibound: what an infeasible pose bound does to a node. kDefer (default) sets it aside
  // until every pose-feasible alternative is exhausted; a deferred node is then decided by its
  // sequence bound (a relaxation: an infeasible one cuts the subtree), so the search stays
  // complete up to max_length. kPrune cuts the subtree at once, as the rai code does (the pose
  // bound is not a relaxation, so that can lose feasible sequences; docs/architecture.md).
  enum class PoseInfeasible { kDefer, kPrune };
  PoseInfeasible pose_infeasible = PoseInfeasible::kDefer;
  // guided and cost: when a leaf's sequence bound is infeasible, bound its prefixes upward
  // (parent, grandparent, ...) while they are infeasible and cut the subtree of the shortest
  // infeasible one. A prefix's sequence bound is a relaxation of every completion, so the cut is
  // a proof and the search stays complete; one solve per distinct prefix refutes every leaf
  // below it. false: the paper's Algorithm 1 (leaves only).
  bool refute_prefixes = true;
  // guided and cost: after an infeasible path, the actions whose rows it left violated
  // (Evaluation::violated_actions) mark a failure of "that action, reached the same way, after
  // the same independent actions": the key is the action, the last earlier action that involves
  // its first object-part argument (Task::object_part), and the earlier actions that do not
  // involve it, in order. E.g. placing b1 on the goal with grasp m2 of the right arm while b2 has
  // not moved, whatever b1 went through before that grasp. A leaf's score is multiplied by
  // failure_penalty once per recorded failure of its most failed key (cost: its predicted cost
  // is divided by it), so the next leaves tried differ where the failures showed. The factor is
  // positive, so every leaf is still solved eventually (completeness is kept); 1 (default): off,
  // the paper's Algorithm 1.
  double failure_penalty = 1.0;  // in (0, 1]
  // guided and cost: a second, weaker factor for failures that share a leaf's key except for how
  // the object came to be held (the key without its second element: another grasp of the same
  // placement). A failure that matches exactly counts with failure_penalty only; one that
  // matches only this way, with coarse_failure_penalty. 1 (default): off.
  double coarse_failure_penalty = 1.0;  // in [failure_penalty, 1]
  bool trace = true;
};

// Reads a "search" section: strategy, time_budget, max_length, max_solutions, threshold_mode
// (relaxed | none | fixed), threshold, cost_threshold, discount, classifier_threshold, prune
// (none | pose | sequence), pose_infeasible (defer | prune), refute_prefixes, failure_penalty, coarse_failure_penalty,
// trace.
// Unknown keys and out-of-range values throw core::InputError naming file, line and key.
SearchOptions parse_search_options(const core::ConfigNode& section);
// Throws InputError(key) for inconsistent values (shared by the parser and programmatic use).
void validate_search_options(const SearchOptions& options, const core::InputLocation& where = {});

struct SearchInputs {
  const Task* task = nullptr;
  SkeletonEvaluator* evaluator = nullptr;
  Predictor* predictor = nullptr;  // required by guided, classifier and cost
};

// kExhausted: every sequence up to max_length was decided and none is feasible (a proof, given a
// solver that finds feasible points). kGaveUp: nothing admitted is left, but the strategy cut
// nodes by a test that proves nothing (a classifier's prediction, a pose bound with
// pose_infeasible: prune, bfs prune: pose) or left leaves below a fixed threshold, so a feasible
// sequence may exist.
enum class SearchStatus { kSolved, kExhausted, kBudgetExhausted, kInterrupted, kGaveUp };
const char* search_status_name(SearchStatus status);

struct SearchCounters {
  std::array<std::int64_t, kNumBoundLevels> nlps{};        // evaluator calls per level
  std::array<std::int64_t, kNumBoundLevels> infeasible{};  // of which infeasible
  std::int64_t predictor_queries = 0;
  std::int64_t nodes_expanded = 0;
  std::int64_t nodes_created = 0;
  std::int64_t leaves = 0;  // goal-reaching nodes created
  std::int64_t pruned = 0;  // subtrees cut by an infeasible bound or a low prediction
  std::int64_t relaxations = 0;
  double nlp_seconds = 0;   // sum of Evaluation::time
};

enum class TraceKind : std::uint8_t { kExpand, kPredict, kEvaluate, kPrune, kRelax, kSolution };

struct TraceEvent {
  double time = 0;  // seconds since the search started
  TraceKind kind = TraceKind::kExpand;
  NodeId node = kNoNode;
  std::uint16_t depth = 0;
  std::uint8_t level = 0;  // BoundLevel for kEvaluate
  bool feasible = false;
  double value = 0;  // prediction (kPredict), cost (kEvaluate, kSolution), threshold (kRelax)
};

struct Solution {
  NodeId node = kNoNode;
  std::vector<ActionId> actions;
  double cost = 0;
  double time_found = 0;  // seconds since the search started
};

struct SearchResult {
  std::string strategy;
  SearchOptions options;
  SearchStatus status = SearchStatus::kExhausted;
  std::vector<Solution> solutions;
  SearchCounters counters;
  std::vector<TraceEvent> trace;
  double seconds = 0;
  double final_threshold = 0;  // guided / cost
  std::size_t tree_nodes = 0;
  std::size_t tree_bytes = 0;
  std::shared_ptr<Tree> tree;  // kept for inspection (node ids in the trace refer to it)

  bool solved() const { return !solutions.empty(); }
};

class SearchStrategy {
 public:
  virtual ~SearchStrategy() = default;
  virtual std::string name() const = 0;
  // True when search() needs SearchInputs::predictor (a learned model): callers such as dvr plan
  // then load the domain's shipped model when none is named.
  virtual bool needs_predictor() const { return false; }
  // The kind of predictor search() needs when needs_predictor() (a model of another kind is
  // refused).
  virtual PredictionKind prediction_kind() const { return PredictionKind::kFeasibility; }
  // Throws core::Error when a required input (e.g. the predictor) is missing or of the wrong kind.
  virtual SearchResult search(const SearchInputs& inputs) = 0;
};

using SearchRegistry = core::Registry<SearchStrategy, const SearchOptions&>;
// The registry with the built-in strategies (bfs, multibound, guided, classifier, cost).
SearchRegistry& search_strategies();
// Creates options.strategy; an unknown name throws InputError(where).
std::unique_ptr<SearchStrategy> make_search_strategy(const SearchOptions& options, const core::InputLocation& where = {});
std::unique_ptr<SearchStrategy> make_search_strategy(const core::ConfigNode& section);

// The whole result as JSON text (actions by name); write_trace_json goes through core::AtomicFile.
std::string trace_json(const SearchResult& result, const Task& task);
void write_trace_json(const std::string& path, const SearchResult& result, const Task& task);

}  // namespace dvr::logic
