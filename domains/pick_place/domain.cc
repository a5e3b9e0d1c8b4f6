#include "domains/pick_place/domain.h"

#include <cmath>
#include <limits>
#include <map>

#include "core/error.h"
#include "domains/pick_place/images.h"
#include "domains/pick_place/problem.h"
#include "domains/pick_place/sampler.h"
#include "domains/pick_place/skills.h"
#include "domains/symbolic_domains.h"
#include "motion/trajectory.h"
#include "planning/domain.h"
#include "planning/scene.h"

namespace dvr::domains::pick_place {

const std::string* embedded_file(const std::string& name);  // generated (CMakeLists.txt)

namespace {

// m: objects are placed on the table this far inside its edges.
constexpr double kTableMargin = 0.05;
// m: the placement rows' and collision rows' tolerance (feasibility_tolerance) on either side.
constexpr double kOccupiedSlack = 2e-3;

int mode_number(const std::string& mode) {
  // m1 .. m4 (the domain's constants)
  DVR_DEMAND(mode.size() == 2 && mode[0] == 'm' && mode[1] >= '1' && mode[1] <= '4', "unknown grasp mode " << mode);
  return mode[1] - '0';
}

class PickPlaceDomain final : public planning::Domain {
 public:
  std::string name() const override { return "pick_place"; }
  std::set<std::string> scene_keys() const override { return {"goal"}; }

  void load_scene(const core::ConfigNode& root, planning::PlanningScene& scene) const override {
    const core::ConfigNode g = root["goal"];
    g.require_only_keys({"object", "region"});
    auto goal = std::make_shared<Goal>();
    goal->object = g.get<std::string>("object");
    goal->region = g.get<std::string>("region");
    bool known = false;
    for (const std::string& o : scene.world.objects) known = known || o == goal->object;
    if (!known) g["object"].fail("unknown object '" + goal->object + "' (the world's objects are the movable ones)");
    if (!scene.regions.count(goal->region)) g["region"].fail("unknown region '" + goal->region + "'");
    for (const auto& kv : scene.regions) {
      if (kv.first != goal->region) {
        root["regions"][kv.first].fail("pick_place places on the table or the goal region only; region '" + kv.first +
                                       "' is not used");
      }
    }
    for (std::size_t i = 0; i < scene.world.objects.size(); ++i) {
      const std::string& o = scene.world.objects[i];
      try {
        require_pddl_name(o, "world.objects[" + std::to_string(i) + "].name");
      } catch (const core::InputError& e) {
        root["world"].fail(e.what());
      }
    }
    if (scene.world.robots.empty()) root["world"].fail("pick_place needs robots (left_ and right_ Pandas)");
    for (const motion::RobotInfo& r : scene.world.robots) {
      if (r.name != "left" && r.name != "right") {
        root["world"].fail("pick_place arms are 'left' and 'right' (robot prefixes left_ and right_), got '" + r.name + "'");
      }
    }
    scene.data = goal;
  }

  logic::Task make_task(const planning::PlanningScene& scene) const override {
    const Goal& goal = scene.domain_data<Goal>();
    return pick_place::make_task(scene.world.objects, goal.object);
  }

  motion::PathSpec spec(const planning::PlanningScene& scene, const logic::Task& task,
                        const std::vector<logic::ActionId>& sequence, int n) const override {
    DVR_DEMAND(n >= 0 && n <= static_cast<int>(sequence.size()), "spec of " << n << " of " << sequence.size() << " actions");
    const Goal& goal = scene.domain_data<Goal>();
    motion::PathSpec spec = motion::base_spec(scene.world, scene.collisions);
    Holds holds;  // object -> the gripper holding it and how
    // Where each object rests (for the reach test): its start position, then the region it was
    // placed on (the goal; the table is anywhere).
    struct Rest {
      motion::Region region;  // where its origin is (a point at the start)
      double bottom = 0.0;    // its bottom's height above the region's surface
      bool at_start = true;
    };
    std::map<std::string, Rest> rests;
    {
      geometry::KinematicTree tree = scene.world.world.tree;
      tree.forward(scene.world.world.home);
      const Eigen::Isometry3d table = tree.pose(tree.frame_index(scene.world.table));
      for (const std::string& o : scene.world.objects) {
        const Eigen::Vector3d p = table.inverse(Eigen::Isometry) * tree.pose(tree.frame_index(o)).translation();
        motion::Region at;
        at.surface = scene.world.table;
        at.center = p.head<2>();
        at.half.setZero();
        rests[o] = Rest{at, p.z() + scene.world.object_bottom(o), true};
      }
    }
    const double margin = spec.collisions.margin;
    for (int i = 0; i < n; ++i) {
      const logic::ActionId a = sequence[static_cast<std::size_t>(i)];
      const std::string& op = task.schema(a).name;
      const std::vector<int>& args = task.arguments(a);
      const std::string arm = task.object_name(args.at(0));
      const std::string object = task.object_name(args.at(1));
      const double time = i + 1.0;
      const std::string third = op == "grasp" ? std::to_string(mode_number(task.object_name(args.at(2))))
                                : args.size() > 2 ? task.object_name(args.at(2)) : "";
      const std::string tag = op + "(" + arm + "," + object + (third.empty() ? "" : "," + third) + ")";
      if (op == "grasp") {
        // A handover when the other arm holds the object (skills.h: side or top-top variant).
        const bool from_rest = !holds.count(object);
        grasp(spec, scene.world, holds, arm, object, mode_number(task.object_name(args.at(2))), time);
        auto r = rests.find(object);
        if (from_rest && r != rests.end()) {
          require_reach(spec, scene.world, arm,
                        grasp_tcp_region(scene.world, object, r->second.region, Hold::Kind::kTop, margin, r->second.bottom),
                        tag, time);
        }
        rests.erase(object);  // moving
      } else if (op == "place") {
        const std::string surface = task.object_name(args.at(2));
        const motion::Region region = surface == "goal" ? scene.regions.at(goal.region) : motion::table_region(scene.world, kTableMargin);
        place_on(spec, scene.world, object, region, time);
        auto h = holds.find(object);
        if (surface == "goal" && h != holds.end()) {
          require_reach(spec, scene.world, arm, grasp_tcp_region(scene.world, object, region, h->second.kind, margin), tag,
                        time);
        }
        if (surface == "goal") {
          // Another object resting on the goal since the start may leave no room (constant row).
          double blocked = 0.0;
          for (const auto& [other, rest] : rests) {
            if (other != object && rest.at_start) blocked = std::max(blocked, placement_blocked(scene.world, object, region, other, margin));
          }
          if (blocked > kOccupiedSlack) {
            spec.add(tag + ".occupied", motion::constant(tag + ".occupied", blocked), time, time,
                     solvers::RowType::kInequality);
          }
        }
        holds.erase(object);
        if (surface == "goal") rests[object] = Rest{region, 0.0, false};  // somewhere in the goal region
      } else {
        DVR_DEMAND(false, "pick_place has no operator '" << op << "'");
      }
    }
    return spec;
  }

  // The first grasp of an object (no earlier action names it; a handover is never the first)
  // relaxes to the one-action sequence of that grasp from the start. Only grasps move objects,
  // so the object still rests at its start pose; the grasp's rows (top_grasp's and the reach
  // row) read that pose, the arm's key joints and the new grasp switch, which no earlier row
  // constrains: the key levels have costs, not rows, between keys, and with key_collisions the
  // one-action problem's table pairs are a subset (the other arm holds nothing). The arm is free
  // in the start state, so the one-action sequence is valid.
  std::vector<logic::ActionId> action_relaxation(const planning::PlanningScene&, const logic::Task& task,
                                                 const std::vector<logic::ActionId>& sequence, int k) const override {
    if (k <= 0 || k >= static_cast<int>(sequence.size())) return {};
    const logic::ActionId a = sequence[static_cast<std::size_t>(k)];
    if (task.schema(a).name != "grasp") return {};
    const int object = task.arguments(a).at(1);
    for (int i = 0; i < k; ++i) {
      for (int arg : task.arguments(sequence[static_cast<std::size_t>(i)])) {
        if (arg == object) return {};
      }
    }
    return {a};
  }

  std::string check_solution(const planning::PlanningScene& scene, const logic::Task&,
                             const std::vector<logic::ActionId>&, const motion::BoundResult& path) const override {
    const Goal& goal = scene.domain_data<Goal>();
    const motion::Region& region = scene.regions.at(goal.region);
    const std::optional<Eigen::Isometry3d> end = motion::final_pose(path, scene.world, goal.object, region.surface);
    if (!end) return "the trajectory has no object '" + goal.object + "'";
    const Eigen::Isometry3d& pose = *end;
    const Eigen::Vector2d offset = pose.translation().head<2>() - region.center;
    constexpr double kTolerance = 2e-3;  // m: the bound's feasibility tolerance plus slack
    std::ostringstream why;
    if ((offset.cwiseAbs() - region.half).maxCoeff() > kTolerance) {
      why << goal.object << " ends at (" << pose.translation().x() << ", " << pose.translation().y()
          << ") in " << region.surface << " coordinates, outside the region";
    }
    const double bottom = pose.translation().z() + scene.world.object_bottom(goal.object);
    if (std::abs(bottom) > kTolerance) why << (why.tellp() ? "; " : "") << goal.object << "'s bottom is " << bottom << " m above the surface";
    const double tilt = std::acos(std::clamp(pose.linear()(2, 2), -1.0, 1.0));
    if (tilt > 1e-2) why << (why.tellp() ? "; " : "") << goal.object << " is tilted by " << tilt << " rad";
    return why.str();
  }

  // The goal region as a 1 mm thin box on its surface.
  std::vector<geometry::RasterItem> goal_shapes(const planning::PlanningScene& scene) const override {
    const Goal& goal = scene.domain_data<Goal>();
    geometry::KinematicTree tree = scene.world.world.tree;
    tree.forward(scene.world.world.home);
    return {region_item(goal.region, scene.regions.at(goal.region), tree)};
  }

  static SamplerOptions sampler_options(const planning::SampleOptions& request) {
    SamplerOptions options;
    options.objects = request.objects;
    if (!request.shapes.empty()) options.shapes = request.shapes;
    if (request.occupied_fraction >= 0) options.occupied_fraction = request.occupied_fraction;
    if (request.handover_fraction >= 0) options.handover_fraction = request.handover_fraction;
    options.validate();
    return options;
  }

  std::vector<double> sample_parameters(const planning::SampleOptions& request, std::uint64_t seed,
                                        std::uint64_t index) const override {
    return pick_place::sample_scene(sampler_options(request), seed, index).flatten();
  }

  std::string scene_from_parameters(const std::vector<double>& parameters, const std::string& name) const override {
    // 7 N + 3 values for N objects (SceneParams::flatten).
    const int objects = (static_cast<int>(parameters.size()) - 3) / 7;
    if (objects < 1 || SceneParams::flat_size(objects) != static_cast<int>(parameters.size())) {
      throw core::InputError(core::InputLocation{"", 0, 0, "params"},
                             core::expected_got("7 N + 3 pick_place scene parameters", std::to_string(parameters.size())));
    }
    return scene_yaml(SceneParams::unflatten(parameters, objects), name);
  }

  learning::SceneImages scene_images(const planning::PlanningScene& scene, const logic::Task& task,
                                     const learning::ImageSettings& settings) const override {
    return render_scene_images(scene, task, settings);
  }

  planning::SampledScene sample_scene(const planning::SampleOptions& request, std::uint64_t seed, std::uint64_t index,
                                      const std::string& name) const override {
    const SceneParams params = pick_place::sample_scene(sampler_options(request), seed, index);
    auto reach = [](ArmReach r) -> std::string {
      return r.left && r.right ? "both" : r.left ? "left only" : r.right ? "right only" : "neither";
    };
    const ArmReach b1 = object_reach(params.objects[0]), goal = goal_reach(params);
    // What the reach model says the task needs: one arm that reaches both, a handover, or nothing.
    const std::string task = (b1.left && goal.left) || (b1.right && goal.right) ? "one arm"
                             : (b1.left || b1.right) && (goal.left || goal.right) ? "handover"
                                                                                   : "out of reach";
    std::string shapes;
    for (const ObjectParams& o : params.objects) shapes += (shapes.empty() ? "" : ",") + std::string(shape_name(o.shape));
    return {scene_yaml(params, name),
            {std::string("goal=") + (params.goal_occupied() ? "occupied" : "free"), "b1 reachable by=" + reach(b1),
             "goal reachable by=" + reach(goal), "b1 to the goal (reach model)=" + task,
             "objects=" + std::to_string(params.objects.size()), "shapes=" + shapes}};
  }

  const std::string& default_planner_config() const override { return *embedded_file("planner.yaml"); }
  std::string default_planner_config_source() const override { return "domains/pick_place/planner.yaml"; }
};

DVR_REGISTER_DOMAIN("pick_place", PickPlaceDomain,
                    "two Panda arms, boxes and cylinders, top grasps in 4 modes, handovers, a goal region");

class PickPlaceSymbolic : public SymbolicDomain {
 public:
  const std::string& domain_text() const override { return pick_place::domain_text(); }
  std::string domain_source() const override { return kDomainSource; }
  logic::Task make_task(const std::vector<SymbolicObject>& objects) const override {
    DVR_DEMAND(!objects.empty(), "no objects");
    std::vector<std::string> names;
    for (const auto& o : objects) names.push_back(o.name);
    return pick_place::make_task(names, names[0]);
  }
  std::string object_name(int index) const override { return "b" + std::to_string(index + 1); }
};

const SymbolicDomainRegistration kSymbolic("pick_place", [] { return std::make_unique<PickPlaceSymbolic>(); },
                                           "two arms, boxes, surfaces table and goal, grasp modes 1..4");

}  // namespace
}  // namespace dvr::domains::pick_place
