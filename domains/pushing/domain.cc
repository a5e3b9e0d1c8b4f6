// The pushing geometric domain (registered as "pushing"): one Panda arm, a hook with two parts
// (shaft and blade), objects with side faces (boxes, prisms) pushed to a goal pose on the table.
// Grounded actions map to skills (domains/pushing/skills.h):
//   (grasp hook)            fixed grasp of the handle;
//   (push PART OBJ OBJ_fK)   contact of PART with side face K of OBJ, OBJ quasi-static on the table;
//   (final OBJ)             OBJ at the goal pose, at rest.
// Scene keys: tool: NAME (frames NAME, NAME_shaft, NAME_blade; the PDDL objects hook,
// hook_shaft, hook_blade), goal: {object: NAME, pose: [x, y, yaw]} (table frame, m and rad),
// physics: {mu, k, density} (optional, motion/quasi_static.h).
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "domains/pushing/images.h"
#include "domains/pushing/problem.h"
#include "domains/pushing/sampler.h"
#include "domains/pushing/skills.h"
#include "domains/symbolic_domains.h"
#include "motion/trajectory.h"
#include "planning/domain.h"
#include "planning/scene.h"

namespace dvr::domains::pushing {

const std::string* embedded_file(const std::string& name);  // generated (CMakeLists.txt)

namespace {

struct SceneData {
  ToolFrames tool;
  std::string target;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  // x, y, yaw in the table frame
  std::vector<std::string> pushables;             // objects that are not the tool or its parts
  PushSettings settings;
};

// Side-face count of an object's single shape (0 for shapes without side faces).
int face_count(const motion::MotionWorld& world, const std::string& object) {
  const geometry::Frame& f = world.world.tree.frame(world.world.tree.frame_index(object));
  return f.shapes.size() == 1 ? static_cast<int>(f.shapes.front().shape->side_faces().size()) : 0;
}

// "<object>_f<k>" -> k - 1.
int face_index(const std::string& face, const std::string& object) {
  const std::string prefix = object + "_f";
  DVR_DEMAND(face.rfind(prefix, 0) == 0, "face " << face << " of " << object);
  return std::stoi(face.substr(prefix.size())) - 1;
}

class PushingDomain final : public planning::Domain {
 public:
  std::string name() const override { return "pushing"; }
  std::set<std::string> scene_keys() const override { return {"tool", "goal", "physics"}; }

  void load_scene(const core::ConfigNode& root, planning::PlanningScene& scene) const override {
    auto data = std::make_shared<SceneData>();
    const motion::MotionWorld& w = scene.world;
    if (w.robots.size() != 1) root["world"].fail("pushing needs exactly one arm, the world has " + std::to_string(w.robots.size()));
    const std::string tool = root.get<std::string>("tool");
    data->tool = ToolFrames(tool);
    const geometry::KinematicTree& tree = w.world.tree;
    auto is_object = [&](const std::string& n) { return std::find(w.objects.begin(), w.objects.end(), n) != w.objects.end(); };
    if (!is_object(tool)) root["tool"].fail("unknown object '" + tool + "' (the tool must be one of the world's objects)");
    for (const std::string& part : {data->tool.shaft, data->tool.blade}) {
      if (!tree.find_frame(part) || tree.frame(*tree.find_frame(part)).parent != tree.frame_index(tool)) {
        root["tool"].fail("the tool '" + tool + "' needs a child object '" + part + "' (its parts " + data->tool.shaft +
                          " and " + data->tool.blade + ")");
      }
      const geometry::Frame& f = tree.frame(*tree.find_frame(part));
      if (f.shapes.size() != 1 || f.shapes.front().shape->type() != "box") {
        root["tool"].fail("tool part '" + part + "' must have exactly one box shape");
      }
    }
    for (std::size_t i = 0; i < w.objects.size(); ++i) {
      const std::string& o = w.objects[i];
      if (o == tool || o == data->tool.shaft || o == data->tool.blade) continue;
      try {
        require_pddl_name(o, "world.objects[" + std::to_string(i) + "].name");
      } catch (const core::InputError& e) {
        root["world"].fail(e.what());
      }
      if (face_count(w, o) < 1) root["world"].fail("pushed object '" + o + "' needs one box or prism shape (side faces)");
      data->pushables.push_back(o);
    }
    if (data->pushables.empty()) root["world"].fail("pushing needs an object to push besides the tool");
    const core::ConfigNode g = root["goal"];
    g.require_only_keys({"object", "pose"});
    data->target = g.get<std::string>("object");
    if (std::find(data->pushables.begin(), data->pushables.end(), data->target) == data->pushables.end()) {
      g["object"].fail("unknown object '" + data->target + "' (one of the pushed objects)");
    }
    const std::vector<double> pose = g["pose"].as_vector<double>(3);
    if (!std::isfinite(pose[0]) || !std::isfinite(pose[1]) || !std::isfinite(pose[2])) {
      g["pose"].fail("expected [x, y, yaw]: 3 finite numbers (table frame, m and rad)");
    }
    data->goal = Eigen::Vector3d(pose[0], pose[1], pose[2]);
    if (root.has("physics")) {
      const core::ConfigNode p = root["physics"];
      p.require_only_keys({"mu", "k", "density", "contact_start", "poa_tolerance", "face_margin", "touch_equality", "penetration",
                           "slide_from_phase_start", "force_weight", "force_acc_weight", "poa_acc_weight",
                           "sliding_weight", "tangential_scale", "constraint_curvature", "collision_curvature", "contact_curvature",
                           "force_along_normal", "max_speed", "max_turn_rate"});
      PushSettings& st = data->settings;
      for (auto [key, value] : {std::pair<const char*, double*>{"mu", &st.physics.mu}, {"k", &st.physics.k},
                                {"density", &st.physics.density}, {"contact_start", &st.contact_start},
                                {"poa_tolerance", &st.poa_tolerance}, {"penetration", &st.penetration}, {"face_margin", &st.face_margin},
                                {"force_weight", &st.force_weight}, {"force_acc_weight", &st.force_acc_weight},
                                {"poa_acc_weight", &st.poa_acc_weight}, {"sliding_weight", &st.sliding_weight}, {"tangential_scale", &st.tangential_scale},
                                {"max_speed", &st.max_speed}, {"max_turn_rate", &st.max_turn_rate}}) {
        if (p.has(key)) *value = p.get<double>(key);
      }
      if (p.has("touch_equality")) st.touch_equality = p.get<bool>("touch_equality");
      if (p.has("slide_from_phase_start")) st.slide_from_phase_start = p.get<bool>("slide_from_phase_start");
      if (p.has("constraint_curvature")) st.constraint_curvature = p.get<bool>("constraint_curvature");
      if (p.has("collision_curvature")) st.collision_curvature = p.get<bool>("collision_curvature");
      if (p.has("contact_curvature")) st.contact_curvature = p.get<bool>("contact_curvature");
      if (p.has("force_along_normal")) st.force_along_normal = p.get<bool>("force_along_normal");
      try {
        data->settings.validate();
      } catch (const core::InputError& e) {
        p.fail(e.what());
      }
    }
    scene.data = data;
  }

  logic::Task make_task(const planning::PlanningScene& scene) const override {
    const SceneData& d = scene.domain_data<SceneData>();
    std::vector<PushObject> objects;
    for (const std::string& o : d.pushables) objects.push_back(PushObject{o, face_count(scene.world, o)});
    return pushing::make_task(objects, d.target);
  }

  motion::PathSpec spec(const planning::PlanningScene& scene, const logic::Task& task,
                        const std::vector<logic::ActionId>& sequence, int n) const override {
    DVR_DEMAND(n >= 0 && n <= static_cast<int>(sequence.size()), "spec of " << n << " of " << sequence.size() << " actions");
    const SceneData& d = scene.domain_data<SceneData>();
    motion::PathSpec spec = motion::base_spec(scene.world, scene.collisions);
    spec.constraint_curvature = d.settings.constraint_curvature;
    spec.collisions.curvature = d.settings.collision_curvature;
    // The tool and its parts are one object for the collision classes (its parts never collide
    // with each other).
    spec.collisions.objects = {d.tool.tool};
    spec.collisions.objects.insert(spec.collisions.objects.end(), d.pushables.begin(), d.pushables.end());
    PushLog log;
    for (int i = 0; i < n; ++i) {
      const logic::ActionId a = sequence[static_cast<std::size_t>(i)];
      const std::string& op = task.schema(a).name;
      const std::vector<int>& args = task.arguments(a);
      const double time = i + 1.0;
      if (op == "grasp") {
        grasp_tool(spec, scene.world, d.tool, time);
      } else if (op == "push") {
        const std::string part = task.object_name(args.at(0)) == "hook_shaft" ? d.tool.shaft : d.tool.blade;
        const std::string object = task.object_name(args.at(1));
        push(spec, scene.world, part, object, face_index(task.object_name(args.at(2)), object), time, d.settings, log);
      } else if (op == "final") {
        const std::string object = task.object_name(args.at(0));
        at_goal(spec, scene.world, object, d.goal, time);
        const double shortfall = goal_reach_shortfall(scene.world, d.tool, object, d.goal);
        if (shortfall > 0.0) {
          const std::string tag = "final(" + object + ").reach";
          spec.add(tag, motion::constant(tag, shortfall), time, time, solvers::RowType::kInequality);
        }
      } else {
        DVR_DEMAND(false, "pushing has no operator '" << op << "'");
      }
    }
    add_quasi_static(spec, d.settings, log);
    return spec;
  }

  std::string check_solution(const planning::PlanningScene& scene, const logic::Task&, const std::vector<logic::ActionId>&,
                             const motion::BoundResult& path) const override {
    const SceneData& d = scene.domain_data<SceneData>();
    const std::optional<Eigen::Isometry3d> end = motion::final_pose(path, scene.world, d.target, scene.world.table);
    if (!end) return "the trajectory has no object '" + d.target + "'";
    const Eigen::Isometry3d& pose = *end;
    constexpr double kPosition = 2e-3, kYaw = 2e-3;  // the bound's feasibility tolerance plus slack
    std::ostringstream why;
    const Eigen::Vector2d offset = pose.translation().head<2>() - d.goal.head<2>();
    if (offset.norm() > kPosition) {
      why << d.target << " ends " << offset.norm() << " m from the goal position";
    }
    const double yaw = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
    const double dyaw = std::abs(std::remainder(yaw - d.goal.z(), 2.0 * M_PI));
    if (dyaw > kYaw) why << (why.tellp() ? "; " : "") << d.target << "'s yaw is " << dyaw << " rad from the goal's";
    const double bottom = pose.translation().z() + scene.world.object_bottom(d.target);
    if (std::abs(bottom) > kPosition) why << (why.tellp() ? "; " : "") << d.target << "'s bottom is " << bottom << " m above the table";
    return why.str();
  }

  static PushSamplerOptions sampler_options(const planning::SampleOptions& request) {
    PushSamplerOptions o;
    o.objects = request.objects;
    if (!request.shapes.empty()) o.shapes = request.shapes;
    if (request.occupied_fraction >= 0) {
      throw core::InputError({"", 0, 0, "occupied_fraction"}, "pushing scenes have no goal region to occupy");
    }
    if (request.handover_fraction >= 0) {
      throw core::InputError({"", 0, 0, "handover_fraction"}, "pushing scenes have one arm: no handovers to ask for");
    }
    o.validate();
    return o;
  }

  planning::SampledScene sample_scene(const planning::SampleOptions& request, std::uint64_t seed, std::uint64_t index,
                                      const std::string& name) const override {
    const PushSceneParams p = sample_push_scene(sampler_options(request), seed, index);
    static const char* kShape[] = {"box", "triangle", "pentagon"};
    std::string shapes;
    for (const PushObjectParams& o : p.objects) shapes += (shapes.empty() ? "" : ",") + std::string(kShape[static_cast<int>(o.shape)]);
    return {push_scene_yaml(p, name),
            {std::string("o1=") + kShape[static_cast<int>(p.objects.front().shape)],
             "objects=" + std::to_string(p.objects.size()), "shapes=" + shapes}};
  }

  std::vector<double> sample_parameters(const planning::SampleOptions& request, std::uint64_t seed,
                                        std::uint64_t index) const override {
    return sample_push_scene(sampler_options(request), seed, index).flatten();
  }

  std::string scene_from_parameters(const std::vector<double>& parameters, const std::string& name) const override {
    return push_scene_yaml(PushSceneParams::unflatten(parameters), name);
  }

  learning::SceneImages scene_images(const planning::PlanningScene& scene, const logic::Task& task,
                                     const learning::ImageSettings& settings) const override {
    const SceneData& d = scene.domain_data<SceneData>();
    return render_scene_images(scene, task, settings, d.tool.tool, d.target, d.goal);
  }

  // The target at its goal pose.
  std::vector<geometry::RasterItem> goal_shapes(const planning::PlanningScene& scene) const override {
    const SceneData& d = scene.domain_data<SceneData>();
    geometry::KinematicTree tree = scene.world.world.tree;
    tree.forward(scene.world.world.home);
    return target_at_goal(tree, scene.world.table, d.target, d.goal);
  }

  const std::string& default_planner_config() const override { return *embedded_file("planner.yaml"); }
  std::string default_planner_config_source() const override { return "domains/pushing/planner.yaml"; }
};

DVR_REGISTER_DOMAIN("pushing", PushingDomain,
                    "one Panda arm, a hook (shaft and blade), boxes and prisms pushed quasi-statically to a goal pose");

}  // namespace
}  // namespace dvr::domains::pushing
