// `dvr world show WORLD.yaml [-o world.png]`: loads a world file, prints its frames, joints and
// coordinates (with the home configuration) and writes a top-down height render of every shape
// (table, robot capsules, objects) at the home configuration through the geometry rasterizer.
// `dvr world fk (WORLD.yaml | ROBOT.urdf) --frame NAME --q v1,v2,... [--json]
// [--allow-outside-limits]`: the 4 x 4 world pose of a frame for a joint vector (one value per
// coordinate, in the order `world show` lists them). A wrong-length or out-of-limit vector is a
// one-line error (exit 2).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/error.h"
#include "geometry/raster.h"
#include "geometry/urdf.h"
#include "geometry/world.h"

namespace dvr::apps {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A world file, or a bare URDF as a one-robot world at the origin.
geometry::World load_world_or_urdf(const std::string& path) {
  if (ends_with(path, ".urdf") || ends_with(path, ".xml")) {
    geometry::World world;
    world.name = path;
    world.source = path;
    world.robots.push_back(geometry::add_urdf_file(world.tree, path));
    world.home = world.tree.neutral_configuration();
    return world;
  }
  return geometry::load_world(path);
}

std::string format_xyz(const Eigen::Vector3d& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.4f, %.4f, %.4f)", v.x(), v.y(), v.z());
  return buffer;
}

struct ShowOptions {
  std::string world;
  std::string output = "world.png";
  int resolution = 512;
  double max_height = 1.6;
};

void run_show(const ShowOptions& o) {
  if (o.resolution < 16 || o.resolution > 4096) {
    throw core::InputError({"", 0, 0, "--resolution"}, core::expected_got("16..4096", std::to_string(o.resolution)));
  }
  if (!(o.max_height > 0.0)) throw core::InputError({"", 0, 0, "--max-height"}, "expected a positive height");
  geometry::World world = load_world_or_urdf(o.world);
  geometry::KinematicTree& tree = world.tree;
  tree.forward(world.home);

  std::cout << "world " << world.name << " (" << world.source << "): " << tree.num_frames() << " frames, "
            << tree.num_coordinates() << " coordinates, " << world.robots.size() << " robots, "
            << world.objects.size() << " objects\n\nframes (world position at the home configuration):\n";
  std::printf("  %-4s %-22s %-22s %-9s %-24s %-8s %s\n", "#", "frame", "parent", "joint", "joint name", "coords",
              "position");
  std::vector<geometry::RasterItem> items;
  for (int i = 0; i < tree.num_frames(); ++i) {
    const geometry::Frame& f = tree.frame(i);
    std::string coords = "-";
    if (f.dof > 0) coords = std::to_string(f.q_index) + (f.dof > 1 ? ".." + std::to_string(f.q_index + f.dof - 1) : "");
    if (f.mimic_source >= 0) coords = "mimic " + std::to_string(f.mimic_source);
    std::printf("  %-4d %-22s %-22s %-9s %-24s %-8s %s  shapes: %zu\n", i, f.name.c_str(),
                f.parent >= 0 ? tree.frame(f.parent).name.c_str() : "-", i == 0 ? "root" : geometry::joint_type_name(f.type),
                i == 0 ? "-" : f.joint_name.c_str(), coords.c_str(), format_xyz(tree.pose(i).translation()).c_str(),
                f.shapes.size());
    for (const geometry::AttachedShape& s : f.shapes) {
      items.push_back({s.name, s.shape, tree.pose(i) * s.pose});
    }
  }
  std::cout << "\ncoordinates:\n";
  std::printf("  %-4s %-24s %-10s %-10s %-10s %s\n", "#", "name", "lower", "upper", "max vel", "home");
  for (int i = 0; i < tree.num_coordinates(); ++i) {
    const geometry::Coordinate& c = tree.coordinate(i);
    std::printf("  %-4d %-24s %-10.4f %-10.4f %-10.4f %.4f\n", i, c.name.c_str(), c.lower, c.upper, c.max_velocity,
                world.home[i]);
  }
  if (items.empty()) {
    std::cout << "\nno shapes: nothing to render\n";
    return;
  }

  // Region: the x-y bounding box of all shapes plus a margin; heights above the world floor.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& item : items) {
    const geometry::Aabb box = item.shape->aabb(item.pose);
    lo = lo.cwiseMin(box.lo);
    hi = hi.cwiseMax(box.hi);
  }
  const double margin = 0.05;
  geometry::RasterConfig config;
  config.x_min = lo.x() - margin;
  config.x_max = hi.x() + margin;
  config.y_min = lo.y() - margin;
  config.y_max = hi.y() + margin;
  const double span = std::max(config.x_max - config.x_min, config.y_max - config.y_min);
  config.width = std::max(1, static_cast<int>(o.resolution * (config.x_max - config.x_min) / span + 0.5));
  config.height = std::max(1, static_cast<int>(o.resolution * (config.y_max - config.y_min) / span + 0.5));
  config.table_z = 0.0;
  config.samples = 2;
  const geometry::Rasterizer rasterizer(config);
  const geometry::RasterImage image = rasterizer.render(items);
  geometry::write_depth_png(o.output, image, o.max_height);
  std::printf("\nwrote %s: top-down height render of %zu shapes, %d x %d px, x [%.3f, %.3f] y [%.3f, %.3f] m, "
              "white = %.2f m above z = 0\n",
              o.output.c_str(), items.size(), image.width, image.height, config.x_min, config.x_max, config.y_min,
              config.y_max, o.max_height);
}

struct FkOptions {
  std::string model;
  std::string frame;
  std::string q;
  bool json = false;
  bool allow_outside_limits = false;
};

void run_fk(const FkOptions& o) {
  geometry::World world = load_world_or_urdf(o.model);
  geometry::KinematicTree& tree = world.tree;
  const auto frame = tree.find_frame(o.frame);
  if (!frame) {
    try {
      tree.frame_index(o.frame);
    } catch (const core::InputError& e) {
      throw core::InputError({"", 0, 0, "--frame"}, e.message());
    }
  }
  Eigen::VectorXd q = geometry::parse_joint_values(o.q, "--q");
  if (q.size() != tree.num_coordinates()) {
    std::string names;
    for (int i = 0; i < tree.num_coordinates(); ++i) names += (i ? ", " : "") + tree.coordinate(i).name;
    throw core::InputError({"", 0, 0, "--q"},
                           core::expected_got(std::to_string(tree.num_coordinates()) + " values (" + names + ")",
                                              std::to_string(q.size())));
  }
  if (!o.allow_outside_limits) {
    if (auto violation = tree.limit_violation(q)) {
      throw core::InputError({"", 0, 0, "--q"}, *violation + " (--allow-outside-limits evaluates anyway)");
    }
  }
  tree.forward(q);
  const Eigen::Matrix4d pose = tree.pose(*frame).matrix();
  if (o.json) {
    nlohmann::json out;
    out["frame"] = o.frame;
    out["pose"] = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) out["pose"].push_back({pose(r, 0), pose(r, 1), pose(r, 2), pose(r, 3)});
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "world pose of " << o.frame << ":\n";
    for (int r = 0; r < 4; ++r) std::printf("  %12.9f %12.9f %12.9f %12.9f\n", pose(r, 0), pose(r, 1), pose(r, 2), pose(r, 3));
  }
}

void add_world(CLI::App& root, CommandContext& context) {
  CLI::App* world = root.add_subcommand("world", "Inspect world files and robots: frames, joints, forward kinematics");
  world->require_subcommand(1);

  auto show = std::make_shared<ShowOptions>();
  CLI::App* cmd = world->add_subcommand("show", "Print frames and joints of a world and write a top-down render");
  cmd->add_option("world", show->world, "world YAML (or a URDF)")->required();
  cmd->add_option("-o,--output", show->output, "top-down render (PNG)");
  cmd->add_option("--resolution", show->resolution, "pixels along the longer side of the render");
  cmd->add_option("--max-height", show->max_height, "height (m above z = 0) shown as white");
  cmd->callback([show, &context] {
    run_show(*show);
    context.exit_code = 0;
  });

  auto fk = std::make_shared<FkOptions>();
  CLI::App* fk_cmd = world->add_subcommand("fk", "World pose (4 x 4) of a frame for a joint vector");
  fk_cmd->add_option("model", fk->model, "world YAML or robot URDF")->required();
  fk_cmd->add_option("--frame", fk->frame, "frame name")->required();
  fk_cmd->add_option("--q", fk->q, "joint values v1,v2,... (one per coordinate, see `dvr world show`)")->required();
  fk_cmd->add_flag("--json", fk->json, "print {\"frame\": .., \"pose\": [[4 rows of 4]]}");
  fk_cmd->add_flag("--allow-outside-limits", fk->allow_outside_limits, "evaluate a vector outside the joint limits");
  fk_cmd->callback([fk, &context] {
    run_fk(*fk);
    context.exit_code = 0;
  });
}

}  // namespace
DVR_REGISTER_COMMAND(add_world);
}  // namespace dvr::apps
