// Fakes for the interfaces logic/ owns (SkeletonEvaluator, Predictor), with known answers, for
// the search-strategy tests.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "logic/interfaces.h"

namespace dvr::logic::testing {

inline std::string sequence_text(const Task& task, const std::vector<ActionId>& actions) {
  std::string out;
  for (ActionId a : actions) out += (out.empty() ? "" : " ") + task.action_name(a);
  return out;
}

// Path-feasible exactly for the listed sequences (cost = the listed value). Pose and sequence
// bounds follow `bound_rule` (default: feasible for every prefix of a listed sequence and
// infeasible otherwise). Records every call.
class FakeEvaluator : public SkeletonEvaluator {
 public:
  using Rule = std::function<bool(const std::string& text, const std::vector<ActionId>&, BoundLevel)>;

  FakeEvaluator(std::map<std::string, double> feasible_paths) : feasible_(std::move(feasible_paths)) {}

  Evaluation evaluate(const Task& task, const std::vector<ActionId>& skeleton, BoundLevel level,
                      const core::Deadline& deadline) override {
    const std::string text = sequence_text(task, skeleton);
    calls.push_back({text, level});
    budgets.push_back(deadline.budget());
    if (sleep_seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(sleep_seconds));
    Evaluation e;
    e.time = 0.001;
    if (stop_when_expired && deadline.expired()) {
      e.stopped = true;  // like a solver cut short by the deadline: no verdict
      return e;
    }
    if (level == BoundLevel::kPath) {
      auto it = feasible_.find(text);
      e.feasible = it != feasible_.end();
      e.cost = e.feasible ? it->second : 0;
      if (!e.feasible) e.reason = "fake: not in the feasible set";
      if (!e.feasible && violated_rule) e.violated_actions = violated_rule(task, skeleton);
      return e;
    }
    e.feasible = bound_rule ? bound_rule(text, skeleton, level) : is_prefix_of_feasible(text);
    e.cost = static_cast<double>(skeleton.size());
    if (!e.feasible && refuted_rule) e.refuted_prefix = refuted_rule(task, skeleton);
    return e;
  }

  bool sequence_bound_is_relaxation() const override { return relaxation; }

  bool is_prefix_of_feasible(const std::string& text) const {
    for (const auto& kv : feasible_) {
      if (kv.first == text || kv.first.compare(0, text.size() + 1, text + " ") == 0) return true;
    }
    return false;
  }

  int count(BoundLevel level) const {
    int n = 0;
    for (const auto& c : calls) n += c.second == level ? 1 : 0;
    return n;
  }

  std::vector<std::pair<std::string, BoundLevel>> calls;
  Rule bound_rule;
  bool relaxation = true;  // sequence_bound_is_relaxation()
  // Evaluation::refuted_prefix of an infeasible pose or sequence bound (default: 0, unknown).
  std::function<int(const Task&, const std::vector<ActionId>&)> refuted_rule;
  // Evaluation::violated_actions of an infeasible path (default: none, unknown).
  std::function<std::vector<int>(const Task&, const std::vector<ActionId>&)> violated_rule;
  double sleep_seconds = 0;
  bool stop_when_expired = false;  // after the sleep: a stopped evaluation once the deadline expired
  std::vector<double> budgets;     // the deadline's budget of every call

 private:
  std::map<std::string, double> feasible_;
};

// The recurrent state is the action sequence so far, so a test can check that each step gets
// its parent's state. The value comes from `score(sequence_text)`.
class FakePredictor : public Predictor {
 public:
  using Score = std::function<double(const std::string& text)>;

  FakePredictor(Score score, PredictionKind kind = PredictionKind::kFeasibility) : score_(std::move(score)), kind_(kind) {}

  PredictionKind kind() const override { return kind_; }

  PredictorState initial(const Task&) override {
    ++initial_calls;
    return std::make_shared<const std::vector<ActionId>>();
  }

  Prediction step(const Task& task, const PredictorState& parent, ActionId action) override {
    ++steps;
    if (!parent) {
      ++missing_parent_states;
      return Prediction{0, nullptr};
    }
    auto sequence = *static_cast<const std::vector<ActionId>*>(parent.get());
    sequence.push_back(action);
    Prediction p;
    p.value = score_(sequence_text(task, sequence));
    p.state = std::make_shared<const std::vector<ActionId>>(std::move(sequence));
    return p;
  }

  int initial_calls = 0;
  int steps = 0;
  int missing_parent_states = 0;

 private:
  Score score_;
  PredictionKind kind_;
};

}  // namespace dvr::logic::testing
