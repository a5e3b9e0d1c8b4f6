#include "geometry/world.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"

namespace dvr::geometry {
namespace {

// Runs fn and re-throws a location-less InputError (from the tree) at `node`.
template <typename Fn>
auto at_node(const core::ConfigNode& node, Fn&& fn) {
  try {
    return fn();
  } catch (const core::InputError& e) {
    if (e.location().file.empty()) node.fail(e.message());
    throw;
  }
}

void add_shapes(KinematicTree& tree, int frame, const core::ConfigNode& node) {
  int index = 0;
  for (const core::ConfigNode& item : node.items()) {
    item.require_only_keys({"name", "pose", "shape"});
    AttachedShape shape;
    shape.name = item.get<std::string>("name", tree.frame(frame).name + "/shape" + std::to_string(index));
    if (auto pose = item.find("pose")) shape.pose = pose_from_config(*pose);
    shape.shape = shape_from_config(item["shape"]);
    tree.add_shape(frame, std::move(shape));
    ++index;
  }
}

int resolve_parent(const KinematicTree& tree, const core::ConfigNode& node) {
  const auto parent = node.find("parent");
  if (!parent) return KinematicTree::kRoot;
  return at_node(*parent, [&] { return tree.frame_index(parent->as<std::string>()); });
}

}  // namespace

Eigen::VectorXd parse_joint_values(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  if (text.find_first_not_of(" \t") == std::string::npos) return Eigen::VectorXd(0);
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    std::string word = text.substr(start, end - start);
    const auto first = word.find_first_not_of(" \t");
    const auto last = word.find_last_not_of(" \t");
    word = first == std::string::npos ? "" : word.substr(first, last - first + 1);
    errno = 0;
    char* stop = nullptr;
    const double v = std::strtod(word.c_str(), &stop);
    if (word.empty() || *stop != '\0' || errno == ERANGE || !std::isfinite(v)) {
      throw core::InputError({"", 0, 0, what},
                             "value " + std::to_string(values.size() + 1) + ": " +
                                 core::expected_got("a number", "\"" + word + "\""));
    }
    values.push_back(v);
    start = end + 1;
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

World world_from_config(const core::ConfigNode& root, const std::string& base_dir) {
  root.require_only_keys({"name", "frames", "robots", "objects"});
  World world;
  world.name = root.get<std::string>("name", "world");
  world.source = root.file();
  KinematicTree& tree = world.tree;
  std::vector<double> home;

  if (auto frames = root.find("frames")) {
    for (const core::ConfigNode& item : frames->items()) {
      item.require_only_keys({"name", "parent", "pose", "shapes"});
      const int parent = resolve_parent(tree, item);
      const Eigen::Isometry3d pose = item.find("pose") ? pose_from_config(item["pose"]) : Eigen::Isometry3d::Identity();
      const int frame = at_node(item["name"], [&] { return tree.add_frame(item.get<std::string>("name"), parent, pose); });
      if (auto shapes = item.find("shapes")) add_shapes(tree, frame, *shapes);
      world.static_frames.push_back(frame);
    }
  }

  if (auto robots = root.find("robots")) {
    for (const core::ConfigNode& item : robots->items()) {
      item.require_only_keys({"urdf", "prefix", "parent", "pose", "home"});
      UrdfOptions options;
      options.prefix = item.get<std::string>("prefix", "");
      options.parent = resolve_parent(tree, item);
      if (auto pose = item.find("pose")) options.base = pose_from_config(*pose);
      const std::string urdf_name = item.get<std::string>("urdf");
      UrdfRobot robot;
      if (urdf_name.rfind(kBuiltinPrefix, 0) == 0) {
        const std::string asset = urdf_name.substr(std::string(kBuiltinPrefix).size());
        const std::string* xml = builtin_urdf(asset);
        if (!xml) item["urdf"].fail(core::expected_got("a built-in robot (dvr:panda.urdf)", "'" + urdf_name + "'"));
        robot = at_node(item, [&] { return add_urdf_string(tree, *xml, urdf_name, options); });
      } else {
        std::filesystem::path urdf = urdf_name;
        if (urdf.is_relative()) urdf = std::filesystem::path(base_dir) / urdf;
        // The non-throwing overload: a path the system cannot even look up (a name too long, a
        // folder without permission) is the user's input error too.
        std::error_code lookup;
        if (!std::filesystem::exists(urdf, lookup)) {
          item["urdf"].fail("URDF file '" + urdf.string() + "' " +
                            (lookup ? "cannot be looked up (" + lookup.message() + ")" : std::string("does not exist")));
        }
        robot = at_node(item, [&] { return add_urdf_file(tree, urdf.string(), options); });
      }
      const int n = static_cast<int>(robot.coordinates.size());
      std::vector<double> values(n, 0.0);
      if (auto h = item.find("home")) {
        values = h->as_vector<double>(n);
        for (int k = 0; k < n; ++k) {
          const Coordinate& c = tree.coordinate(robot.coordinates[k]);
          if (!(values[k] >= c.lower && values[k] <= c.upper)) {
            (*h)[k].fail(c.name + " = " + std::to_string(values[k]) + " is outside [" + std::to_string(c.lower) +
                         ", " + std::to_string(c.upper) + "]");
          }
        }
      } else {
        for (int k = 0; k < n; ++k) {
          const Coordinate& c = tree.coordinate(robot.coordinates[k]);
          values[k] = std::clamp(0.0, c.lower, c.upper);
        }
      }
      // Robot coordinates are appended in order, so they are the next n entries of home.
      home.insert(home.end(), values.begin(), values.end());
      world.robots.push_back(std::move(robot));
    }
  }

  if (auto objects = root.find("objects")) {
    for (const core::ConfigNode& item : objects->items()) {
      item.require_only_keys({"name", "parent", "pose", "joint", "shapes"});
      const int parent = resolve_parent(tree, item);
      const Eigen::Isometry3d pose = item.find("pose") ? pose_from_config(item["pose"]) : Eigen::Isometry3d::Identity();
      const std::string joint_text = item.get<std::string>("joint", "fixed");
      const auto type = joint_type_from_name(joint_text);
      if (!type || (*type != JointType::kFixed && *type != JointType::kPlanar && *type != JointType::kFree)) {
        item["joint"].fail(core::expected_got("fixed, planar or free", "\"" + joint_text + "\""));
      }
      JointSpec spec;
      spec.type = *type;
      const std::string name = item.get<std::string>("name");
      spec.name = name + "_" + joint_type_name(*type);
      Eigen::Isometry3d origin = pose;
      std::vector<double> values;
      if (*type == JointType::kPlanar) {
        origin = Eigen::Translation3d(0.0, 0.0, pose.translation().z());
        spec.reference_rotation = pose.linear();
        values = {pose.translation().x(), pose.translation().y(), 0.0};
      } else if (*type == JointType::kFree) {
        origin.setIdentity();
        spec.reference_rotation = pose.linear();
        values = {pose.translation().x(), pose.translation().y(), pose.translation().z(), 0.0, 0.0, 0.0};
      }
      const int frame = at_node(item["name"], [&] { return tree.add_frame(name, parent, origin, spec); });
      if (auto shapes = item.find("shapes")) add_shapes(tree, frame, *shapes);
      home.insert(home.end(), values.begin(), values.end());
      world.objects.push_back(frame);
    }
  }
  DVR_DEMAND(static_cast<int>(home.size()) == tree.num_coordinates(),
             "home has " << home.size() << " values for " << tree.num_coordinates() << " coordinates");
  world.home = Eigen::Map<const Eigen::VectorXd>(home.data(), static_cast<Eigen::Index>(home.size()));
  tree.forward(world.home);
  return world;
}

World load_world(const std::string& path) {
  const core::ConfigNode root = core::ConfigNode::load_file(path);
  return world_from_config(root, std::filesystem::path(path).parent_path().string());
}

}  // namespace dvr::geometry
