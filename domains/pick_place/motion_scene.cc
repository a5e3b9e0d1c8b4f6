#include "domains/pick_place/motion_scene.h"

#include <filesystem>

#include "core/config.h"
#include "core/error.h"

namespace dvr::domains::pick_place {

std::string Action::describe() const {
  std::string s = skill + "(";
  if (!robot.empty()) s += robot;
  if (!object.empty()) s += (robot.empty() ? "" : ",") + object;
  if (skill == "grasp" || skill == "handover") s += "," + std::to_string(mode);
  if (!region.empty()) s += "," + region;
  return s + ")";
}

void apply_action(PathSpec& spec, const MotionScene& scene, Holds& holds, const Action& a, double time) {
  if (a.skill == "grasp") {
    holds[a.object] = top_grasp(spec, scene.world, a.robot, a.object, a.mode, time);
  } else if (a.skill == "place") {
    auto it = scene.regions.find(a.region);
    if (it == scene.regions.end()) throw core::InputError({scene.source, 0, 0, "actions.region"}, "unknown region '" + a.region + "'");
    place_on(spec, scene.world, a.object, it->second, time);
    holds.erase(a.object);
  } else if (a.skill == "handover") {
    auto it = holds.find(a.object);
    if (it == holds.end() || it->second.robot == a.robot) {
      throw core::InputError({scene.source, 0, 0, "actions.object"},
                             "handover of '" + a.object + "' to '" + a.robot + "': no other gripper holds it");
    }
    it->second = handover(spec, scene.world, a.robot, a.object, a.mode, time, it->second);
  } else if (a.skill == "reach") {
    reach(spec, scene.world, a.robot, a.position, time);
  } else {
    throw core::InputError({scene.source, 0, 0, "actions.skill"},
                           core::expected_got("grasp, place, handover or reach", "'" + a.skill + "'"));
  }
}

PathSpec MotionScene::spec(int n) const {
  DVR_DEMAND(n >= 0 && n <= static_cast<int>(actions.size()), "scene has " << actions.size() << " actions, asked " << n);
  PathSpec s = motion::base_spec(world, collisions);
  Holds holds;
  for (int i = 0; i < n; ++i) apply_action(s, *this, holds, actions[static_cast<std::size_t>(i)], i + 1.0);
  return s;
}

SpecBuilder MotionScene::builder() const {
  return [this](int n) { return spec(n); };
}

MotionScene load_motion_scene(const std::string& path) {
  const core::ConfigNode root = core::ConfigNode::load_file(path);
  root.require_only_keys({"name", "world", "regions", "actions", "collisions"});
  MotionScene scene;
  scene.source = path;
  scene.name = root.get<std::string>("name", std::filesystem::path(path).stem().string());
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  geometry::World w = geometry::world_from_config(root["world"], base_dir);
  w.source = path;
  scene.world = motion::make_motion_world(std::move(w));
  scene.collisions = root.get<bool>("collisions", true);
  if (auto regions = root.find("regions")) {
    for (const std::string& name : regions->keys()) {
      const core::ConfigNode r = (*regions)[name];
      r.require_only_keys({"surface", "center", "half"});
      Region region;
      region.surface = r.get<std::string>("surface", "table");
      const auto c = r["center"].as_vector<double>(2);
      const auto h = r["half"].as_vector<double>(2);
      region.center = Eigen::Vector2d(c[0], c[1]);
      region.half = Eigen::Vector2d(h[0], h[1]);
      if (h[0] <= 0.0 || h[1] <= 0.0) r["half"].fail("half extents must be positive");
      if (!scene.world.world.tree.find_frame(region.surface)) r["surface"].fail("unknown frame '" + region.surface + "'");
      scene.regions[name] = region;
    }
  }
  for (const core::ConfigNode& item : root["actions"].items()) {
    item.require_only_keys({"skill", "robot", "object", "mode", "region", "position"});
    Action a;
    a.skill = item.get<std::string>("skill");
    a.robot = item.get<std::string>("robot", "");
    a.object = item.get<std::string>("object", "");
    a.mode = item.get<int>("mode", 1);
    a.region = item.get<std::string>("region", "");
    if (auto p = item.find("position")) {
      const auto v = p->as_vector<double>(3);
      a.position = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (a.skill != "grasp" && a.skill != "place" && a.skill != "handover" && a.skill != "reach") {
      item["skill"].fail(core::expected_got("grasp, place, handover or reach", "'" + a.skill + "'"));
    }
    if ((a.skill == "grasp" || a.skill == "handover") && (a.mode < 1 || a.mode > 4)) {
      item["mode"].fail(core::expected_got("a grasp mode 1..4", std::to_string(a.mode)));
    }
    if (!a.robot.empty()) {
      bool found = false;
      for (const motion::RobotInfo& r : scene.world.robots) found = found || r.name == a.robot;
      if (!found) item["robot"].fail("unknown robot '" + a.robot + "'");
    }
    if (!a.object.empty() && !scene.world.world.tree.find_frame(a.object)) item["object"].fail("unknown object '" + a.object + "'");
    if (a.skill == "place" && !scene.regions.count(a.region)) item["region"].fail("unknown region '" + a.region + "'");
    scene.actions.push_back(a);
  }
  if (scene.actions.empty()) root["actions"].fail("at least one action is required");
  return scene;
}

}  // namespace dvr::domains::pick_place
