// What a labelled dataset says about its scenes, without a network: how many sequences were
// evaluated and how many are path-feasible, per sequence length, and what the NLPs cost per
// scene and per path. `dvr datagen stats DATA.h5` prints it; docs/benchmarks.md ("Pushing")
// uses it for the feasible fractions of exhaustively labelled scenes.
#pragma once

#include <map>
#include <ostream>
#include <vector>

#include "learning/dataset.h"

namespace dvr::learning {

struct LengthSummary {
  std::size_t sequences = 0;  // recorded sequences of this length
  std::size_t feasible = 0;   // EvaluatedSequence::feasibility() == kFeasible
  std::size_t infeasible = 0;
  // Seconds of the path NLP (the last prefix, when decided at the path level), per sequence.
  std::vector<double> path_seconds_feasible, path_seconds_infeasible;
};

struct DatasetSummary {
  std::size_t scenes = 0;
  std::size_t sequences = 0, feasible = 0, infeasible = 0, unknown = 0;
  std::size_t scenes_with_solution = 0;  // at least one path-feasible sequence
  std::map<std::size_t, LengthSummary> by_length;
  std::vector<double> scene_seconds;  // per scene: the seconds of all its recorded prefixes
  // From dvr datagen's per-scene attributes (budget_spent_<id>, shortest_<id>), for the scenes
  // that have them: how many stopped at the per-scene budget, and the shortest solution length
  // found per scene (0: none).
  std::size_t scenes_with_budget_record = 0, budget_spent = 0;
  std::map<int, std::size_t> shortest;
  // Feasible sequences / recorded sequences (0 when empty).
  double feasible_fraction() const;
};

DatasetSummary summarize_dataset(const Dataset& dataset);

// Median of `values` (0 for none); the mean of the two middle values for an even count.
double median_of(std::vector<double> values);

// A plain-text table: totals, then one line per length (sequences, feasible, fraction, share of
// all feasible sequences, median path seconds of feasible and infeasible ones), then the
// seconds per scene (median, mean, max).
void print_summary(std::ostream& out, const DatasetSummary& summary);

}  // namespace dvr::learning
