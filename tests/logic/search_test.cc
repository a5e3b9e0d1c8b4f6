// Every search strategy on fake evaluators and predictors with known answers. The pushing task
// with F = 4 has 8 leaves of length 3 and 64 of length 4 (see count_test.cc); action ids follow
// the problem's object order: parts hook_shaft then hook_blade, faces o1_f1..o1_f4.
#include "logic/search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "core/interrupt.h"
#include "domains/pick_place/problem.h"
#include "domains/pushing/problem.h"
#include "logic/count.h"
#include "tests/logic/fakes.h"
#include "tests/testing/test_paths.h"

namespace dvr::logic {
namespace {

using testing::FakeEvaluator;
using testing::FakePredictor;

const char* kShortest = "(grasp hook) (push hook_blade o1 o1_f4) (final o1)";
const char* kLong = "(grasp hook) (push hook_shaft o1 o1_f1) (push hook_blade o1 o1_f2) (final o1)";

const Task& pushing4() {
  static const Task task = domains::pushing::make_task({{"o1", 4}}, "o1");
  return task;
}

const Task& pick_place(int boxes) {
  static const Task one = domains::pick_place::make_task({"b1"}, "b1");
  static const Task two = domains::pick_place::make_task({"b1", "b2"}, "b1");
  return boxes == 1 ? one : two;
}

SearchOptions options_for(const std::string& strategy, int max_length);

// The kind of predictor the strategy asks (a fake of that kind stands in for its model).
PredictionKind kind_for(const std::string& strategy) { return make_search_strategy(options_for(strategy, 1))->prediction_kind(); }

SearchOptions options_for(const std::string& strategy, int max_length) {
  SearchOptions o;
  o.strategy = strategy;
  o.max_length = max_length;
  return o;
}

SearchResult run(const SearchOptions& options, const Task& task, SkeletonEvaluator& evaluator,
                 Predictor* predictor = nullptr) {
  auto strategy = make_search_strategy(options);
  SearchInputs inputs{&task, &evaluator, predictor};
  return strategy->search(inputs);
}

std::string solution_text(const SearchResult& r, const Task& task, std::size_t i = 0) {
  return testing::sequence_text(task, r.solutions.at(i).actions);
}

bool is_prefix(const std::string& prefix, const std::string& of) {
  return prefix == of || of.compare(0, prefix.size() + 1, prefix + " ") == 0;
}

TEST(SearchRegistry, ListsTheBuiltInStrategies) {
  EXPECT_EQ(search_strategies().names(), (std::vector<std::string>{"bfs", "classifier", "cost", "guided", "multibound"}));
  EXPECT_THROW(make_search_strategy(options_for("dfs", 3)), core::InputError);
}

// needs_predictor() (what dvr plan reads to load a shipped model) says the truth: a strategy that
// claims it runs without a predictor does, and one that claims it needs one refuses to search without.
TEST(SearchRegistry, NeedsPredictorIsTrueExactlyForTheStrategiesThatAskOne) {
  const Task& task = pick_place(2);
  std::vector<std::string> needing;
  for (const std::string& name : search_strategies().names()) {
    auto strategy = make_search_strategy(options_for(name, 3));
    FakeEvaluator evaluator({});
    SearchInputs inputs{&task, &evaluator, nullptr};
    bool refused = false;
    try {
      strategy->search(inputs);
    } catch (const core::Error& e) {
      refused = std::string(e.what()).find("needs a predictor") != std::string::npos;
    }
    EXPECT_EQ(strategy->needs_predictor(), refused) << name;
    if (strategy->needs_predictor()) needing.push_back(name);
  }
  EXPECT_EQ(needing, (std::vector<std::string>{"classifier", "cost", "guided"}));
}

// A learned strategy refuses a model trained for another use: the guided search a goal-independent
// classifier or a cost model, the classifier baseline a goal-conditioned feasibility model.
TEST(SearchRegistry, LearnedStrategiesRefuseAPredictorOfAnotherKind) {
  const Task& task = pick_place(2);
  EXPECT_EQ(kind_for("guided"), PredictionKind::kFeasibility);
  EXPECT_EQ(kind_for("classifier"), PredictionKind::kClassifier);
  EXPECT_EQ(kind_for("cost"), PredictionKind::kCost);
  for (const std::string name : {"guided", "classifier", "cost"}) {
    for (const PredictionKind kind : {PredictionKind::kFeasibility, PredictionKind::kClassifier, PredictionKind::kCost}) {
      FakeEvaluator evaluator({});
      FakePredictor predictor([](const std::string&) { return 0.5; }, kind);
      const bool refused = [&] {
        try {
          run(options_for(name, 2), task, evaluator, &predictor);
        } catch (const core::Error& e) {
          EXPECT_NE(std::string(e.what()).find(std::string("needs a ") + prediction_kind_name(kind_for(name))),
                    std::string::npos)
              << e.what();
          return true;
        }
        return false;
      }();
      EXPECT_EQ(refused, kind != kind_for(name)) << name << " with a " << prediction_kind_name(kind) << " predictor";
    }
  }
}

TEST(SearchOptionsConfig, ReadsAllKeysAndRejectsBadOnesWithTheirLine) {
  auto config = core::ConfigNode::load_string(
      "search:\n  strategy: guided\n  max_length: 4\n  threshold: 0.8\n  discount: 0.25\n  threshold_mode: fixed\n", "s.yaml");
  SearchOptions o = parse_search_options(config["search"]);
  EXPECT_EQ(o.strategy, "guided");
  EXPECT_EQ(o.max_length, 4);
  EXPECT_DOUBLE_EQ(o.threshold, 0.8);
  EXPECT_DOUBLE_EQ(o.discount, 0.25);
  EXPECT_EQ(o.threshold_mode, ThresholdMode::kFixed);

  auto bad = core::ConfigNode::load_string("search:\n  max_length: 4\n  discount: 1.5\n", "s.yaml");
  try {
    parse_search_options(bad["search"]);
    FAIL() << "discount 1.5 accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.location().line, 3);
    EXPECT_NE(std::string(e.what()).find("discount"), std::string::npos) << e.what();
  }
  EXPECT_EQ(o.pose_infeasible, SearchOptions::PoseInfeasible::kDefer);
  auto prune = core::ConfigNode::load_string("search:\n  max_length: 4\n  pose_infeasible: prune\n", "s.yaml");
  EXPECT_EQ(parse_search_options(prune["search"]).pose_infeasible, SearchOptions::PoseInfeasible::kPrune);
  EXPECT_TRUE(o.refute_prefixes);
  auto leaves_only = core::ConfigNode::load_string("search:\n  max_length: 4\n  refute_prefixes: false\n", "s.yaml");
  EXPECT_FALSE(parse_search_options(leaves_only["search"]).refute_prefixes);
  auto wrong = core::ConfigNode::load_string("search:\n  max_length: 4\n  pose_infeasible: skip\n", "s.yaml");
  try {
    parse_search_options(wrong["search"]);
    FAIL() << "pose_infeasible skip accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.location().line, 3);
    EXPECT_NE(std::string(e.what()).find("defer or prune"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(o.failure_penalty, 1.0);
  auto penalty = core::ConfigNode::load_string("search:\n  max_length: 4\n  failure_penalty: 0.1\n", "s.yaml");
  EXPECT_DOUBLE_EQ(parse_search_options(penalty["search"]).failure_penalty, 0.1);
  // A section that must be rejected, with the offending key's line and the expected range named.
  auto expect_rejected = [](const std::string& yaml, int line, const std::string& expected) {
    auto section = core::ConfigNode::load_string(yaml, "s.yaml");
    try {
      parse_search_options(section["search"]);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.location().line, line) << yaml;
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  for (const char* value : {"0", "1.5", "-0.2"}) {
    expect_rejected(std::string("search:\n  max_length: 4\n  failure_penalty: ") + value + "\n", 3, "(0, 1]");
  }
  EXPECT_DOUBLE_EQ(o.coarse_failure_penalty, 1.0);
  auto coarse = core::ConfigNode::load_string("search:\n  max_length: 4\n  failure_penalty: 0.1\n  coarse_failure_penalty: 0.5\n",
                                              "s.yaml");
  EXPECT_DOUBLE_EQ(parse_search_options(coarse["search"]).coarse_failure_penalty, 0.5);
  // A coarse match is weaker than an exact one: below failure_penalty (0.1 here) or above 1 is an error.
  for (const char* value : {"0.05", "1.5", "0"}) {
    expect_rejected(std::string("search:\n  max_length: 4\n  failure_penalty: 0.1\n  coarse_failure_penalty: ") + value + "\n",
                    4, "[failure_penalty = 0.1, 1]");
  }
  auto typo = core::ConfigNode::load_string("search:\n  max_length: 4\n  treshold: 0.5\n", "s.yaml");
  EXPECT_THROW(parse_search_options(typo["search"]), core::InputError);
  auto unknown = core::ConfigNode::load_string("search:\n  strategy: nope\n  max_length: 4\n", "s.yaml");
  EXPECT_THROW(make_search_strategy(unknown["search"]), core::InputError);
}

// ---------------------------------------------------------------------------------------- bfs

TEST(BfsSearch, ReturnsAShortestFeasibleSequence) {
  // kShortest is the last of the 8 length-3 leaves (its push uses the last part and face), so
  // bfs solves exactly the 8 length-3 path NLPs and never looks at length 4, where kLong is.
  FakeEvaluator evaluator({{kShortest, 2.0}, {kLong, 1.0}});
  SearchResult r = run(options_for("bfs", 4), pushing4(), evaluator);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kShortest);
  EXPECT_EQ(r.counters.nlps[2], 8);
  EXPECT_EQ(r.counters.nlps[0] + r.counters.nlps[1], 0);
  for (const auto& call : evaluator.calls) EXPECT_EQ(std::count(call.first.begin(), call.first.end(), '('), 3) << call.first;
  EXPECT_DOUBLE_EQ(r.solutions[0].cost, 2.0);
}

TEST(BfsSearch, WithAllSolutionsSolvesEveryLeafOnceInOrderOfLength) {
  FakeEvaluator evaluator({{kShortest, 2.0}, {kLong, 1.0}});
  SearchOptions o = options_for("bfs", 4);
  o.max_solutions = 0;
  SearchResult r = run(o, pushing4(), evaluator);
  EXPECT_EQ(r.status, SearchStatus::kExhausted);
  ASSERT_EQ(r.solutions.size(), 2u);
  EXPECT_EQ(solution_text(r, pushing4(), 0), kShortest);
  EXPECT_EQ(solution_text(r, pushing4(), 1), kLong);
  EXPECT_EQ(r.counters.nlps[2], 72);  // 2F + (2F)^2 leaves
  std::set<std::string> distinct;
  for (const auto& call : evaluator.calls) distinct.insert(call.first);
  EXPECT_EQ(distinct.size(), 72u);
  EXPECT_EQ(r.counters.leaves, 72);
}

TEST(BfsSearch, ReportsExhaustionWhenNothingIsFeasible) {
  FakeEvaluator evaluator({});
  SearchResult r = run(options_for("bfs", 3), pick_place(1), evaluator);
  EXPECT_EQ(r.status, SearchStatus::kExhausted);
  EXPECT_TRUE(r.solutions.empty());
  EXPECT_EQ(r.counters.nlps[2], 8 + 32);  // every leaf of length 2 and 3 (count_test.cc)
}

// Budget: a slow evaluator and a tree with thousands of leaves; each strategy must stop with
// kBudgetExhausted long before it could have solved them all.
TEST(AllStrategies, StopWhenTheTimeBudgetIsSpent) {
  const Task& task = pick_place(2);
  const std::uint64_t leaves = count_goal_sequences(task, 5).total();
  ASSERT_GT(leaves, 1000u);
  for (const std::string name : {"bfs", "multibound", "guided", "classifier", "cost"}) {
    FakeEvaluator evaluator({});
    evaluator.bound_rule = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return true; };
    evaluator.sleep_seconds = 0.005;
    FakePredictor predictor([](const std::string&) { return 0.7; },
                            kind_for(name));
    SearchOptions o = options_for(name, 5);
    o.time_budget = 0.1;
    SearchResult r = run(o, task, evaluator, &predictor);
    EXPECT_EQ(r.status, SearchStatus::kBudgetExhausted) << name;
    const auto nlps = r.counters.nlps[0] + r.counters.nlps[1] + r.counters.nlps[2];
    EXPECT_LT(nlps, static_cast<std::int64_t>(leaves) / 2) << name;
    EXPECT_GT(nlps, 0) << name;
  }
}

// An evaluation that the deadline cuts short (Evaluation::stopped) is no verdict: every strategy
// stops at once with kBudgetExhausted, records no bound for that node and prunes nothing after
// it, and the evaluator is handed the search's own budget.
TEST(AllStrategies, StoppedEvaluationEndsTheSearchWithoutAVerdict) {
  for (const std::string name : {"bfs", "multibound", "guided", "classifier", "cost"}) {
    FakeEvaluator evaluator({{kShortest, 2.0}});
    evaluator.bound_rule = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return true; };
    evaluator.sleep_seconds = 0.2;
    evaluator.stop_when_expired = true;
    FakePredictor predictor([](const std::string&) { return 0.7; }, kind_for(name));
    SearchOptions o = options_for(name, 4);
    o.time_budget = 0.05;
    SearchResult r = run(o, pushing4(), evaluator, &predictor);
    EXPECT_EQ(r.status, SearchStatus::kBudgetExhausted) << name;
    ASSERT_EQ(evaluator.calls.size(), 1u) << name;  // the first evaluation outlasts the budget
    EXPECT_EQ(evaluator.budgets[0], 0.05) << name;
    EXPECT_EQ(r.counters.infeasible[0] + r.counters.infeasible[1] + r.counters.infeasible[2], 0) << name;
    EXPECT_EQ(r.counters.pruned, 0) << name;
    EXPECT_TRUE(r.solutions.empty()) << name;
    for (NodeId id = 0; id < static_cast<NodeId>(r.tree->size()); ++id) {
      for (int l = 0; l < kNumBoundLevels; ++l) {
        EXPECT_EQ(r.tree->node(id).bound(static_cast<BoundLevel>(l)), BoundStatus::kUnknown) << name << " node " << id;
      }
    }
  }
}

// A time budget of zero, a negative one and +inf all mean "no budget" (logic/search.h): bfs runs
// to its answer (kShortest after the 8 length-3 leaves) whatever the clock says; NaN is refused.
// The YAML forms 0 and .inf read the same way.
TEST(AllStrategies, ZeroNegativeOrInfiniteTimeBudgetIsNoBudget) {
  for (const double budget : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    FakeEvaluator evaluator({{kShortest, 2.0}});
    SearchOptions o = options_for("bfs", 4);
    o.time_budget = budget;
    SearchResult r = run(o, pushing4(), evaluator);
    ASSERT_EQ(r.status, SearchStatus::kSolved) << "budget " << budget;
    EXPECT_EQ(solution_text(r, pushing4()), kShortest);
    EXPECT_EQ(r.counters.nlps[2], 8) << "budget " << budget;
  }
  SearchOptions nan = options_for("bfs", 4);
  nan.time_budget = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate_search_options(nan), core::InputError);
  for (const char* text : {"0", ".inf"}) {
    auto config = core::ConfigNode::load_string(std::string("search:\n  max_length: 4\n  time_budget: ") + text + "\n", "s.yaml");
    const double b = parse_search_options(config["search"]).time_budget;
    EXPECT_TRUE(b == 0.0 || std::isinf(b)) << text << " -> " << b;
  }
}

// Interruption (core::request_interrupt, SIGINT in the CLI): every strategy finishes the NLP in
// hand, solves no other and reports kInterrupted (not kBudgetExhausted or kExhausted). One
// requested before the search starts stops it before any NLP.
class InterruptingEvaluator : public FakeEvaluator {
 public:
  explicit InterruptingEvaluator(std::size_t at_call) : FakeEvaluator({}), at_call_(at_call) {
    bound_rule = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return true; };
  }
  Evaluation evaluate(const Task& task, const std::vector<ActionId>& skeleton, BoundLevel level,
                      const core::Deadline& deadline) override {
    Evaluation e = FakeEvaluator::evaluate(task, skeleton, level, deadline);
    if (calls.size() == at_call_) core::request_interrupt();
    return e;
  }

 private:
  std::size_t at_call_;
};

TEST(AllStrategies, StopWithInterruptedAfterTheNlpInHand) {
  const Task& task = pick_place(2);
  for (const std::string name : {"bfs", "multibound", "guided", "classifier", "cost"}) {
    for (const std::size_t at : {std::size_t{0}, std::size_t{3}}) {
      InterruptingEvaluator evaluator(at);
      FakePredictor predictor([](const std::string&) { return 0.7; },
                              kind_for(name));
      if (at == 0) core::request_interrupt();
      SearchResult r = run(options_for(name, 5), task, evaluator, &predictor);
      core::clear_interrupt();
      EXPECT_EQ(r.status, SearchStatus::kInterrupted) << name << " at " << at;
      EXPECT_EQ(evaluator.calls.size(), at) << name << " at " << at;
      EXPECT_EQ(r.counters.nlps[0] + r.counters.nlps[1] + r.counters.nlps[2], static_cast<std::int64_t>(at)) << name;
      EXPECT_TRUE(r.solutions.empty()) << name;
    }
  }
  EXPECT_STREQ(search_status_name(SearchStatus::kInterrupted), "interrupted");
}

// -------------------------------------------------------------------------------- multibound

TEST(MultiboundSearch, PrunesPoseInfeasibleSubtreesAndCountsEachBound) {
  // One box, max length 3, path-feasible only for a handover. Pose bounds are feasible exactly
  // for prefixes of it. By hand: the root's 8 grasps get pose bounds (7 pruned); the feasible
  // grasp(right, m3) has 5 children on paths to leaves (4 handover grasps, place(right, goal));
  // place(right, table) cannot reach the goal in one step and is never created), 4 of them pruned;
  // grasp(left, m2) has one child, the leaf place(left, goal). Pose: 8 + 5 + 1 = 14. Sequence and
  // path: 1 each.
  const char* target = "(grasp right b1 m3) (grasp left b1 m2) (place left b1 goal)";
  FakeEvaluator evaluator({{target, 3.0}});
  SearchOptions o = options_for("multibound", 3);
  o.pose_infeasible = SearchOptions::PoseInfeasible::kPrune;
  SearchResult r = run(o, pick_place(1), evaluator);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pick_place(1)), target);
  EXPECT_EQ(r.counters.nlps[0], 14);
  EXPECT_EQ(r.counters.nlps[1], 1);
  EXPECT_EQ(r.counters.nlps[2], 1);
  EXPECT_EQ(r.counters.infeasible[0], 7 + 4);
  EXPECT_EQ(r.counters.pruned, 7 + 4);
  // Nothing below a pose-infeasible node was ever evaluated.
  std::set<std::string> infeasible;
  for (const auto& call : evaluator.calls) {
    for (const auto& bad : infeasible) EXPECT_FALSE(is_prefix(bad, call.first)) << call.first << " below " << bad;
    if (call.second == BoundLevel::kPose && !evaluator.is_prefix_of_feasible(call.first)) infeasible.insert(call.first);
  }
}

// The pose bound is not a relaxation: here it is infeasible everywhere, while the sequence bound
// is feasible for the prefixes of a path-feasible sequence. By hand, max length 2, one box: the
// root's 8 grasps get pose bounds (all deferred); with nothing else left, each gets its sequence
// bound (7 cut); the feasible grasp(left, m2) is expanded: its one child on a path to a leaf,
// place(left, goal), gets a pose bound (deferred), then its sequence bound and its path. Pose
// 8 + 1, sequence 8 + 1, path 1, 7 cut. With pose_infeasible: prune the search finds nothing.
TEST(MultiboundSearch, DefersPoseInfeasibleNodesAndStaysComplete) {
  const char* target = "(grasp left b1 m2) (place left b1 goal)";
  FakeEvaluator evaluator({{target, 1.0}});
  evaluator.bound_rule = [&](const std::string& text, const std::vector<ActionId>&, BoundLevel level) {
    return level == BoundLevel::kSequence && evaluator.is_prefix_of_feasible(text);
  };
  SearchResult r = run(options_for("multibound", 2), pick_place(1), evaluator);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pick_place(1)), target);
  EXPECT_EQ(r.counters.nlps[0], 9);
  EXPECT_EQ(r.counters.nlps[1], 9);
  EXPECT_EQ(r.counters.nlps[2], 1);
  EXPECT_EQ(r.counters.pruned, 7);

  FakeEvaluator pruning({{target, 1.0}});
  pruning.bound_rule = evaluator.bound_rule;
  SearchOptions o = options_for("multibound", 2);
  o.pose_infeasible = SearchOptions::PoseInfeasible::kPrune;
  const SearchResult p = run(o, pick_place(1), pruning);
  EXPECT_EQ(p.status, SearchStatus::kGaveUp);  // the pose bound cut the only plan: no proof
  EXPECT_EQ(p.counters.nlps[0], 8);
  EXPECT_EQ(p.counters.nlps[1], 0);
}

TEST(MultiboundSearch, SolvesPathOnlyForSequenceFeasibleLeavesAndStopsAfterKSolutions) {
  const char* a = "(grasp left b1 m1) (place left b1 goal)";
  const char* b = "(grasp right b1 m4) (place right b1 goal)";
  FakeEvaluator evaluator({{a, 1.0}, {b, 2.0}});
  // Pose bounds always feasible; sequence bounds feasible only for the two listed leaves.
  evaluator.bound_rule = [&](const std::string& text, const std::vector<ActionId>&, BoundLevel level) {
    return level == BoundLevel::kPose || evaluator.is_prefix_of_feasible(text);
  };
  SearchOptions o = options_for("multibound", 2);
  o.max_solutions = 2;
  SearchResult r = run(o, pick_place(1), evaluator);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  ASSERT_EQ(r.solutions.size(), 2u);
  std::set<std::string> found{solution_text(r, pick_place(1), 0), solution_text(r, pick_place(1), 1)};
  EXPECT_EQ(found, (std::set<std::string>{a, b}));
  EXPECT_EQ(r.counters.nlps[2], 2);  // path NLPs only for the two sequence-feasible leaves
  for (const auto& call : evaluator.calls) {
    if (call.second == BoundLevel::kPath) {
      EXPECT_TRUE(call.first == a || call.first == b) << call.first;
    }
  }
}

// ------------------------------------------------------------------------------------ guided

double prefix_score(const std::string& text, const std::string& target, double on_path, double off_path) {
  return is_prefix(text, target) ? on_path : off_path;
}

TEST(GuidedSearch, AGoodPredictorNeedsOneNlp) {
  // Predictions 0.9 on the way to kLong, 0.2 elsewhere, threshold 0.5. Expansions by hand: root,
  // grasp, push(shaft, f1), push(blade, f2) = 4; created children 1 + 8 + 9 + 1 = 19, each
  // predicted once from its parent's state.
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) { return prefix_score(t, kLong, 0.9, 0.2); });
  SearchResult r = run(options_for("guided", 4), pushing4(), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kLong);
  EXPECT_EQ(r.counters.nlps[2], 1);
  EXPECT_EQ(r.counters.nodes_expanded, 4);
  EXPECT_EQ(r.counters.nodes_created, 19);
  EXPECT_EQ(r.counters.predictor_queries, 19);
  EXPECT_EQ(predictor.steps, 19);
  EXPECT_EQ(predictor.initial_calls, 1);
  EXPECT_EQ(predictor.missing_parent_states, 0);
  EXPECT_EQ(r.counters.relaxations, 0);
}

// A predictor that answers whole sibling sets (as the network does) and records the calls.
class BatchingPredictor : public FakePredictor {
 public:
  using FakePredictor::FakePredictor;
  std::vector<Prediction> step_batch(const Task& task, const PredictorState& parent,
                                     const std::vector<ActionId>& actions) override {
    batch_sizes.push_back(actions.size());
    return FakePredictor::step_batch(task, parent, actions);  // the default loop over step()
  }
  std::vector<std::size_t> batch_sizes;
};

TEST(GuidedSearch, ScoresAllChildrenOfAnExpandedNodeInOneBatchedCall) {
  // The same search as above: 4 expansions creating 1, 8, 9 and 1 children.
  FakeEvaluator evaluator({{kLong, 1.0}});
  BatchingPredictor predictor([](const std::string& t) { return prefix_score(t, kLong, 0.9, 0.2); });
  SearchResult r = run(options_for("guided", 4), pushing4(), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kLong);
  EXPECT_EQ(predictor.batch_sizes, (std::vector<std::size_t>{1, 8, 9, 1}));
  EXPECT_EQ(r.counters.predictor_queries, 19);
  EXPECT_EQ(predictor.missing_parent_states, 0);
  std::size_t predict_events = 0;
  for (const TraceEvent& e : r.trace) predict_events += e.kind == TraceKind::kPredict;
  EXPECT_EQ(predict_events, 19u);
}

// Completeness: the adversary scores the only feasible leaf (and its own prefixes) lowest, 0.
TEST(GuidedSearch, WithRelaxationFindsTheLeafAnAdversarialPredictorScoresLowest) {
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) {
    return t != "(grasp hook)" && is_prefix(t, kLong) ? 0.0 : 0.6;
  });
  SearchOptions o = options_for("guided", 4);
  o.threshold = 0.9;
  o.discount = 0.5;
  o.refute_prefixes = false;  // the paper's Algorithm 1: every leaf is solved before the last
  SearchResult r = run(o, pushing4(), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kLong);
  EXPECT_EQ(r.counters.nlps[2], 72);  // every other leaf first, then the feasible one
  EXPECT_EQ(evaluator.calls.back().first, kLong);
  EXPECT_GE(r.counters.relaxations, 1);
  EXPECT_LE(r.final_threshold, 0.0);

  // With prefix refutation (the default) the adversary is beaten too, with fewer path NLPs: the
  // cuts are proofs, so relaxation still reaches the leaf scored lowest.
  FakeEvaluator refuting({{kLong, 1.0}});
  o.refute_prefixes = true;
  const SearchResult c = run(o, pushing4(), refuting, &predictor);
  ASSERT_EQ(c.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(c, pushing4()), kLong);
  EXPECT_LT(c.counters.nlps[2], 72);
  EXPECT_GT(c.counters.pruned, 0);
  EXPECT_GE(c.counters.relaxations, 1);
}

TEST(GuidedSearch, WithoutRelaxationTheAdversaryWins) {
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) { return t != "(grasp hook)" && is_prefix(t, kLong) ? 0.0 : 0.6; });
  SearchOptions o = options_for("guided", 4);
  o.threshold = 0.5;
  o.threshold_mode = ThresholdMode::kFixed;
  o.refute_prefixes = false;
  SearchResult r = run(o, pushing4(), evaluator, &predictor);
  EXPECT_EQ(r.status, SearchStatus::kGaveUp);  // leaves below the fixed threshold were never tried
  EXPECT_TRUE(r.solutions.empty());
  EXPECT_EQ(r.counters.nlps[2], 71);  // all leaves at 0.6, never the one at 0
  EXPECT_EQ(r.counters.relaxations, 0);
  // Prefix refutation does not rescue a fixed threshold: the leaf is still never tried.
  FakeEvaluator refuting({{kLong, 1.0}});
  o.refute_prefixes = true;
  const SearchResult c = run(o, pushing4(), refuting, &predictor);
  EXPECT_EQ(c.status, SearchStatus::kGaveUp);
  EXPECT_TRUE(c.solutions.empty());
  for (const auto& call : refuting.calls) EXPECT_NE(call.first, kLong);
}

TEST(GuidedSearch, NoThresholdSolvesLeavesAsSoonAsTheyAreBest) {
  // With no threshold the first leaf created is solved right away: after expanding root, grasp
  // and the best push, the length-3 leaf under it is the only leaf, so it is solved first.
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) { return prefix_score(t, kLong, 0.9, 0.2); });
  SearchOptions o = options_for("guided", 4);
  o.threshold_mode = ThresholdMode::kNone;
  SearchResult r = run(o, pushing4(), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kLong);
  EXPECT_EQ(r.counters.nlps[2], 2);
  EXPECT_EQ(evaluator.calls.front().first, "(grasp hook) (push hook_shaft o1 o1_f1) (final o1)");
}

// Prefix refutation. The adversary scores kLong's prefixes below grasp 0.1 and everything else
// 0.9; no threshold, so each leaf is solved as soon as it exists. Sequence bounds are feasible
// exactly for kLong's prefixes. By hand: grasp's 8 pushes are expanded best first, shaft f1 (0.1)
// last. Under each of the other 7, the final leaf is solved (path infeasible), then its sequence
// bound (infeasible), its parent's (infeasible) and grasp's (feasible, once): the push is cut with
// its 8 unsolved pushes below. Under shaft f1: its final leaf (parent feasible: no cut), then the
// 7 pushes scored 0.9, each expanded, its leaf solved and the push cut (its parent shaft f1 is
// feasible), then blade f2's leaf, kLong. Paths 7 + 1 + 7 + 1 = 16 (72 without refutation);
// sequence bounds 7 * 2 + 1 + 2 + 7 * 2 = 31; cuts 7 + 7.
TEST(GuidedSearch, RefutingAPrefixCutsEveryLeafBelowIt) {
  for (const int variant : {0, 1, 2}) {
    const bool refute = variant == 0;  // 1: refute_prefixes off; 2: a sequence bound that proves nothing
    FakeEvaluator evaluator({{kLong, 1.0}});
    evaluator.relaxation = variant != 2;
    FakePredictor predictor([](const std::string& t) { return t != "(grasp hook)" && is_prefix(t, kLong) ? 0.1 : 0.9; });
    SearchOptions o = options_for("guided", 4);
    o.threshold_mode = ThresholdMode::kNone;
    o.refute_prefixes = variant != 1;
    SearchResult r = run(o, pushing4(), evaluator, &predictor);
    ASSERT_EQ(r.status, SearchStatus::kSolved) << variant;
    EXPECT_EQ(solution_text(r, pushing4()), kLong);
    if (!refute) {
      EXPECT_EQ(r.counters.nlps[2], 72) << variant;
      EXPECT_EQ(r.counters.nlps[1], 0) << variant;
      continue;
    }
    EXPECT_EQ(r.counters.nlps[2], 16);
    EXPECT_EQ(r.counters.nlps[1], 31);
    EXPECT_EQ(r.counters.pruned, 14);
    // Nothing below a cut prefix is evaluated after the cut.
    std::set<std::string> cut;
    for (const TraceEvent& e : r.trace) {
      if (e.kind == TraceKind::kPrune) cut.insert(testing::sequence_text(pushing4(), r.tree->sequence(e.node)));
      if (e.kind != TraceKind::kEvaluate) continue;
      const std::string text = testing::sequence_text(pushing4(), r.tree->sequence(e.node));
      for (const auto& c : cut) EXPECT_FALSE(is_prefix(c, text)) << text << " below the cut " << c;
    }
    EXPECT_EQ(cut.size(), 14u);
  }
}

// Where the refuting rows lie steers the climb. The same search as above. (a) Every infeasible
// bound is refuted by rows of its own last action: no prefix is bounded, nothing is cut, and all
// 72 leaves are solved (71 sequence bounds). (b) The evaluator names the shortest infeasible
// prefix: each climb goes straight to it (never to grasp or shaft f1, which are feasible): paths
// 16, sequence bounds 7 * 2 + 1 + 7 * 2 = 29, cuts 14.
TEST(GuidedSearch, RefutingRowsOfAnEarlierActionSendTheClimbStraightToItsPrefix) {
  for (const bool own_rows : {true, false}) {
    FakeEvaluator evaluator({{kLong, 1.0}});
    evaluator.refuted_rule = [&](const Task& task, const std::vector<ActionId>& skeleton) {
      if (own_rows) return static_cast<int>(skeleton.size());
      for (std::size_t n = 1; n <= skeleton.size(); ++n) {
        const std::vector<ActionId> prefix(skeleton.begin(), skeleton.begin() + static_cast<long>(n));
        if (!evaluator.is_prefix_of_feasible(testing::sequence_text(task, prefix))) return static_cast<int>(n);
      }
      return 0;
    };
    FakePredictor predictor([](const std::string& t) { return t != "(grasp hook)" && is_prefix(t, kLong) ? 0.1 : 0.9; });
    SearchOptions o = options_for("guided", 4);
    o.threshold_mode = ThresholdMode::kNone;
    SearchResult r = run(o, pushing4(), evaluator, &predictor);
    ASSERT_EQ(r.status, SearchStatus::kSolved) << own_rows;
    EXPECT_EQ(solution_text(r, pushing4()), kLong);
    EXPECT_EQ(r.counters.nlps[2], own_rows ? 72 : 16) << own_rows;
    EXPECT_EQ(r.counters.nlps[1], own_rows ? 71 : 29) << own_rows;
    EXPECT_EQ(r.counters.pruned, own_rows ? 0 : 14) << own_rows;
    for (const auto& call : evaluator.calls) {
      if (!own_rows) {
        EXPECT_TRUE(call.first != "(grasp hook)" && call.first != "(grasp hook) (push hook_shaft o1 o1_f1)");
      }
    }
  }
}

// With nothing feasible, the first leaf's refutation climbs to grasp and cuts the whole tree:
// one path NLP, three sequence bounds, and the exhaustion is a proof.
TEST(GuidedSearch, RefutationProvesANoSolutionTaskWithOneLeaf) {
  FakeEvaluator evaluator({});
  FakePredictor predictor([](const std::string&) { return 0.9; });
  SearchResult r = run(options_for("guided", 4), pushing4(), evaluator, &predictor);
  EXPECT_EQ(r.status, SearchStatus::kExhausted);
  EXPECT_EQ(r.counters.nlps[2], 1);
  EXPECT_EQ(r.counters.nlps[1], 3);
  EXPECT_EQ(r.counters.pruned, 1);

  // The same with a sequence bound feasible everywhere: nothing is cut, all 72 leaves are solved.
  FakeEvaluator loose({});
  loose.bound_rule = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return true; };
  const SearchResult all = run(options_for("guided", 4), pushing4(), loose, &predictor);
  EXPECT_EQ(all.status, SearchStatus::kExhausted);
  EXPECT_EQ(all.counters.nlps[2], 72);
  EXPECT_EQ(all.counters.pruned, 0);
}

// The failure penalty on two boxes, b1 to the goal, up to 4 actions. The predictor scores 0.9
// every sequence that leaves b2 alone, 0.6 the prefixes of kMoveB2First and 0.2 the rest; every
// infeasible path reports its last action violated (placing b1 on the goal, as where b2 sits on
// it). Counted by hand, b2-free goal-reaching sequences: length 2, grasp (2 arms x 4 modes) and
// place: 8; length 3, a handover (2 x 4 x 4): 32; length 4, a regrasp from the table (8 x 8): 64,
// and two handovers (2 x 4 x 4 x 4): 128; in all 232, each ending with a placement of b1 on the
// goal by the arm that grasped it last, after actions that all involve b1. Without the penalty
// all 232 (0.9) are solved before kMoveB2First (0.6): 233 paths. With it, a failure records the
// placement with its grasp (arm and mode, the last action on b1) and nothing independent of b1:
// the first failure of each of the 2 x 4 grasps sends every leaf ending with it below the
// threshold, so 8 failures send all 232 there: 9 paths. With coarse_failure_penalty 0.5 as well,
// a failure also marks the same placement after any grasp (0.9 * 0.5 = 0.45 < 0.6): the first
// failure of each arm's placement on the goal sends all of that arm's leaves below kMoveB2First,
// so 2 failures do: 3 paths.
const char* kMoveB2First = "(grasp right b2 m1) (place right b2 table) (grasp right b1 m1) (place right b1 goal)";

double b2_score(const std::string& t) {
  if (is_prefix(t, kMoveB2First)) return 0.6;
  return t.find("b2") == std::string::npos ? 0.9 : 0.2;
}

TEST(GuidedSearch, AFailurePenaltyTriesLeavesThatChangeWhatTheFailedPathsShared) {
  struct Case {
    double penalty, coarse;
    int paths;
  };
  for (const Case c : {Case{1.0, 1.0, 233}, Case{0.1, 1.0, 9}, Case{0.1, 0.5, 3}}) {
    FakeEvaluator evaluator({{kMoveB2First, 1.0}});
    evaluator.bound_rule = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return true; };
    evaluator.violated_rule = [](const Task&, const std::vector<ActionId>& s) { return std::vector<int>{static_cast<int>(s.size())}; };
    FakePredictor predictor(b2_score);
    SearchOptions o = options_for("guided", 4);
    o.failure_penalty = c.penalty;
    o.coarse_failure_penalty = c.coarse;
    const SearchResult r = run(o, pick_place(2), evaluator, &predictor);
    ASSERT_EQ(r.status, SearchStatus::kSolved) << c.penalty << " " << c.coarse;
    EXPECT_EQ(solution_text(r, pick_place(2)), kMoveB2First);
    EXPECT_EQ(r.counters.nlps[2], c.paths) << c.penalty << " " << c.coarse;
    EXPECT_EQ(r.counters.relaxations, 0) << c.penalty << " " << c.coarse;
  }
}

// An exact failure counts with failure_penalty alone, not with the coarse penalty as well. Two
// boxes, b1 to the goal. The predictor leads the search down the feasible sequence's prefixes
// (0.99) and scores the other nodes below the threshold 0.5, so exactly two leaves are made
// before any relaxation: the short kPlaceM1 (0.95, the first path, infeasible, its placement
// violated) and the feasible regrasp, whose placement has the same key (after grasp right b1 m1)
// or matches only coarsely (after grasp right b1 m2). Penalty 0.75, coarse penalty 0.9: the
// exact regrasp (0.7) scores 0.7 * 0.75 = 0.525 (not 0.7 * 0.75 * 0.9 = 0.47) and is solved
// second with no relaxation; the coarse one (0.54) scores 0.54 * 0.9 = 0.486 and needs one
// relaxation (0.5 -> 0.25); with the coarse penalty off (1) it scores 0.54 and needs none.
TEST(GuidedSearch, AnExactFailureIsNotCountedAgainAsACoarseOne) {
  const char* kPlaceM1 = "(grasp right b1 m1) (place right b1 goal)";
  struct Case {
    const char* feasible;
    double score, coarse;
    int relaxations;
  };
  const char* exact = "(grasp right b1 m1) (place right b1 table) (grasp right b1 m1) (place right b1 goal)";
  const char* loose = "(grasp right b1 m1) (place right b1 table) (grasp right b1 m2) (place right b1 goal)";
  for (const Case c : {Case{exact, 0.7, 0.9, 0}, Case{exact, 0.7, 1.0, 0}, Case{loose, 0.54, 0.9, 1}, Case{loose, 0.54, 1.0, 0}}) {
    const std::string feasible = c.feasible;
    FakeEvaluator evaluator({{feasible, 1.0}});
    evaluator.bound_rule = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return true; };
    evaluator.violated_rule = [](const Task&, const std::vector<ActionId>& s) { return std::vector<int>{static_cast<int>(s.size())}; };
    FakePredictor predictor([&](const std::string& t) {
      if (t == kPlaceM1) return 0.95;
      if (t == feasible) return c.score;
      return is_prefix(t, feasible) ? 0.99 : 0.1;
    });
    SearchOptions o = options_for("guided", 4);
    o.failure_penalty = 0.75;
    o.coarse_failure_penalty = c.coarse;
    const SearchResult r = run(o, pick_place(2), evaluator, &predictor);
    ASSERT_EQ(r.status, SearchStatus::kSolved) << feasible;
    EXPECT_EQ(solution_text(r, pick_place(2)), feasible);
    EXPECT_EQ(r.counters.relaxations, c.relaxations) << feasible << " " << c.coarse;
    std::vector<std::string> paths;
    for (const auto& [text, level] : evaluator.calls) {
      if (level == BoundLevel::kPath) paths.push_back(text);
    }
    if (c.relaxations == 0) {
      EXPECT_EQ(paths, (std::vector<std::string>{kPlaceM1, feasible})) << feasible;
    }
  }
}

// The penalty reorders, it never drops a leaf: with the only feasible sequence among the
// penalised ones (a b2-free regrasp), the relaxed threshold still reaches it, after every leaf
// scored above its penalised score, with or without the coarse penalty. Without violated actions
// the penalty changes nothing.
TEST(GuidedSearch, AFailurePenaltyKeepsTheSearchComplete) {
  const char* regrasp = "(grasp left b1 m2) (place left b1 table) (grasp right b1 m3) (place right b1 goal)";
  FakePredictor predictor(b2_score);
  SearchOptions o = options_for("guided", 4);
  o.failure_penalty = 0.1;
  FakeEvaluator evaluator({{regrasp, 1.0}});
  evaluator.bound_rule = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return true; };
  evaluator.violated_rule = [](const Task&, const std::vector<ActionId>& s) { return std::vector<int>{static_cast<int>(s.size())}; };
  const SearchResult r = run(o, pick_place(2), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pick_place(2)), regrasp);
  EXPECT_GT(r.counters.relaxations, 0);
  // Before it, the b2-free leaves solved while unpenalised: at least the 8 failures, one per
  // grasp, that record the penalty (the regrasp's own grasp included).
  int b2_free_paths = 0;
  for (const auto& [text, level] : evaluator.calls) {
    if (level == BoundLevel::kPath && text.find("b2") == std::string::npos && text != regrasp) ++b2_free_paths;
  }
  EXPECT_GE(b2_free_paths, 8);
  // The same with the coarse penalty on top: more leaves are penalised, the regrasp is still found.
  SearchOptions both = o;
  both.coarse_failure_penalty = 0.5;
  FakeEvaluator again({{regrasp, 1.0}});
  again.bound_rule = evaluator.bound_rule;
  again.violated_rule = evaluator.violated_rule;
  const SearchResult c = run(both, pick_place(2), again, &predictor);
  ASSERT_EQ(c.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(c, pick_place(2)), regrasp);
  EXPECT_GT(c.counters.relaxations, 0);

  FakeEvaluator silent({{regrasp, 1.0}});
  silent.bound_rule = evaluator.bound_rule;
  SearchOptions off = o;
  off.failure_penalty = 1.0;
  const SearchResult a = run(o, pick_place(2), silent, &predictor);
  const SearchResult b = run(off, pick_place(2), silent, &predictor);
  EXPECT_EQ(a.counters.nlps[2], b.counters.nlps[2]);
  EXPECT_EQ(solution_text(a, pick_place(2)), regrasp);
}

TEST(GuidedSearch, NeedsAFeasibilityPredictor) {
  FakeEvaluator evaluator({});
  EXPECT_THROW(run(options_for("guided", 4), pushing4(), evaluator, nullptr), core::Error);
  FakePredictor cost([](const std::string&) { return 1.0; }, PredictionKind::kCost);
  EXPECT_THROW(run(options_for("guided", 4), pushing4(), evaluator, &cost), core::Error);
}

TEST(GuidedSearch, RejectsProbabilitiesOutsideTheUnitInterval) {
  FakeEvaluator evaluator({});
  FakePredictor predictor([](const std::string&) { return 1.5; });
  EXPECT_THROW(run(options_for("guided", 4), pushing4(), evaluator, &predictor), core::InternalError);
}

// -------------------------------------------------------------------------------------- cost

TEST(CostSearch, SolvesTheLeafWithTheLowestPredictedCostFirst) {
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) { return prefix_score(t, kLong, 0.5, 5.0); }, PredictionKind::kCost);
  SearchResult r = run(options_for("cost", 4), pushing4(), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kLong);
  EXPECT_EQ(r.counters.nlps[2], 1);
}

TEST(CostSearch, WithRelaxationFindsTheLeafPredictedMostExpensive) {
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) { return t != "(grasp hook)" && is_prefix(t, kLong) ? 100.0 : 2.0; },
                          PredictionKind::kCost);
  SearchOptions o = options_for("cost", 4);
  o.refute_prefixes = false;
  SearchResult r = run(o, pushing4(), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kLong);
  EXPECT_EQ(r.counters.nlps[2], 72);
  EXPECT_GE(r.final_threshold, 100.0);
}

// -------------------------------------------------------------------------------- classifier

TEST(ClassifierSearch, PrunesLowPredictionsInsteadOfSolvingBounds) {
  // 0.9 on the way to kLong, 0.1 elsewhere. By hand: of grasp's 8 pushes 7 are pruned; of
  // push(shaft, f1)'s 9 children (final + 8 pushes) 8 are pruned; one path NLP, no pose or
  // sequence NLPs.
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) { return prefix_score(t, kLong, 0.9, 0.1); }, PredictionKind::kClassifier);
  SearchResult r = run(options_for("classifier", 4), pushing4(), evaluator, &predictor);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(solution_text(r, pushing4()), kLong);
  EXPECT_EQ(r.counters.nlps[0] + r.counters.nlps[1], 0);
  EXPECT_EQ(r.counters.nlps[2], 1);
  EXPECT_EQ(r.counters.pruned, 15);
  EXPECT_EQ(predictor.missing_parent_states, 0);
}

TEST(ClassifierSearch, IsNotCompleteWhenTheClassifierIsWrong) {
  FakeEvaluator evaluator({{kLong, 1.0}});
  FakePredictor predictor([](const std::string& t) { return is_prefix(t, kLong) && t != "(grasp hook)" ? 0.1 : 0.9; },
                          PredictionKind::kClassifier);
  SearchResult r = run(options_for("classifier", 4), pushing4(), evaluator, &predictor);
  EXPECT_EQ(r.status, SearchStatus::kGaveUp);  // not "no plan exists": one does
  EXPECT_TRUE(r.solutions.empty());
}

// Exhaustion is reported as a proof (kExhausted) only when nothing was cut by a test that proves
// nothing: with no feasible sequence at all, the classifier that admits everything, bfs pruning
// by the sequence bound and guided with a fixed threshold that every leaf passes exhaust; bfs
// pruning by the pose bound, the classifier below its threshold and multibound with
// pose_infeasible: prune give up. With an evaluator whose sequence bound is no relaxation, bfs
// pruning by it and multibound give up too, while guided (which then solves every path) exhausts.
TEST(AllStrategies, ExhaustionIsAProofOnlyWithoutUnprovenCuts) {
  const auto all_infeasible = [](const std::string&, const std::vector<ActionId>&, BoundLevel) { return false; };
  struct Case {
    std::string strategy;
    double prediction;
    SearchStatus expected;
    std::function<void(SearchOptions&)> tweak;
    bool relaxation = true;
  };
  const std::vector<Case> cases = {
      {"classifier", 0.9, SearchStatus::kExhausted, [](SearchOptions&) {}},
      {"classifier", 0.1, SearchStatus::kGaveUp, [](SearchOptions&) {}},
      {"bfs", 0.5, SearchStatus::kExhausted, [](SearchOptions& o) { o.prune = SearchOptions::Prune::kSequence; }},
      {"bfs", 0.5, SearchStatus::kGaveUp, [](SearchOptions& o) { o.prune = SearchOptions::Prune::kPose; }},
      {"multibound", 0.5, SearchStatus::kExhausted, [](SearchOptions&) {}},
      {"multibound", 0.5, SearchStatus::kGaveUp,
       [](SearchOptions& o) { o.pose_infeasible = SearchOptions::PoseInfeasible::kPrune; }},
      {"guided", 0.9, SearchStatus::kExhausted, [](SearchOptions& o) { o.threshold_mode = ThresholdMode::kFixed; }},
      {"guided", 0.9, SearchStatus::kExhausted, [](SearchOptions&) {}},
      {"bfs", 0.5, SearchStatus::kGaveUp, [](SearchOptions& o) { o.prune = SearchOptions::Prune::kSequence; }, false},
      {"multibound", 0.5, SearchStatus::kGaveUp, [](SearchOptions&) {}, false},
      {"guided", 0.9, SearchStatus::kExhausted, [](SearchOptions&) {}, false},
  };
  for (const Case& c : cases) {
    FakeEvaluator evaluator({});
    evaluator.relaxation = c.relaxation;
    if (c.strategy != "classifier" && c.strategy != "guided") evaluator.bound_rule = all_infeasible;
    const double value = c.prediction;
    FakePredictor predictor([value](const std::string&) { return value; }, kind_for(c.strategy));
    SearchOptions o = options_for(c.strategy, 3);
    c.tweak(o);
    SearchResult r = run(o, pick_place(1), evaluator, &predictor);
    EXPECT_EQ(r.status, c.expected) << c.strategy << " " << search_status_name(c.expected) << " expected, got "
                                    << search_status_name(r.status) << (c.relaxation ? "" : " (no relaxation)");
    EXPECT_TRUE(r.solutions.empty()) << c.strategy;
  }
}

// ------------------------------------------------------------------------------------- trace

TEST(SearchTrace, JsonHasCountersEventsAndNamedSolutions) {
  FakeEvaluator evaluator({{kLong, 1.5}});
  FakePredictor predictor([](const std::string& t) { return prefix_score(t, kLong, 0.9, 0.2); });
  SearchResult r = run(options_for("guided", 4), pushing4(), evaluator, &predictor);
  const std::string path = dvr::testing::scratch_dir() + "/trace.json";
  write_trace_json(path, r, pushing4());
  std::ifstream in(path);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["strategy"], "guided");
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["counters"]["nlps"]["path"], 1);
  EXPECT_EQ(j["counters"]["predictor_queries"], 19);
  ASSERT_EQ(j["solutions"].size(), 1u);
  EXPECT_EQ(j["solutions"][0]["actions"][3], "(final o1)");
  EXPECT_DOUBLE_EQ(j["solutions"][0]["cost"].get<double>(), 1.5);
  int expands = 0, predicts = 0, evaluates = 0;
  for (const auto& e : j["events"]) {
    expands += e["event"] == "expand";
    predicts += e["event"] == "predict";
    evaluates += e["event"] == "evaluate";
  }
  EXPECT_EQ(expands, 4);
  EXPECT_EQ(predicts, 19);
  EXPECT_EQ(evaluates, 1);
}

TEST(AllStrategies, FindTheSingleFeasibleSequenceOfALargerTree) {
  // Two boxes, up to length 4: one feasible sequence that moves b2 out of the way first.
  const char* target = "(grasp left b2 m1) (place left b2 table) (grasp right b1 m2) (place right b1 goal)";
  for (const std::string name : {"bfs", "multibound", "guided", "classifier", "cost"}) {
    FakeEvaluator evaluator({{target, 1.0}});
    FakePredictor predictor(
        [&](const std::string& t) {
          if (name == "cost") return is_prefix(t, target) ? 0.1 : 3.0;
          return is_prefix(t, target) ? 0.8 : 0.3;
        },
        kind_for(name));
    SearchResult r = run(options_for(name, 4), pick_place(2), evaluator, &predictor);
    ASSERT_EQ(r.status, SearchStatus::kSolved) << name;
    EXPECT_EQ(solution_text(r, pick_place(2)), target) << name;
  }
}

}  // namespace
}  // namespace dvr::logic
