// A geometric domain: what joins a PDDL domain (logic/) to motion skills (motion/) so that a
// planning scene can be planned. A domain reads its own keys of a scene file (the goal, a tool),
// grounds the scene's PDDL task, and turns a grounded action sequence into the objectives and
// kinematic switches of a path problem. Each domain folder registers one instance under its
// name with DVR_REGISTER_DOMAIN (domains/<name>/domain.cc); scene files pick it by `domain:`.
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/registry.h"
#include "learning/scene_images.h"
#include "logic/task.h"
#include "motion/bounds.h"
#include "motion/motion_world.h"

namespace dvr::planning {

struct PlanningScene;

// What to sample (dvr scenes sample, dvr eval, dvr datagen); each domain documents its ranges.
struct SampleOptions {
  int objects = 2;
  std::vector<std::string> shapes;  // empty: the domain's default shapes
  double occupied_fraction = -1;    // < 0: the domain's default (pick_place: 0.5)
  double handover_fraction = -1;    // < 0: the domain's default (pick_place: 0)
};

// One sampled scene: the planning scene file's text and "key=value" tags that summaries count
// (e.g. "goal=occupied").
struct SampledScene {
  std::string yaml;
  std::vector<std::string> tags;
};

// A tag's key and value: "goal=occupied" -> {"goal", "occupied"}; a tag without '=' is a key with
// an empty value.
std::pair<std::string, std::string> split_tag(const std::string& tag);

// The command-line flag of a SampleOptions key in a sampler's InputError (objects -> --objects,
// shapes -> --shapes, occupied_fraction -> --occupied, handover_fraction -> --handover); other
// keys are returned as they are.
std::string sample_option_flag(const std::string& key);

// The name of sampled scene `index` of `seed`: "s<seed>_<index, 6 digits>".
std::string sampled_scene_name(std::uint64_t seed, std::uint64_t index);

class Domain {
 public:
  virtual ~Domain() = default;
  virtual std::string name() const = 0;
  // Top-level scene-file keys this domain reads besides the common ones (name, domain, world,
  // regions, collisions), e.g. {"goal"}.
  virtual std::set<std::string> scene_keys() const = 0;
  // Reads and validates the domain's keys of `root` into `scene` (its `data`), checking names
  // against the loaded world and regions. Throws core::InputError naming file, line and key.
  virtual void load_scene(const core::ConfigNode& root, PlanningScene& scene) const = 0;
  // The grounded PDDL task of the scene (objects, initial state, goal).
  virtual logic::Task make_task(const PlanningScene& scene) const = 0;
  // The path spec of the first `num_actions` actions of `sequence` (action i ends at phase time
  // i + 1): the scene's start plus each action's skills.
  virtual motion::PathSpec spec(const PlanningScene& scene, const logic::Task& task,
                                const std::vector<logic::ActionId>& sequence, int num_actions) const = 0;
  // A relaxation of one action at the key bound levels (pose and sequence): a shorter sequence R
  // such that, at either level, an infeasible bound of R proves the bound of the first k + 1
  // actions of `sequence` infeasible at that level. R must depend on `sequence`[0..k] only, and
  // must differ from that prefix. Typical: an action that is the first to touch its objects,
  // which meets the same rows on the same free variables as when it is the only action (e.g.
  // pick_place's first grasp of an object from its start pose). The evaluator solves R once per
  // scene (cached like any prefix) and lets its verdict refute every sequence that maps to it
  // (SceneEvaluator, EvaluatorOptions::relax_actions). Empty: none (the default).
  virtual std::vector<logic::ActionId> action_relaxation(const PlanningScene& scene, const logic::Task& task,
                                                         const std::vector<logic::ActionId>& sequence, int k) const;
  // An independent check of a path-feasible solution of the whole `sequence`, from the solved
  // trajectory rather than the NLP's rows (e.g. the target lies in the goal region, upright).
  // Returns "" when the goal holds, otherwise what is wrong.
  virtual std::string check_solution(const PlanningScene& scene, const logic::Task& task,
                                     const std::vector<logic::ActionId>& sequence,
                                     const motion::BoundResult& path) const = 0;
  // Sampled scene `index` of `seed` (a planning scene file named `name`), independent of every
  // other index, byte-identical for the same arguments. Throws core::InputError for options out
  // of range (its key: objects, shapes, occupied_fraction or handover_fraction) and core::Error when the domain has
  // no sampler.
  virtual SampledScene sample_scene(const SampleOptions& options, std::uint64_t seed, std::uint64_t index,
                                   const std::string& name) const;
  // The parameter vector of sampled scene `index` of `seed` (what data sets store; its layout is
  // the domain's) and the scene file text rebuilt from such a vector: sample_scene(...).yaml ==
  // scene_from_parameters(sample_parameters(...), name). Default: throws core::Error.
  virtual std::vector<double> sample_parameters(const SampleOptions& options, std::uint64_t seed,
                                                std::uint64_t index) const;
  virtual std::string scene_from_parameters(const std::vector<double>& parameters, const std::string& name) const;
  // The learned planner's inputs, rendered top-down from the initial scene: per grounded action
  // of `task` an action-object image and its operator key, and the goal image
  // (learning/scene_images.h). Default: throws core::Error.
  virtual learning::SceneImages scene_images(const PlanningScene& scene, const logic::Task& task,
                                             const learning::ImageSettings& settings) const;
  // The goal as posed shapes in world coordinates (at the world's home configuration), for the 3-D
  // viewer (viewer/page.h): e.g. a goal region as a thin box on its surface, or the target at its
  // goal pose. Default: none.
  virtual std::vector<geometry::RasterItem> goal_shapes(const PlanningScene& scene) const;
  // The planner configuration shipped with the domain (YAML text; domains/<name>/planner.yaml).
  virtual const std::string& default_planner_config() const = 0;
  virtual std::string default_planner_config_source() const = 0;  // "domains/<name>/planner.yaml"
};

using DomainRegistry = core::Registry<Domain>;
DomainRegistry& domain_registry();
// The registered domain `name` (one shared instance per name); unknown names throw InputError
// at `where` listing the known ones.
std::shared_ptr<const Domain> find_domain(const std::string& name, const core::InputLocation& where = {});

struct DomainRegistration {
  DomainRegistration(const std::string& name, DomainRegistry::Factory factory, const std::string& summary) {
    domain_registry().add(name, std::move(factory), summary);
  }
};

}  // namespace dvr::planning

// Registers a geometric domain class (default-constructible) under `name` from its own file.
#define DVR_REGISTER_DOMAIN(name, Class, summary)                                  \
  static const ::dvr::planning::DomainRegistration dvr_domain_registration_##Class{ \
      name, [] { return std::make_unique<Class>(); }, summary}
