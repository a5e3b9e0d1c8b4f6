// Prefix targets (eq. 6 and the cost / classifier variants) on hand-built sequence sets, the batch
// composition, the split by scene and the metrics. Expected values are derived by hand in the
// comments. None of this needs libtorch.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "learning/training.h"
#include "tests/testing/test_paths.h"

namespace dvr::learning {
namespace {

EvaluatedSequence seq(std::vector<logic::ActionId> actions, std::vector<Verdict> verdicts, double cost = 0) {
  EvaluatedSequence q;
  q.actions = std::move(actions);
  q.verdicts = std::move(verdicts);
  for (std::size_t k = 0; k < q.actions.size(); ++k) {
    // Earlier prefixes decided by the sequence bound, the last one by the path NLP.
    q.levels.push_back(q.verdicts[k] == Verdict::kUnknown ? kNoLevel : k + 1 == q.actions.size() ? 2 : 1);
    q.seconds.push_back(0.01f);
  }
  q.path_cost = cost;
  return q;
}

constexpr Verdict F = Verdict::kFeasible;
constexpr Verdict I = Verdict::kInfeasible;
constexpr Verdict U = Verdict::kUnknown;

// s0 [1 2 3] feasible (cost 5); s1 [1 2 4] path-infeasible; s2 [1 5] pose-infeasible at k = 2;
// s3 [6 7] infeasible; s4 [6 8] unknown (never solved); s5 [1 2 11] feasible (cost 3).
SceneRecord hand_scene() {
  SceneRecord s;
  s.id = 7;
  s.sequences = {seq({1, 2, 3}, {F, F, F}, 5.0), seq({1, 2, 4}, {F, F, I}), seq({1, 5}, {F, I}),
                 seq({6, 7}, {F, I}),          seq({6, 8}, {F, U}),          seq({1, 2, 11}, {F, F, F}, 3.0)};
  return s;
}

void expect_targets(const std::vector<float>& got, const std::vector<float>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < want.size(); ++k) {
    if (std::isnan(want[k])) {
      EXPECT_TRUE(std::isnan(got[k])) << what << " prefix " << k + 1 << ": " << got[k];
    } else {
      EXPECT_FLOAT_EQ(got[k], want[k]) << what << " prefix " << k + 1;
    }
  }
}

TEST(LearningTargets, SequenceFeasibilityIsPathFeasibleOrAnyInfeasiblePrefix) {
  const SceneRecord s = hand_scene();
  EXPECT_EQ(s.sequences[0].feasibility(), Verdict::kFeasible);
  EXPECT_EQ(s.sequences[1].feasibility(), Verdict::kInfeasible);
  EXPECT_EQ(s.sequences[2].feasibility(), Verdict::kInfeasible);
  EXPECT_EQ(s.sequences[4].feasibility(), Verdict::kUnknown);
  // Feasible at the last prefix but only by a sequence bound: not yet a verdict on the plan.
  EvaluatedSequence q = seq({1, 2}, {F, F});
  q.levels.back() = 1;
  EXPECT_EQ(q.feasibility(), Verdict::kUnknown);
}

TEST(LearningTargets, FeasibilityIsTheMaximumOverSequencesSharingThePrefix) {
  const auto y = feasibility_targets(hand_scene());
  ASSERT_EQ(y.size(), 6u);
  // [1], [1 2] are shared with the feasible s0 and s5: 1. [1 2 4] only s1: 0.
  expect_targets(y[0], {1, 1, 1}, "s0");
  expect_targets(y[1], {1, 1, 0}, "s1");
  // [1 5] is pose-infeasible and nothing feasible shares it: 0, although [1] is 1.
  expect_targets(y[2], {1, 0}, "s2");
  // [6]: s3 is infeasible, s4 unknown and left out of the maximum: 0.
  expect_targets(y[3], {0, 0}, "s3");
  // An unknown sequence has no targets of its own.
  expect_targets(y[4], {NAN, NAN}, "s4");
  expect_targets(y[5], {1, 1, 1}, "s5");
}

TEST(LearningTargets, AFeasibleSequenceMakesEverySharedPrefixOne) {
  SceneRecord s = hand_scene();
  s.sequences.push_back(seq({6, 8, 10}, {F, F, F}, 2.0));  // now [6] and [6 8] have a feasible completion
  const auto y = feasibility_targets(s);
  expect_targets(y[3], {1, 0}, "s3 [6 7]");
  expect_targets(y[4], {NAN, NAN}, "s4 stays unknown");
  expect_targets(y[6], {1, 1, 1}, "s6");
}

TEST(LearningTargets, CostIsTheCheapestFeasibleCompletionOrTheDeadConstant) {
  const auto y = cost_targets(hand_scene(), 100.0);
  // [1] and [1 2]: min(5, 3) = 3; [1 2 3]: 5; [1 2 11]: 3; everything without a feasible
  // completion: 100.
  expect_targets(y[0], {3, 3, 5}, "s0");
  expect_targets(y[1], {3, 3, 100}, "s1");
  expect_targets(y[2], {3, 100}, "s2");
  expect_targets(y[3], {100, 100}, "s3");
  expect_targets(y[4], {NAN, NAN}, "s4");
  expect_targets(y[5], {3, 3, 3}, "s5");
}

TEST(LearningTargets, ClassifierTargetsAreThePrefixesOwnVerdicts) {
  SceneRecord s = hand_scene();
  s.sequences.push_back(seq({9, 10}, {I, U}));
  const auto y = classifier_targets(s);
  expect_targets(y[1], {1, 1, 0}, "s1");
  expect_targets(y[2], {1, 0}, "s2");
  expect_targets(y[4], {1, NAN}, "s4: the unknown prefix has no target");
  expect_targets(y[6], {0, 0}, "after an infeasible prefix everything is infeasible");
}

TEST(LearningSamples, WeightsAreTwoForFeasibleTermsOneOtherwiseZeroWhenUnknown) {
  Dataset d;
  d.scenes = {hand_scene()};
  TrainingConfig config;
  const auto samples = make_samples(d, {0}, Variant::kFeasibility, config);
  ASSERT_EQ(samples.size(), 5u) << "the unknown s4 has no target and is left out";
  EXPECT_EQ(samples[1].sequence, 1u);
  EXPECT_EQ(samples[1].targets, (std::vector<float>{1, 1, 0}));
  EXPECT_EQ(samples[1].weights, (std::vector<float>{2, 2, 1}));
  EXPECT_FALSE(samples[1].feasible);
  EXPECT_TRUE(samples[0].feasible);
  EXPECT_TRUE(samples[4].feasible);  // s5
  const auto classifier = make_samples(d, {0}, Variant::kClassifier, config);
  ASSERT_EQ(classifier.size(), 6u);
  EXPECT_EQ(classifier[4].weights, (std::vector<float>{2, 0}));
  const auto cost = make_samples(d, {0}, Variant::kCost, config);
  EXPECT_EQ(cost[1].weights, (std::vector<float>{2, 2, 1}));
}

TEST(LearningSamples, AFeasibleCostAtTheDeadPrefixCapIsBadInputNamingItsKey) {
  Dataset d;
  d.scenes = {hand_scene()};  // feasible costs 5 and 3
  LearningConfig config;
  config.model.variant = Variant::kCost;
  config.training.dead_prefix_cost = 5.5;
  EXPECT_NO_THROW(check_dead_prefix_cost(d, config, "cost.yaml", "data.h5"));
  d.scenes[0].sequences[1].path_cost = 1e9;  // an infeasible sequence's cost is not a target
  EXPECT_NO_THROW(check_dead_prefix_cost(d, config, "cost.yaml", "data.h5"));
  config.training.dead_prefix_cost = 5.0;  // the cheapest completion of [1 2 3] would equal the cap
  try {
    check_dead_prefix_cost(d, config, "cost.yaml", "data.h5");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cost.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("training.dead_prefix_cost"), std::string::npos) << m;
    EXPECT_NE(m.find("the highest in data.h5 is 5"), std::string::npos) << m;
  }
  config.model.variant = Variant::kFeasibility;  // probabilities: the cap plays no part
  EXPECT_NO_THROW(check_dead_prefix_cost(d, config, "cost.yaml", "data.h5"));
}

TEST(LearningBatches, EachBatchIs32WithoutReplacementPlus16FeasibleWithReplacement) {
  const std::vector<std::size_t> feasible = {3, 7, 11};
  core::Rng rng(5);
  const auto batches = epoch_batches(96, feasible, 32, 16, rng);
  ASSERT_EQ(batches.size(), 3u);
  std::multiset<std::size_t> first_parts;
  for (const Batch& b : batches) {
    ASSERT_EQ(b.samples.size(), 48u);
    EXPECT_EQ(b.from_all, 32u);
    for (std::size_t i = 0; i < 32; ++i) first_parts.insert(b.samples[i]);
    for (std::size_t i = 32; i < 48; ++i) {
      EXPECT_TRUE(b.samples[i] == 3 || b.samples[i] == 7 || b.samples[i] == 11) << b.samples[i];
    }
  }
  // Without replacement: the epoch's first parts are a permutation of all 96 samples.
  ASSERT_EQ(first_parts.size(), 96u);
  for (std::size_t i = 0; i < 96; ++i) EXPECT_EQ(first_parts.count(i), 1u) << i;
}

TEST(LearningBatches, TheLastBatchTakesTheRemainderAndAnEmptyFeasibleSetAddsNothing) {
  core::Rng rng(1);
  const auto batches = epoch_batches(70, {0}, 32, 16, rng);
  ASSERT_EQ(batches.size(), 3u);
  EXPECT_EQ(batches[2].from_all, 6u);
  EXPECT_EQ(batches[2].samples.size(), 22u);
  core::Rng rng2(1);
  const auto none = epoch_batches(40, {}, 32, 16, rng2);
  EXPECT_EQ(none[0].samples.size(), 32u);
  EXPECT_EQ(none[1].samples.size(), 8u);
}

TEST(LearningBatches, TheFeasibleShareIsDrawnWithReplacement) {
  core::Rng rng(2);
  const auto batches = epoch_batches(32, {4, 9}, 32, 16, rng);
  std::multiset<std::size_t> drawn(batches[0].samples.begin() + 32, batches[0].samples.end());
  EXPECT_EQ(drawn.size(), 16u);
  EXPECT_GT(drawn.count(4), 1u);  // 16 draws from two samples repeat both (with this seed)
  EXPECT_GT(drawn.count(9), 1u);
}

TEST(LearningBatches, TheShippedConfigsUse32Plus16And32Plus8) {
  const auto pp = load_learning_config(dvr::testing::source_dir() + "/learning/configs/pick_place.yaml");
  EXPECT_EQ(pp.training.batch_all, 32);
  EXPECT_EQ(pp.training.batch_feasible, 16);
  EXPECT_DOUBLE_EQ(pp.training.feasible_weight, 2.0);
  EXPECT_DOUBLE_EQ(pp.training.learning_rate, 5e-4);
  const auto push = load_learning_config(dvr::testing::source_dir() + "/learning/configs/pushing.yaml");
  EXPECT_EQ(push.training.batch_all, 32);
  EXPECT_EQ(push.training.batch_feasible, 8);
}

TEST(LearningSplit, SplitsByScenesStablyUnderAddedScenes) {
  Dataset d;
  for (std::uint64_t id = 0; id < 200; ++id) {
    SceneRecord s;
    s.id = id;
    d.scenes.push_back(s);
  }
  const auto [train, validation] = split_scenes(d, 0.2, 3);
  EXPECT_EQ(train.size() + validation.size(), 200u);
  EXPECT_GT(validation.size(), 20u);  // about 40
  EXPECT_LT(validation.size(), 60u);
  std::set<std::uint64_t> validation_ids;
  for (std::size_t i : validation) validation_ids.insert(d.scenes[i].id);
  // Half the scenes, in reverse order: every scene keeps its side.
  Dataset half;
  for (std::uint64_t id = 100; id-- > 0;) half.scenes.push_back(d.scenes[id]);
  const auto [train2, validation2] = split_scenes(half, 0.2, 3);
  for (std::size_t i : validation2) EXPECT_TRUE(validation_ids.count(half.scenes[i].id)) << half.scenes[i].id;
  for (std::size_t i : train2) EXPECT_FALSE(validation_ids.count(half.scenes[i].id)) << half.scenes[i].id;
  // Two scenes still give one on each side.
  Dataset two;
  two.scenes = {d.scenes[0], d.scenes[1]};
  const auto [t, v] = split_scenes(two, 0.2, 3);
  EXPECT_EQ(t.size(), 1u);
  EXPECT_EQ(v.size(), 1u);
}

TEST(LearningMetrics, AucAccuracyPrecisionRecallOnAHandExample) {
  // Positives 0.35 and 0.8, negatives 0.1 and 0.4: of the 4 pairs, 3 are ordered right.
  const std::vector<double> scores = {0.1, 0.4, 0.35, 0.8};
  const std::vector<int> labels = {0, 0, 1, 1};
  EXPECT_DOUBLE_EQ(roc_auc(scores, labels), 0.75);
  const BinaryMetrics m = binary_metrics(scores, labels, 0.38);
  // Predicted feasible: 0.4 (wrong) and 0.8 (right).
  EXPECT_DOUBLE_EQ(m.accuracy, 0.5);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.recall, 0.5);
  EXPECT_DOUBLE_EQ(roc_auc({0.5, 0.5}, {1, 0}), 0.5);  // a tie counts half
  EXPECT_TRUE(std::isnan(roc_auc({0.1, 0.2}, {1, 1})));
}

}  // namespace
}  // namespace dvr::learning
