#include "planning/datagen.h"

#include <deque>

#include "core/interrupt.h"
#include "core/stopwatch.h"
#include "logic/tree.h"

namespace dvr::planning {

using learning::Verdict;

namespace {

// The record of a prefix all of whose shorter prefixes passed their sequence bound, or (with
// `prefixes_unknown`, exhaustive labelling) were not evaluated.
learning::EvaluatedSequence record(const std::vector<logic::ActionId>& actions, Verdict last, core::BoundLevel level,
                                   float seconds, double cost, bool prefixes_unknown = false) {
  learning::EvaluatedSequence s;
  s.actions = actions;
  const std::size_t n = actions.size();
  s.verdicts.assign(n, prefixes_unknown ? Verdict::kUnknown : Verdict::kFeasible);
  s.levels.assign(n, prefixes_unknown ? learning::kNoLevel : static_cast<std::int8_t>(core::BoundLevel::kSequence));
  s.seconds.assign(n, 0.0f);
  s.verdicts.back() = last;
  s.levels.back() = static_cast<std::int8_t>(level);
  s.seconds.back() = seconds;
  s.path_cost = cost;
  return s;
}

}  // namespace

learning::SceneRecord label_scene(const PlanningScene& scene, const PlannerConfig& config, const LabelOptions& options,
                                  std::uint64_t id, std::vector<float> parameters, LabelStats* stats) {
  core::Stopwatch watch;
  // CPU seconds of this (single-threaded) labelling, so that a loaded machine labels as far as
  // an idle one (a wall-clock budget cut 80 % of the scenes short when 4-5 processes shared 2
  // cores).
  const core::Deadline deadline(options.time_budget > 0 ? options.time_budget : 0.0, core::TimeBase::kThreadCpu);
  learning::SceneRecord out;
  out.id = id;
  out.parameters = std::move(parameters);
  LabelStats st;
  const logic::Task task = scene.domain->make_task(scene);
  SceneEvaluator evaluator(scene, task, config.bounds, config.evaluator);
  logic::Tree tree(task, options.max_length);
  std::deque<logic::NodeId> frontier;
  if (tree.has_leaves()) frontier.push_back(tree.root());
  int found_at = 0;
  std::vector<logic::ActionId> seq;
  while (!frontier.empty()) {
    const logic::NodeId id_node = frontier.front();
    frontier.pop_front();
    if (!options.exhaustive && found_at > 0 && tree.node(id_node).depth + 1 > found_at) break;  // shortest complete
    if (!tree.can_expand(id_node)) continue;
    const auto children = tree.expand(id_node);
    for (logic::NodeId c = children.first; c < children.second; ++c) {
      if (deadline.expired() || core::interrupt_requested()) {
        st.budget_spent = true;
        frontier.clear();
        break;
      }
      tree.sequence(c, seq);
      if (options.exhaustive) {
        if (!tree.node(c).is_leaf()) {
          frontier.push_back(c);
          continue;
        }
      }
      logic::Evaluation bound;
      bound.feasible = true;  // exhaustive: no bound decides
      if (!options.exhaustive) bound = evaluator.evaluate(task, seq, core::BoundLevel::kSequence, deadline);
      if (bound.stopped) {  // cut short by the budget or an interrupt: no label
        st.budget_spent = true;
        frontier.clear();
        break;
      }
      if (!bound.feasible) {
        out.sequences.push_back(record(seq, Verdict::kInfeasible, core::BoundLevel::kSequence,
                                       static_cast<float>(bound.time), 0.0));
        ++st.pruned;
        continue;
      }
      if (!tree.node(c).is_leaf()) {
        frontier.push_back(c);
        continue;
      }
      const logic::Evaluation path = evaluator.evaluate(task, seq, core::BoundLevel::kPath, deadline);
      if (path.stopped) {
        st.budget_spent = true;
        frontier.clear();
        break;
      }
      out.sequences.push_back(record(seq, path.feasible ? Verdict::kFeasible : Verdict::kInfeasible,
                                     core::BoundLevel::kPath, static_cast<float>(path.time), path.cost,
                                     options.exhaustive));
      if (path.feasible) {
        ++st.feasible;
        if (found_at == 0) found_at = static_cast<int>(seq.size());
      }
    }
  }
  st.sequences = static_cast<long>(out.sequences.size());
  st.shortest = found_at;
  st.seconds = watch.seconds();
  if (stats) *stats = st;
  return out;
}

}  // namespace dvr::planning
