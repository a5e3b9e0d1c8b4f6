// The two interfaces through which logic/ reaches the geometric and learned sides. logic/ owns
// them; domains/ implements SkeletonEvaluator (one NLP per call), learning/ implements Predictor.
// Both are called from one thread at a time by a search.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/bound_level.h"
#include "core/stopwatch.h"
#include "logic/task.h"

namespace dvr::logic {

// The three LGP bound levels (core/bound_level.h, shared with motion/).
using core::BoundLevel;
using core::bound_level_name;
using core::kNumBoundLevels;

struct Evaluation {
  bool feasible = false;
  double cost = 0;     // objective value of the solved NLP (meaningful when feasible)
  double time = 0;     // seconds spent solving
  std::string reason;  // why it is infeasible (e.g. violated constraints); may be empty
  // The deadline passed (or an interrupt came) before a verdict: `feasible` is false but says
  // nothing, and the search stops without recording a bound.
  bool stopped = false;
  // Infeasible, and the evaluator found the rows that refute it within the first refuted_prefix
  // actions (1 .. skeleton size): the bound of that prefix is infeasible too (e.g. a constant row
  // of an impossible grasp). 0: unknown. A hint for which prefix to bound next, not a verdict.
  int refuted_prefix = 0;
  // Infeasible path: the actions (1-based, ascending) whose rows the solver left violated, where
  // the infeasibility shows (e.g. the placement that finds its goal taken). Empty: unknown. A hint
  // for ordering the search (SearchOptions::failure_penalty), never a verdict on other sequences.
  std::vector<int> violated_actions;
};

// Solves the NLP of an action sequence (a skeleton) at one bound level.
class SkeletonEvaluator {
 public:
  virtual ~SkeletonEvaluator() = default;
  // `skeleton` is non-empty, a prefix of a goal-reaching sequence for pose / sequence bounds and
  // a whole goal-reaching sequence for the path bound (the multibound search also bounds
  // prefixes). `deadline` is the search's time budget: a solve should end when it expires
  // (Evaluation::stopped) rather than overrun it; an evaluator that cannot stop a solve may
  // ignore it. Throws only on programming errors; an infeasible NLP is a result, not an error.
  virtual Evaluation evaluate(const Task& task, const std::vector<ActionId>& skeleton, BoundLevel level,
                              const core::Deadline& deadline) = 0;
  // True when an infeasible sequence bound of a prefix proves every completion infeasible (it is a
  // relaxation of their paths), so that a search may cut the subtree as a proof. False (e.g. a
  // domain whose key-level bounds only start its paths): such a cut proves nothing; bfs and
  // multibound then report an exhausted search as given up, and guided refutes no prefixes.
  virtual bool sequence_bound_is_relaxation() const { return true; }
};

// The opaque recurrent state of a predictor (e.g. libtorch tensors in learning/). logic/ only
// stores it per node and hands it back; the pointee is never touched here.
using PredictorState = std::shared_ptr<const void>;

struct Prediction {
  double value = 0;      // a feasibility probability in [0, 1], or a predicted cost (>= 0)
  PredictorState state;  // the child's state, passed back when the child is expanded
};

// What a predictor's value means, so that a search refuses a model trained for another use:
// kFeasibility, the probability that the sequence is feasible and reaches this scene's goal (the
// goal image is an input); kClassifier, the goal-independent probability that the sequence is
// feasible (the baseline's classifier); kCost, a predicted path cost.
enum class PredictionKind { kFeasibility, kClassifier, kCost };
const char* prediction_kind_name(PredictionKind kind);  // "feasibility", "classifier", "cost"

// A sequence predictor bound at construction to one scene and goal (or goal-independent, for the
// classifier baseline). initial() encodes the scene; step() runs one recurrent step.
class Predictor {
 public:
  virtual ~Predictor() = default;
  virtual PredictionKind kind() const { return PredictionKind::kFeasibility; }
  virtual PredictorState initial(const Task& task) = 0;
  // The prediction for the sequence "parent's sequence + action".
  virtual Prediction step(const Task& task, const PredictorState& parent, ActionId action) = 0;
  // The predictions for all children of one node ("parent's sequence + actions[i]"), in order.
  // Expanding a node queries all its children at once; a network answers them in one batched
  // step. The default loops over step().
  virtual std::vector<Prediction> step_batch(const Task& task, const PredictorState& parent,
                                             const std::vector<ActionId>& actions) {
    std::vector<Prediction> out;
    out.reserve(actions.size());
    for (ActionId a : actions) out.push_back(step(task, parent, a));
    return out;
  }
};

}  // namespace dvr::logic
