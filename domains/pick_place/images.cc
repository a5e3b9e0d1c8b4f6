#include "domains/pick_place/images.h"

#include <map>

#include "core/error.h"
#include "domains/pick_place/domain.h"
#include "geometry/raster.h"

namespace dvr::domains::pick_place {

geometry::RasterItem region_item(const std::string& name, const motion::Region& region,
                                 const geometry::KinematicTree& tree) {
  geometry::RasterItem item;
  item.name = name;
  item.shape = std::make_shared<geometry::Box>(Eigen::Vector3d(2 * region.half.x(), 2 * region.half.y(), 0.001));
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  local.translation() = Eigen::Vector3d(region.center.x(), region.center.y(), 0.0005);
  item.pose = tree.pose(tree.frame_index(region.surface)) * local;
  return item;
}

learning::SceneImages render_scene_images(const planning::PlanningScene& scene, const logic::Task& task,
                                          const learning::ImageSettings& settings) {
  DVR_DEMAND(settings.channels == 3, "pick_place images have 3 channels, the model asks for " << settings.channels);
  geometry::KinematicTree tree = scene.world.world.tree;
  tree.forward(scene.world.world.home);
  const motion::Region table = motion::table_region(scene.world, 0.0);
  const geometry::RasterConfig rc = motion::table_raster_config(scene.world, settings.resolution);
  const geometry::Rasterizer raster(rc);

  // Depth and object masks: one item per movable object (all its shapes), in world order.
  std::vector<geometry::RasterItem> objects;
  std::map<std::string, std::vector<std::size_t>> items_of;  // object -> its items
  for (const std::string& o : scene.world.objects) {
    const int fi = tree.frame_index(o);
    for (const geometry::AttachedShape& s : tree.frame(fi).shapes) {
      items_of[o].push_back(objects.size());
      objects.push_back({o, s.shape, tree.pose(fi) * s.pose});
    }
  }
  const geometry::RasterImage image = raster.render(objects);
  const std::size_t n = static_cast<std::size_t>(rc.width) * rc.height;
  auto object_mask = [&](const std::string& o) {
    std::vector<float> m(n, 0.0f);
    for (std::size_t i : items_of.at(o)) {
      for (std::size_t p = 0; p < n; ++p) m[p] = std::max(m[p], image.masks[i][p]);
    }
    return m;
  };
  const Goal& goal = scene.domain_data<Goal>();
  const geometry::RasterImage regions =
      raster.render({region_item("table", table, tree), region_item("goal", scene.regions.at(goal.region), tree)});
  auto compose = [&](const std::vector<float>& a, const std::vector<float>& b) {
    std::vector<float> px;
    px.reserve(3 * n);
    px.insert(px.end(), image.depth.begin(), image.depth.end());
    px.insert(px.end(), a.begin(), a.end());
    px.insert(px.end(), b.begin(), b.end());
    return px;
  };
  const std::vector<float> zeros(n, 0.0f);
  auto render_action = [&](const logic::Task& t, logic::ActionId a) {
    const std::vector<int>& args = t.arguments(a);
    const std::string object = t.object_name(args.at(1));
    const std::string& op = t.schema(a).name;
    if (op == "place") {
      const std::string surface = t.object_name(args.at(2));
      return compose(object_mask(object), regions.masks[surface == "goal" ? 1 : 0]);
    }
    return compose(object_mask(object), zeros);
  };
  return learning::build_scene_images(task, settings, render_action,
                                      compose(object_mask(goal.object), regions.masks[1]));
}

}  // namespace dvr::domains::pick_place
