// dvr datagen stats' numbers (learning/dataset_summary.h) on a hand-built dataset whose counts,
// fractions, medians and per-scene seconds are derived by hand below.
#include "learning/dataset_summary.h"

#include <gtest/gtest.h>

#include <sstream>

namespace dvr::learning {
namespace {

constexpr std::int8_t kPath = 2, kSequence = 1;

// A sequence of `length` actions whose last prefix has `verdict` at `level` after `seconds`;
// the shorter prefixes unknown, 0.5 s each.
EvaluatedSequence sequence(std::size_t length, Verdict verdict, std::int8_t level, float seconds) {
  EvaluatedSequence s;
  for (std::size_t k = 0; k < length; ++k) {
    s.actions.push_back(static_cast<logic::ActionId>(k));
    const bool last = k + 1 == length;
    s.verdicts.push_back(last ? verdict : Verdict::kUnknown);
    s.levels.push_back(last ? level : kNoLevel);
    s.seconds.push_back(last ? seconds : 0.5f);
  }
  return s;
}

// Scene 1: length 3 feasible (2 s), length 4 infeasible at the path (4 s), length 4 feasible
// (6 s). Scene 2: length 3 infeasible at the sequence bound (1 s), length 4 with the path
// unknown (the budget ran out: verdict unknown, no level, 0 s). Scene 3: no sequences.
Dataset hand_built() {
  Dataset d;
  d.domain = "pushing";
  SceneRecord a, b, c;
  a.id = 1;
  a.sequences = {sequence(3, Verdict::kFeasible, kPath, 2.0f), sequence(4, Verdict::kInfeasible, kPath, 4.0f),
                 sequence(4, Verdict::kFeasible, kPath, 6.0f)};
  b.id = 2;
  b.sequences = {sequence(3, Verdict::kInfeasible, kSequence, 1.0f), sequence(4, Verdict::kUnknown, kNoLevel, 0.0f)};
  c.id = 3;
  d.scenes = {a, b, c};
  // dvr datagen's per-scene attributes: scene 2 stopped at its budget; shortest solutions 3
  // (scene 1) and none (scene 2); scene 3 has no record.
  d.attributes = {{"budget_spent_1", "0"}, {"shortest_1", "3"}, {"budget_spent_2", "1"}, {"shortest_2", "0"},
                  {"seed", "7"}};
  return d;
}

TEST(LearningDatasetSummary, CountsFractionsAndSecondsMatchTheHandDerivedValues) {
  const DatasetSummary s = summarize_dataset(hand_built());
  EXPECT_EQ(s.scenes, 3u);
  EXPECT_EQ(s.scenes_with_solution, 1u);
  EXPECT_EQ(s.sequences, 5u);
  EXPECT_EQ(s.feasible, 2u);
  EXPECT_EQ(s.infeasible, 2u);
  EXPECT_EQ(s.unknown, 1u);
  EXPECT_DOUBLE_EQ(s.feasible_fraction(), 0.4);
  ASSERT_EQ(s.by_length.size(), 2u);
  const LengthSummary& l3 = s.by_length.at(3);
  EXPECT_EQ(l3.sequences, 2u);
  EXPECT_EQ(l3.feasible, 1u);
  EXPECT_EQ(l3.infeasible, 1u);
  EXPECT_EQ(l3.path_seconds_feasible, std::vector<double>({2.0}));
  EXPECT_TRUE(l3.path_seconds_infeasible.empty());  // decided by the sequence bound, no path NLP
  const LengthSummary& l4 = s.by_length.at(4);
  EXPECT_EQ(l4.sequences, 3u);
  EXPECT_EQ(l4.feasible, 1u);
  EXPECT_EQ(l4.infeasible, 1u);
  EXPECT_EQ(l4.path_seconds_feasible, std::vector<double>({6.0}));
  EXPECT_EQ(l4.path_seconds_infeasible, std::vector<double>({4.0}));
  // Every prefix's seconds: scene 1 (0.5 + 0.5 + 2) + (0.5 * 3 + 4) + (0.5 * 3 + 6) = 16;
  // scene 2 (0.5 * 2 + 1) + (0.5 * 3 + 0) = 3.5; scene 3 none.
  EXPECT_EQ(s.scene_seconds, std::vector<double>({16.0, 3.5, 0.0}));
  EXPECT_EQ(s.scenes_with_budget_record, 2u);
  EXPECT_EQ(s.budget_spent, 1u);
  EXPECT_EQ(s.shortest, (std::map<int, std::size_t>{{0, 1}, {3, 1}}));
}

TEST(LearningDatasetSummary, MedianOfOddEvenAndEmpty) {
  EXPECT_DOUBLE_EQ(median_of({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median_of({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(median_of({}), 0.0);
}

TEST(LearningDatasetSummary, PrintedTableHasTheTotalsAndOneLinePerLength) {
  std::ostringstream out;
  print_summary(out, summarize_dataset(hand_built()));
  const std::string text = out.str();
  EXPECT_NE(text.find("scenes 3 (1 with a path-feasible sequence)"), std::string::npos) << text;
  EXPECT_NE(text.find("sequences 5: 2 path-feasible (40.0 %), 2 infeasible, 1 unknown"), std::string::npos) << text;
  // Length 3: 1 of 2 feasible (50 %), half of all feasible; median path seconds 2 and none.
  EXPECT_NE(text.find("     3          2         1    50.0 %             50.0 %                   2.000       0.000"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("budget spent in 1 of 2 scenes; shortest solution found: none 1 length 3 1"), std::string::npos)
      << text;
  EXPECT_NE(text.find("NLP seconds per scene: median 3.5, mean 6.5, max 16.0"), std::string::npos) << text;
}

}  // namespace
}  // namespace dvr::learning
