#include "learning/dataset_summary.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <numeric>
#include <string>

namespace dvr::learning {

double DatasetSummary::feasible_fraction() const {
  return sequences ? static_cast<double>(feasible) / static_cast<double>(sequences) : 0.0;
}

double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

DatasetSummary summarize_dataset(const Dataset& dataset) {
  DatasetSummary s;
  s.scenes = dataset.scenes.size();
  for (const SceneRecord& scene : dataset.scenes) {
    double seconds = 0.0;
    bool solved = false;
    for (const EvaluatedSequence& q : scene.sequences) {
      for (float t : q.seconds) seconds += t;
      LengthSummary& l = s.by_length[q.length()];
      ++s.sequences;
      ++l.sequences;
      const Verdict f = q.feasibility();
      const bool path = !q.levels.empty() && q.levels.back() == static_cast<std::int8_t>(logic::BoundLevel::kPath);
      const double path_seconds = path && !q.seconds.empty() ? q.seconds.back() : 0.0;
      if (f == Verdict::kFeasible) {
        ++s.feasible;
        ++l.feasible;
        solved = true;
        l.path_seconds_feasible.push_back(path_seconds);
      } else if (f == Verdict::kInfeasible) {
        ++s.infeasible;
        ++l.infeasible;
        if (path) l.path_seconds_infeasible.push_back(path_seconds);
      } else {
        ++s.unknown;
      }
    }
    s.scene_seconds.push_back(seconds);
    if (solved) ++s.scenes_with_solution;
    const std::string id = std::to_string(scene.id);
    const auto budget = dataset.attributes.find("budget_spent_" + id);
    if (budget != dataset.attributes.end()) {
      ++s.scenes_with_budget_record;
      s.budget_spent += budget->second == "1";
    }
    const auto shortest = dataset.attributes.find("shortest_" + id);
    if (shortest != dataset.attributes.end()) {
      try {
        ++s.shortest[std::stoi(shortest->second)];
      } catch (const std::exception&) {
        // a foreign attribute value: not counted
      }
    }
  }
  return s;
}

namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

void print_summary(std::ostream& out, const DatasetSummary& s) {
  out << "scenes " << s.scenes << " (" << s.scenes_with_solution << " with a path-feasible sequence)\n";
  out << "sequences " << s.sequences << ": " << s.feasible << " path-feasible"
      << format(" (%.1f %%)", 100.0 * s.feasible_fraction()) << ", " << s.infeasible << " infeasible, " << s.unknown
      << " unknown\n";
  out << "length  sequences  feasible  fraction  share of feasible  median path s: feasible  infeasible\n";
  for (const auto& [length, l] : s.by_length) {
    const double fraction = l.sequences ? 100.0 * static_cast<double>(l.feasible) / static_cast<double>(l.sequences) : 0.0;
    const double share = s.feasible ? 100.0 * static_cast<double>(l.feasible) / static_cast<double>(s.feasible) : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "%6zu  %9zu  %8zu  %6.1f %%  %15.1f %%  %22.3f  %10.3f\n", length, l.sequences,
                  l.feasible, fraction, share, median_of(l.path_seconds_feasible), median_of(l.path_seconds_infeasible));
    out << line;
  }
  if (s.scenes_with_budget_record > 0) {
    out << "budget spent in " << s.budget_spent << " of " << s.scenes_with_budget_record << " scenes; shortest solution found:";
    for (const auto& [length, count] : s.shortest) {
      out << ' ' << (length == 0 ? std::string("none") : "length " + std::to_string(length)) << ' ' << count;
    }
    out << '\n';
  }
  if (!s.scene_seconds.empty()) {
    const double total = std::accumulate(s.scene_seconds.begin(), s.scene_seconds.end(), 0.0);
    out << format("NLP seconds per scene: median %.1f, mean %.1f, max %.1f\n", median_of(s.scene_seconds),
                  total / static_cast<double>(s.scene_seconds.size()),
                  *std::max_element(s.scene_seconds.begin(), s.scene_seconds.end()));
  }
}

}  // namespace dvr::learning
