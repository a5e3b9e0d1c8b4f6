#include "planning/scene.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "geometry/world.h"

namespace dvr::planning {

DomainRegistry& domain_registry() {
  static DomainRegistry registry("domain");
  return registry;
}

std::shared_ptr<const Domain> find_domain(const std::string& name, const core::InputLocation& where) {
  static std::map<std::string, std::shared_ptr<const Domain>> instances;
  auto it = instances.find(name);
  if (it != instances.end()) return it->second;
  std::shared_ptr<const Domain> d = domain_registry().create(name, where);
  instances[name] = d;
  return d;
}

std::pair<std::string, std::string> split_tag(const std::string& tag) {
  const auto eq = tag.find('=');
  if (eq == std::string::npos) return {tag, ""};
  return {tag.substr(0, eq), tag.substr(eq + 1)};
}

std::string sample_option_flag(const std::string& key) {
  static const std::map<std::string, std::string> kFlags = {{"objects", "--objects"},
                                                            {"shapes", "--shapes"},
                                                            {"occupied_fraction", "--occupied"},
                                                            {"handover_fraction", "--handover"}};
  const auto flag = kFlags.find(key);
  return flag != kFlags.end() ? flag->second : key;
}

std::string sampled_scene_name(std::uint64_t seed, std::uint64_t index) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "s%llu_%06llu", static_cast<unsigned long long>(seed),
                static_cast<unsigned long long>(index));
  return buffer;
}

SampledScene Domain::sample_scene(const SampleOptions&, std::uint64_t, std::uint64_t, const std::string&) const {
  throw core::Error("domain '" + name() + "' has no scene sampler");
}

std::vector<double> Domain::sample_parameters(const SampleOptions&, std::uint64_t, std::uint64_t) const {
  throw core::Error("domain '" + name() + "' has no scene parameters");
}

std::string Domain::scene_from_parameters(const std::vector<double>&, const std::string&) const {
  throw core::Error("domain '" + name() + "' has no scene parameters");
}

learning::SceneImages Domain::scene_images(const PlanningScene&, const logic::Task&, const learning::ImageSettings&) const {
  throw core::Error("domain '" + name() + "' has no image encoder");
}

std::vector<geometry::RasterItem> Domain::goal_shapes(const PlanningScene&) const { return {}; }

std::vector<logic::ActionId> Domain::action_relaxation(const PlanningScene&, const logic::Task&,
                                                       const std::vector<logic::ActionId>&, int) const {
  return {};
}

motion::Region parse_region(const core::ConfigNode& r, const motion::MotionWorld& world) {
  r.require_only_keys({"surface", "center", "half"});
  motion::Region region;
  region.surface = r.get<std::string>("surface", "table");
  const auto c = r["center"].as_vector<double>(2);
  const auto h = r["half"].as_vector<double>(2);
  region.center = Eigen::Vector2d(c[0], c[1]);
  region.half = Eigen::Vector2d(h[0], h[1]);
  if (h[0] <= 0.0 || h[1] <= 0.0) r["half"].fail(core::expected_got("positive half extents", std::to_string(h[0]) + ", " + std::to_string(h[1])));
  if (!world.world.tree.find_frame(region.surface)) r["surface"].fail("unknown frame '" + region.surface + "'");
  return region;
}

PlanningScene planning_scene_from_config(const core::ConfigNode& root, const std::string& base_dir) {
  const std::string domain_name = root.get<std::string>("domain");
  std::shared_ptr<const Domain> domain = find_domain(domain_name, root["domain"].location());
  std::set<std::string> keys = {"name", "domain", "world", "regions", "collisions"};
  for (const std::string& k : domain->scene_keys()) keys.insert(k);
  root.require_only_keys(keys);

  PlanningScene scene;
  scene.source = root.file();
  scene.domain = domain;
  scene.name = root.get<std::string>("name", std::filesystem::path(root.file()).stem().string());
  const core::ConfigNode world = root["world"];
  geometry::World w;
  if (world.is_scalar()) {
    std::filesystem::path p = world.as<std::string>();
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    std::error_code lookup;  // (the non-throwing overload, as for URDF paths in geometry/world.cc)
    if (!std::filesystem::exists(p, lookup)) {
      world.fail("world file '" + p.string() + "' " +
                 (lookup ? "cannot be looked up (" + lookup.message() + ")" : std::string("does not exist")));
    }
    if (std::filesystem::is_directory(p, lookup)) {
      world.fail("world file '" + p.string() + "' is a directory, expected a world YAML file");
    }
    w = geometry::load_world(p.string());
  } else {
    w = geometry::world_from_config(world, base_dir);
    w.source = root.file();
  }
  if (w.objects.empty()) world.fail("a planning scene needs at least one movable object (world objects)");
  scene.world = motion::make_motion_world(std::move(w));
  scene.collisions = root.get<bool>("collisions", true);
  if (auto regions = root.find("regions")) {
    for (const std::string& name : regions->keys()) scene.regions[name] = parse_region((*regions)[name], scene.world);
  }
  domain->load_scene(root, scene);
  return scene;
}

PlanningScene load_planning_scene(const std::string& path) {
  const core::ConfigNode root = core::ConfigNode::load_file(path);
  return planning_scene_from_config(root, std::filesystem::path(path).parent_path().string());
}

PlanningScene planning_scene_from_string(const std::string& text, const std::string& source_name,
                                         const std::string& base_dir) {
  return planning_scene_from_config(core::ConfigNode::load_string(text, source_name), base_dir);
}

}  // namespace dvr::planning
