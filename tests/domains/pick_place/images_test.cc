// The pick_place image encoder: channel contents against the scene's geometry (heights, object
// and region footprints at known pixels), image sharing by object part, and operator keys.
#include "domains/pick_place/images.h"

#include <gtest/gtest.h>

#include <cmath>

#include "domains/pick_place/domain.h"
#include "tests/testing/test_paths.h"

namespace dvr::domains::pick_place {
namespace {

// Pixel (row, col) of table point (x, y) in table coordinates; the images cover the table top
// (2.3 x 1.24 m, centred), row 0 at +y, column 0 at -x.
std::pair<int, int> pixel(double x, double y, int n) {
  const int col = static_cast<int>(std::floor((x + 1.15) / 2.3 * n));
  const int row = static_cast<int>(std::floor((0.62 - y) / 1.24 * n));
  return {row, col};
}

float at(const float* image, int channel, std::pair<int, int> p, int n) {
  return image[(static_cast<std::size_t>(channel) * n + p.first) * n + p.second];
}

TEST(PickPlaceImages, ChannelsShowHeightsObjectsAndRegions) {
  const planning::PlanningScene s =
      planning::load_planning_scene(dvr::testing::source_dir() + "/domains/pick_place/scenes/direct.yaml");
  const logic::Task task = s.domain->make_task(s);
  learning::ImageSettings settings;
  settings.resolution = 64;
  const learning::SceneImages images = render_scene_images(s, task, settings);
  // 2 arms x 4 modes grasps + 2 arms x 2 surfaces places; distinct object parts: "b1",
  // "b1 table", "b1 goal".
  ASSERT_EQ(images.num_actions(), 12u);
  EXPECT_EQ(images.num_images(), 3u);
  const int n = 64;
  const auto box = pixel(0.7, 0.0, n), goal = pixel(0.45, 0.3, n), corner = pixel(-1.1, -0.55, n);
  const logic::ActionId grasp = task.find_action("(grasp right b1 m1)");
  const logic::ActionId place_goal = task.find_action("(place left b1 goal)");
  const logic::ActionId place_table = task.find_action("(place right b1 table)");
  EXPECT_EQ(images.image_of(grasp), images.image_of(task.find_action("(grasp left b1 m4)")));
  EXPECT_NE(images.image_of(grasp), images.image_of(place_goal));
  EXPECT_EQ(images.operator_key(grasp), task.operator_key(grasp));

  const float* g = images.image(images.image_of(grasp));
  EXPECT_NEAR(at(g, 0, box, n), 0.08f, 1e-4);  // the box is 8 cm high
  EXPECT_FLOAT_EQ(at(g, 0, corner, n), 0.0f);  // bare table
  EXPECT_FLOAT_EQ(at(g, 1, box, n), 1.0f);
  EXPECT_FLOAT_EQ(at(g, 1, goal, n), 0.0f);
  float second = 0;
  for (int i = 0; i < n * n; ++i) second += g[2 * n * n + i];
  EXPECT_FLOAT_EQ(second, 0.0f);  // a grasp has no second argument
  const float* pg = images.image(images.image_of(place_goal));
  EXPECT_FLOAT_EQ(at(pg, 2, goal, n), 1.0f);
  EXPECT_FLOAT_EQ(at(pg, 2, box, n), 0.0f);
  const float* pt = images.image(images.image_of(place_table));
  EXPECT_FLOAT_EQ(at(pt, 2, corner, n), 1.0f);  // the table region covers the whole top
  // The box's mask covers about its footprint: 5 x 5 cm over pixels of 2.3 / 64 x 1.24 / 64 m.
  float area = 0;
  for (int i = 0; i < n * n; ++i) area += g[n * n + i];
  EXPECT_NEAR(area * (2.3 / n) * (1.24 / n), 0.05 * 0.05, 0.0025);
  const std::vector<float>& goal_image = images.goal_image();
  EXPECT_FLOAT_EQ(at(goal_image.data(), 1, box, n), 1.0f);
  EXPECT_FLOAT_EQ(at(goal_image.data(), 2, goal, n), 1.0f);
  EXPECT_FLOAT_EQ(at(goal_image.data(), 2, corner, n), 0.0f);
}

}  // namespace
}  // namespace dvr::domains::pick_place
