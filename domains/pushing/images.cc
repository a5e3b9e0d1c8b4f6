#include "domains/pushing/images.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "geometry/raster.h"

namespace dvr::domains::pushing {

std::vector<geometry::RasterItem> target_at_goal(const geometry::KinematicTree& tree, const std::string& table,
                                                const std::string& target, const Eigen::Vector3d& goal) {
  const Eigen::Isometry3d table_pose = tree.pose(tree.frame_index(table));
  const int ti = tree.frame_index(target);
  const Eigen::Isometry3d start = tree.pose(ti);
  const Eigen::Matrix3d rel = table_pose.linear().transpose() * start.linear();
  Eigen::Isometry3d at_goal = Eigen::Isometry3d::Identity();
  at_goal.translation() = table_pose * Eigen::Vector3d(goal.x(), goal.y(), (table_pose.inverse() * start.translation()).z());
  at_goal.linear() = table_pose.linear() * Eigen::AngleAxisd(goal.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                     Eigen::AngleAxisd(-std::atan2(rel(1, 0), rel(0, 0)), Eigen::Vector3d::UnitZ()).toRotationMatrix() * rel;
  std::vector<geometry::RasterItem> items;
  for (const geometry::AttachedShape& s : tree.frame(ti).shapes) items.push_back({target, s.shape, at_goal * s.pose});
  return items;
}

learning::SceneImages render_scene_images(const planning::PlanningScene& scene, const logic::Task& task,
                                          const learning::ImageSettings& settings, const std::string& tool,
                                          const std::string& target, const Eigen::Vector3d& goal) {
  DVR_DEMAND(settings.channels == 3, "pushing images have 3 channels, the model asks for " << settings.channels);
  geometry::KinematicTree tree = scene.world.world.tree;
  tree.forward(scene.world.world.home);
  const geometry::RasterConfig rc = motion::table_raster_config(scene.world, settings.resolution);
  const geometry::Rasterizer raster(rc);

  // One item per shape of every object; the tool's parts count as the tool.
  std::vector<geometry::RasterItem> items;
  std::map<std::string, std::vector<std::size_t>> items_of;
  for (const std::string& o : scene.world.objects) {
    const int fi = tree.frame_index(o);
    const std::string owner = tree.is_ancestor(tree.frame_index(tool), fi) ? tool : o;
    for (const geometry::AttachedShape& s : tree.frame(fi).shapes) {
      items_of[owner].push_back(items.size());
      items.push_back({o, s.shape, tree.pose(fi) * s.pose});
    }
  }
  const geometry::RasterImage image = raster.render(items);
  const std::size_t n = static_cast<std::size_t>(rc.width) * rc.height;
  auto mask_of = [&](const geometry::RasterImage& img, const std::vector<std::size_t>& which) {
    std::vector<float> m(n, 0.0f);
    for (std::size_t i : which) {
      for (std::size_t p = 0; p < n; ++p) m[p] = std::max(m[p], img.masks[i][p]);
    }
    return m;
  };
  auto compose = [&](const std::vector<float>& a, const std::vector<float>& b) {
    std::vector<float> px;
    px.reserve(3 * n);
    px.insert(px.end(), image.depth.begin(), image.depth.end());
    px.insert(px.end(), a.begin(), a.end());
    px.insert(px.end(), b.begin(), b.end());
    return px;
  };
  // Face K of object O: a thin box along the face's edge, two pixels across, as tall as O.
  const double strip = 2.0 * std::max(raster.pixel_width(), raster.pixel_height());
  auto face_mask = [&](const std::string& object, int face) {
    const int fi = tree.frame_index(object);
    const geometry::AttachedShape& s = tree.frame(fi).shapes.front();
    const std::vector<geometry::SideFace> faces = s.shape->side_faces();
    DVR_DEMAND(face >= 0 && face < static_cast<int>(faces.size()), object << " has no face " << face);
    const geometry::SideFace& f = faces[static_cast<std::size_t>(face)];
    const Eigen::Vector2d edge = f.b - f.a, mid = 0.5 * (f.a + f.b);
    geometry::RasterItem item;
    item.name = object + "_face";
    item.shape = std::make_shared<geometry::Box>(Eigen::Vector3d(edge.norm(), strip, s.shape->height()));
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = Eigen::Vector3d(mid.x(), mid.y(), 0.0);
    local.linear() = Eigen::AngleAxisd(std::atan2(edge.y(), edge.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    item.pose = tree.pose(fi) * s.pose * local;
    return raster.render({item}).masks[0];
  };
  const std::vector<float> zeros(n, 0.0f);
  auto render_action = [&](const logic::Task& t, logic::ActionId a) {
    const std::vector<int>& args = t.arguments(a);
    const std::string& op = t.schema(a).name;
    if (op == "grasp") return compose(mask_of(image, items_of.at(tool)), zeros);
    if (op == "push") {
      const std::string object = t.object_name(args.at(1));
      const std::string face = t.object_name(args.at(2));
      const int k = std::stoi(face.substr(object.size() + 2)) - 1;  // "<object>_f<k>"
      return compose(mask_of(image, items_of.at(object)), face_mask(object, k));
    }
    return compose(mask_of(image, items_of.at(t.object_name(args.at(0)))), zeros);
  };
  // The target's footprint at the goal pose.
  const std::vector<geometry::RasterItem> ghost = target_at_goal(tree, scene.world.table, target, goal);
  std::vector<std::size_t> all(ghost.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return learning::build_scene_images(task, settings, render_action,
                                      compose(mask_of(image, items_of.at(target)), mask_of(raster.render(ghost), all)));
}

}  // namespace dvr::domains::pushing
