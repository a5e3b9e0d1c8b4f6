// Labelled data for the learned planner (`dvr datagen`): per sampled scene, breadth-first search
// over the LGP tree with the scene's bounds. Every new node gets its sequence bound (a relaxation
// of every completion, docs/architecture.md): an infeasible one ends the subtree and is recorded
// as an infeasible prefix (target 0 for everything below it); every leaf whose sequence bound is
// feasible gets its path NLP. The search finishes the whole length at which the first feasible
// path was found (so a scene has all its shortest solutions and their infeasible siblings) and
// stops there, at max_length, or at the per-scene time budget. Exhaustive labelling (planner
// config `datagen: {exhaustive: true}`, pushing) solves the path NLP of every leaf up to
// max_length instead, with no bound pruning.
#pragma once

#include <cstdint>
#include <string>

#include "learning/dataset.h"
#include "planning/planner.h"

namespace dvr::planning {

struct LabelOptions {
  int max_length = 6;
  double time_budget = 600;  // CPU seconds per scene (0: none); the scene is recorded as far as it got
  bool exhaustive = false;   // see the header comment
};

struct LabelStats {
  long sequences = 0, feasible = 0, pruned = 0;
  int shortest = 0;  // 0: none found
  bool budget_spent = false;
  double seconds = 0;
};

// Labels one scene. `parameters` are stored with it; `id` is its scene id.
learning::SceneRecord label_scene(const PlanningScene& scene, const PlannerConfig& config, const LabelOptions& options,
                                  std::uint64_t id, std::vector<float> parameters, LabelStats* stats = nullptr);

}  // namespace dvr::planning
