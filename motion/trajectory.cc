#include "motion/trajectory.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "geometry/png.h"
#include "geometry/raster.h"

namespace dvr::motion {

namespace {

// The frames of `tree` that carry shapes, each with its kind and convex shapes (compounds
// flattened), in tree order.
std::vector<Trajectory::Body> shape_bodies(const geometry::World& world) {
  const geometry::KinematicTree& tree = world.tree;
  auto listed = [](const std::vector<int>& frames, int f) { return std::find(frames.begin(), frames.end(), f) != frames.end(); };
  std::vector<Trajectory::Body> bodies;
  for (int f = 0; f < tree.num_frames(); ++f) {
    const geometry::Frame& frame = tree.frame(f);
    if (frame.shapes.empty()) continue;
    Trajectory::Body b;
    b.frame = frame.name;
    b.kind = listed(world.objects, f) ? "object" : listed(world.static_frames, f) ? "static" : "robot";
    for (const geometry::AttachedShape& s : frame.shapes) {
      if (!s.shape->is_compound()) {
        b.shapes.push_back({s.name, s.shape, s.pose});
        continue;
      }
      for (const geometry::CompoundPart& part : s.shape->parts()) b.shapes.push_back({s.name + "/" + part.name, part.shape, s.pose * part.pose});
    }
    bodies.push_back(std::move(b));
  }
  return bodies;
}

nlohmann::json pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond quat(T.linear());
  return {{"xyz", {T.translation().x(), T.translation().y(), T.translation().z()}},
          {"quat", {quat.w(), quat.x(), quat.y(), quat.z()}}};
}

// A pose as [x, y, z, qw, qx, qy, qz], rounded to 1e-6 (a micrometre; keeps the file small).
nlohmann::json compact_pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond quat(T.linear());
  nlohmann::json a = nlohmann::json::array();
  for (double v : {T.translation().x(), T.translation().y(), T.translation().z(), quat.w(), quat.x(), quat.y(), quat.z()}) {
    a.push_back(std::round(v * 1e6) / 1e6);
  }
  return a;
}

// A convex shape in scene-file terms ({type: box, size: [...]}, ...; geometry/shape.h).
nlohmann::json shape_json(const geometry::Shape& shape) {
  if (const auto* b = dynamic_cast<const geometry::Box*>(&shape)) {
    return {{"type", "box"}, {"size", {b->size().x(), b->size().y(), b->size().z()}}};
  }
  if (const auto* c = dynamic_cast<const geometry::Cylinder*>(&shape)) {
    return {{"type", "cylinder"}, {"radius", c->radius()}, {"height", c->height()}};
  }
  if (const auto* s = dynamic_cast<const geometry::Sphere*>(&shape)) return {{"type", "sphere"}, {"radius", s->radius()}};
  if (const auto* c = dynamic_cast<const geometry::Capsule*>(&shape)) {
    return {{"type", "capsule"}, {"radius", c->radius()}, {"length", c->length()}};
  }
  if (const auto* p = dynamic_cast<const geometry::Prism*>(&shape)) {
    nlohmann::json points = nlohmann::json::array();
    for (const Eigen::Vector2d& v : p->polygon()) points.push_back({v.x(), v.y()});
    return {{"type", "prism"}, {"points", points}, {"height", p->height()}};
  }
  // A shape type added later (docs/extending.md): its bounding box stands in for it.
  const geometry::Aabb box = shape.local_aabb();
  const Eigen::Vector3d size = box.hi - box.lo;
  return {{"type", "box"}, {"size", {size.x(), size.y(), size.z()}}, {"stand_in_for", shape.type()}};
}

nlohmann::json posed_shape_json(const geometry::RasterItem& item) {
  nlohmann::json j = {{"name", item.name}, {"shape", shape_json(*item.shape)}, {"pose", pose_json(item.pose)}};
  if (j["shape"].contains("stand_in_for")) {
    // The stand-in box is centred on the shape's bounding box, not on its origin.
    const geometry::Aabb box = item.shape->local_aabb();
    j["pose"] = pose_json(item.pose * Eigen::Translation3d(0.5 * (box.lo + box.hi)));
  }
  return j;
}

}  // namespace

Trajectory make_trajectory(const BoundResult& result, const MotionWorld& world, const std::string& scene_name) {
  DVR_DEMAND(result.problem != nullptr, "trajectory of a result without problem");
  const PathProblem& p = *result.problem;
  const std::vector<double>& x = result.solver.x;
  DVR_DEMAND(static_cast<int>(x.size()) == p.program().num_variables(), "solution has " << x.size() << " values");
  Trajectory t;
  t.scene = scene_name;
  t.tau = p.timing().tau();
  t.steps_per_phase = p.timing().steps_per_phase;
  t.joints = p.spec().active;
  t.objects = world.objects;
  for (const RobotInfo& r : world.robots) t.grippers.push_back(r.tcp);
  t.bodies = shape_bodies(world.world);
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  for (int s = -1; s < p.num_slices(); ++s) {
    t.q.push_back(p.joints(x, s));
    p.slice_kinematics(x, s, tree, q);
    std::vector<Eigen::Isometry3d> poses;
    for (const std::string& o : t.objects) poses.push_back(tree.pose(tree.frame_index(o)));
    t.object_poses.push_back(poses);
    std::vector<Eigen::Vector3d> tcps;
    for (const std::string& g : t.grippers) tcps.push_back(tree.pose(tree.frame_index(g)).translation());
    t.tcp_positions.push_back(tcps);
    std::vector<Eigen::Isometry3d> body_poses;
    for (const Trajectory::Body& b : t.bodies) body_poses.push_back(tree.pose(tree.frame_index(b.frame)));
    t.body_poses.push_back(body_poses);
  }
  for (int i = 0; i < p.num_switches(); ++i) {
    const Switch& sw = p.switch_spec(i);
    t.switches.push_back({sw.name, sw.frame, sw.parent, p.switch_slice(i)});
  }
  t.feasible = result.feasible;
  t.cost = result.cost;
  t.max_violation = result.max_violation;
  for (const auto& v : result.violations) t.violations.push_back(v.label);
  return t;
}

std::string Trajectory::to_json() const {
  nlohmann::json j;
  j["scene"] = scene;
  j["tau"] = tau;
  j["steps_per_phase"] = steps_per_phase;
  j["feasible"] = feasible;
  j["cost"] = cost;
  j["max_violation"] = max_violation;
  j["violations"] = violations;
  j["joints"] = joints;
  nlohmann::json slices = nlohmann::json::array();
  for (std::size_t s = 0; s < q.size(); ++s) {
    nlohmann::json e;
    e["slice"] = static_cast<int>(s) - 1;
    e["time"] = (static_cast<int>(s)) * tau;
    e["q"] = std::vector<double>(q[s].data(), q[s].data() + q[s].size());
    nlohmann::json objs = nlohmann::json::object();
    for (std::size_t o = 0; o < objects.size(); ++o) objs[objects[o]] = pose_json(object_poses[s][o]);
    e["objects"] = objs;
    nlohmann::json tcps = nlohmann::json::object();
    for (std::size_t g = 0; g < grippers.size(); ++g) {
      const Eigen::Vector3d& p = tcp_positions[s][g];
      tcps[grippers[g]] = {p.x(), p.y(), p.z()};
    }
    e["tcp"] = tcps;
    if (s < body_poses.size()) {
      nlohmann::json poses = nlohmann::json::array();
      for (const Eigen::Isometry3d& T : body_poses[s]) poses.push_back(compact_pose_json(T));
      e["bodies"] = poses;
    }
    slices.push_back(e);
  }
  j["slices"] = slices;
  nlohmann::json sw = nlohmann::json::array();
  for (const SwitchEvent& e : switches) {
    sw.push_back({{"name", e.name}, {"frame", e.frame}, {"parent", e.parent}, {"slice", e.slice}});
  }
  j["switches"] = sw;
  j["actions"] = actions;
  nlohmann::json bs = nlohmann::json::array();
  for (const Body& b : bodies) {
    nlohmann::json shapes = nlohmann::json::array();
    for (const geometry::RasterItem& item : b.shapes) shapes.push_back(posed_shape_json(item));
    bs.push_back({{"frame", b.frame}, {"kind", b.kind}, {"shapes", shapes}});
  }
  j["bodies"] = bs;
  nlohmann::json goals = nlohmann::json::array();
  for (const geometry::RasterItem& item : goal) goals.push_back(posed_shape_json(item));
  j["goal"] = goals;
  return j.dump(1);
}

void Trajectory::write_json(const std::string& path) const { core::write_file_atomically(path, to_json() + "\n"); }

std::optional<Eigen::Isometry3d> final_pose(const BoundResult& result, const MotionWorld& world, const std::string& object,
                                            const std::string& frame) {
  const Trajectory t = make_trajectory(result, world, "");
  const auto it = std::find(t.objects.begin(), t.objects.end(), object);
  if (it == t.objects.end()) return std::nullopt;
  geometry::KinematicTree tree = world.world.tree;
  tree.forward(world.world.home);
  return tree.pose(tree.frame_index(frame)).inverse() * t.object_poses.back()[static_cast<std::size_t>(it - t.objects.begin())];
}

void render_contact_sheet(const BoundResult& result, const MotionWorld& world, const std::string& path, int tile) {
  DVR_DEMAND(result.problem != nullptr, "render of a result without problem");
  const PathProblem& p = *result.problem;
  const std::vector<double>& x = result.solver.x;
  std::vector<int> keys = {-1};
  for (int i = 0; i < p.num_switches(); ++i) keys.push_back(p.switch_slice(i));
  // Contacts: their middle and last slices show the PoA and the force.
  for (int c = 0; c < p.num_contacts(); ++c) {
    keys.push_back((p.contact_first_slice(c) + p.contact_last_slice(c)) / 2);
    keys.push_back(p.contact_last_slice(c));
  }
  keys.push_back(p.num_slices() - 1);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  // The window: what moves or stands on the table at the key slices and the TCP paths, with a
  // 10 cm margin, at least 0.6 m on each side (so a small scene such as one arm pushing a box
  // fills the tile instead of a fixed 2.4 m x 1.4 m view).
  // One pass over the slices: the TCP paths (world coordinates) and the window's extent.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(HUGE_VAL), hi = -lo;
  auto grow = [&](const Eigen::Vector3d& c, double r) {
    lo = lo.cwiseMin(c.head<2>() - Eigen::Vector2d::Constant(r));
    hi = hi.cwiseMax(c.head<2>() + Eigen::Vector2d::Constant(r));
  };
  std::vector<std::vector<Eigen::Vector3d>> tcp_paths(world.robots.size());
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  for (int s = -1; s < p.num_slices(); ++s) {
    p.slice_kinematics(x, s, tree, q);
    for (std::size_t r = 0; r < world.robots.size(); ++r) {
      tcp_paths[r].push_back(tree.pose(tree.frame_index(world.robots[r].tcp)).translation());
      grow(tcp_paths[r].back(), 0.0);
    }
    if (!std::binary_search(keys.begin(), keys.end(), s)) continue;
    for (const geometry::Frame& f : tree.frames()) {
      if (f.name == "table") continue;
      for (const geometry::AttachedShape& a : f.shapes) {
        grow(tree.pose(tree.frame_index(f.name)) * a.pose.translation(), a.shape->bounding_radius());
      }
    }
  }
  Eigen::Vector2d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo) + Eigen::Vector2d::Constant(0.1);
  if (!centre.allFinite()) {
    centre.setZero();
    half = Eigen::Vector2d(1.2, 0.7);
  }
  half = half.cwiseMax(Eigen::Vector2d::Constant(0.3));
  // Height : width between 2 : 5 and 3 : 2; the window grows on the short side to keep it.
  half.y() = std::max(half.y(), 0.4 * half.x());
  half.x() = std::max(half.x(), half.y() / 1.5);
  geometry::RasterConfig config;
  config.x_min = centre.x() - half.x();
  config.x_max = centre.x() + half.x();
  config.y_min = centre.y() - half.y();
  config.y_max = centre.y() + half.y();
  config.width = tile;
  config.height = static_cast<int>(std::lround(tile * half.y() / half.x()));
  config.table_z = 0.6;
  const geometry::Rasterizer raster(config);
  const int W = config.width, H = config.height, gap = 4;
  const int sheet_w = static_cast<int>(keys.size()) * (W + gap) - gap;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(sheet_w) * H, 0);

  // TCP paths over all slices, in pixel coordinates.
  std::vector<std::vector<Eigen::Vector2d>> paths(world.robots.size());
  for (std::size_t r = 0; r < world.robots.size(); ++r) {
    for (const Eigen::Vector3d& tcp : tcp_paths[r]) {
      paths[r].emplace_back((tcp.x() - config.x_min) / raster.pixel_width(),
                            (config.y_max - tcp.y()) / raster.pixel_height());
    }
  }
  geometry::RasterImage image;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    p.slice_kinematics(x, keys[k], tree, q);
    std::vector<geometry::RasterItem> items;
    for (const geometry::Frame& f : tree.frames()) {
      for (const geometry::AttachedShape& s : f.shapes) {
        if (f.name == "table") continue;  // the table top is the background
        items.push_back({f.name + "/" + s.name, s.shape, tree.pose(tree.frame_index(f.name)) * s.pose});
      }
    }
    raster.render(items, &image);
    const int x0 = static_cast<int>(k) * (W + gap);
    for (int r = 0; r < H; ++r) {
      for (int c = 0; c < W; ++c) {
        const double h = std::clamp(static_cast<double>(image.at(r, c)) / 1.0, 0.0, 1.0);
        pixels[static_cast<std::size_t>(r) * sheet_w + x0 + c] = static_cast<std::uint8_t>(40 + 170 * h);
      }
    }
    auto segment = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, std::uint8_t value) {
      const int n = 1 + static_cast<int>(2 * (b - a).norm());
      for (int j = 0; j <= n; ++j) {
        const Eigen::Vector2d pt = a + (b - a) * (static_cast<double>(j) / n);
        const int c = static_cast<int>(pt.x()), r = static_cast<int>(pt.y());
        if (c >= 0 && c < W && r >= 0 && r < H) pixels[static_cast<std::size_t>(r) * sheet_w + x0 + c] = value;
      }
    };
    for (const auto& line : paths) {
      for (std::size_t i = 1; i < line.size(); ++i) segment(line[i - 1], line[i], 255);
    }
    // Active contacts at this key: a dark cross at the PoA and a dark line along the force
    // (10 cm per newton, at least 3 pixels).
    auto pixel = [&](const Eigen::Vector3d& w) {
      return Eigen::Vector2d((w.x() - config.x_min) / raster.pixel_width(), (config.y_max - w.y()) / raster.pixel_height());
    };
    for (int c = 0; c < p.num_contacts(); ++c) {
      if (keys[k] < p.contact_first_slice(c) || keys[k] > p.contact_last_slice(c)) continue;
      const Eigen::Matrix<double, 6, 1> v = p.contact_values(x, c, keys[k]);
      const Eigen::Vector2d at = pixel(v.head<3>());
      segment(at - Eigen::Vector2d(2, 2), at + Eigen::Vector2d(2, 2), 0);
      segment(at - Eigen::Vector2d(2, -2), at + Eigen::Vector2d(2, -2), 0);
      Eigen::Vector2d dir(v[3], -v[4]);
      const double len = std::max(3.0, 0.1 * dir.norm() / raster.pixel_width());
      if (dir.norm() > 1e-12) segment(at, at + dir.normalized() * len, 0);
    }
  }
  core::write_file_atomically(path, geometry::encode_png_gray8(sheet_w, H, pixels), true);
}

}  // namespace dvr::motion
