// Tests of geometry/raster.h and geometry/png.h: mask areas against analytic footprints, heights,
// orientation, anti-aliasing, determinism, file output and scene errors.
#include "geometry/raster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/atomic_file.h"
#include "geometry/png.h"
#include "tests/geometry/geometry_test_util.h"
#include "tests/testing/test_paths.h"

namespace dvr::geometry {
namespace {

using testutil::yaw_pose;
constexpr double kPi = 3.14159265358979323846;

double mask_area(const RasterImage& image, std::size_t item, const Rasterizer& r) {
  double sum = 0.0;
  for (float v : image.masks[item]) sum += v;
  return sum * r.pixel_width() * r.pixel_height();
}

double perimeter(const std::vector<Eigen::Vector2d>& poly) {
  double p = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) p += (poly[(i + 1) % poly.size()] - poly[i]).norm();
  return p;
}

// Only pixels whose centre lies within half a pixel diagonal of the outline can be wrong.
double border_bound(double outline_length, const Rasterizer& r) {
  const double diag = std::hypot(r.pixel_width(), r.pixel_height());
  return outline_length * diag + kPi * diag * diag;
}

TEST(Raster, MaskAreaMatchesAnalyticFootprintWithinPixelBorder) {
  core::Rng rng(17);
  for (int resolution : {64, 256}) {
    RasterConfig config;
    config.width = config.height = resolution;
    const Rasterizer raster(config);
    for (int trial = 0; trial < 20; ++trial) {
      const auto prism = testutil::random_prism(rng, 0.15);
      const auto box = make_box({rng.uniform(0.05, 0.2), rng.uniform(0.05, 0.2), 0.1});
      const double r = rng.uniform(0.03, 0.1);
      const auto cyl = make_cylinder(r, 0.1);
      std::vector<RasterItem> items = {
          {"prism", prism, yaw_pose(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.05, rng.uniform(0, 6))},
          {"box", box, yaw_pose(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.05, rng.uniform(0, 6))},
          {"cyl", cyl, yaw_pose(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.05, 0)}};
      const RasterImage image = raster.render(items);
      const double prism_area = static_cast<const Prism&>(*prism).area();
      const auto prism_outline = prism->footprint(items[0].pose);
      EXPECT_NEAR(mask_area(image, 0, raster), prism_area, border_bound(perimeter(prism_outline), raster));
      const Eigen::Vector3d s = static_cast<const Box&>(*box).size();
      EXPECT_NEAR(mask_area(image, 1, raster), s.x() * s.y(), border_bound(2 * (s.x() + s.y()), raster));
      EXPECT_NEAR(mask_area(image, 2, raster), kPi * r * r, border_bound(2 * kPi * r, raster));
    }
  }
}

TEST(Raster, AntiAliasingBringsCoverageCloserToTheTrueArea) {
  RasterConfig sharp;
  sharp.width = sharp.height = 32;
  RasterConfig smooth = sharp;
  smooth.samples = 4;
  const double r = 0.123;
  const std::vector<RasterItem> items = {{"c", make_cylinder(r, 0.1), yaw_pose(0.011, -0.007, 0.05, 0)}};
  const Rasterizer a(sharp), b(smooth);
  const RasterImage ia = a.render(items), ib = b.render(items);
  const double truth = kPi * r * r;
  EXPECT_LT(std::abs(mask_area(ib, 0, b) - truth), std::abs(mask_area(ia, 0, a) - truth));
  bool fractional = false;
  for (float v : ib.masks[0]) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
    if (v > 0.0f && v < 1.0f) fractional = true;
  }
  EXPECT_TRUE(fractional);
  for (float v : ia.masks[0]) EXPECT_TRUE(v == 0.0f || v == 1.0f);
}

TEST(Raster, HeightsAreTopSurfacesAboveTheTable) {
  RasterConfig config;
  config.table_z = 0.7;
  const Rasterizer raster(config);
  // A 0.1-high box standing on the table, a sphere resting on it elsewhere.
  const std::vector<RasterItem> items = {{"box", make_box({0.2, 0.2, 0.1}), yaw_pose(-0.25, 0.25, 0.75, 0.3)},
                                         {"ball", make_sphere(0.1), yaw_pose(0.25, -0.25, 0.8, 0)}};
  const RasterImage image = raster.render(items);
  // Box centre (-0.25, 0.25): column 16, row 16 of 64 over [-0.5, 0.5].
  EXPECT_NEAR(image.at(16, 16), 0.1, 1e-6);
  // Ball centre (0.25, -0.25) falls on a pixel corner; the pixel centre is 1/128 m away in x and y.
  const double off = 1.0 / 128.0;
  EXPECT_NEAR(image.at(48, 48), 0.1 + std::sqrt(0.01 - 2 * off * off), 1e-6);
  EXPECT_EQ(image.at(0, 63), 0.0f);  // bare table
  // Orientation: +x is right (high column), +y is up (low row).
  EXPECT_GT(image.mask_at(0, 16, 16), 0.5f);
  EXPECT_EQ(image.mask_at(0, 48, 48), 0.0f);
  EXPECT_GT(image.mask_at(1, 48, 48), 0.5f);
}

TEST(Raster, RenderIsDeterministicAndReusesTheImage) {
  core::Rng rng(4);
  std::vector<RasterItem> items;
  for (int i = 0; i < 5; ++i) {
    items.push_back({"p" + std::to_string(i), testutil::random_prism(rng), testutil::random_pose(rng, 0.3)});
  }
  RasterConfig config;
  config.samples = 2;
  const Rasterizer raster(config);
  RasterImage a, b;
  raster.render(items, &a);
  raster.render(items, &b);
  raster.render(items, &b);  // second render into the same buffers
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.masks, b.masks);
}

TEST(Raster, PngAndRawFilesRoundTrip) {
  const std::string dir = testing::scratch_dir();
  RasterConfig config;
  config.width = 40;
  config.height = 30;
  const Rasterizer raster(config);
  const RasterImage image = raster.render({{"box", make_box({0.3, 0.2, 0.2}), yaw_pose(0, 0, 0.1, 0.2)}});
  write_depth_png(dir + "/d.png", image, 0.4);
  write_mask_png(dir + "/m.png", image, 0);
  write_depth_raw(dir + "/d.f32", image);
  write_masks_raw(dir + "/m.f32", image);
  int w = 0, h = 0;
  const auto depth_px = decode_png_gray8(core::read_file(dir + "/d.png"), &w, &h);
  EXPECT_EQ(w, 40);
  EXPECT_EQ(h, 30);
  for (std::size_t i = 0; i < depth_px.size(); ++i) {
    EXPECT_EQ(depth_px[i], static_cast<std::uint8_t>(std::lround(std::min(1.0, image.depth[i] / 0.4) * 255.0)));
  }
  const auto mask_px = decode_png_gray8(core::read_file(dir + "/m.png"), &w, &h);
  for (std::size_t i = 0; i < mask_px.size(); ++i) EXPECT_EQ(mask_px[i], image.masks[0][i] > 0.5f ? 255 : 0);
  const std::string raw = core::read_file(dir + "/d.f32");
  ASSERT_EQ(raw.size(), 40u * 30u * 4u);
  std::vector<float> back(40 * 30);
  std::memcpy(back.data(), raw.data(), raw.size());
  EXPECT_EQ(back, image.depth);
  EXPECT_EQ(core::read_file(dir + "/m.f32").size(), 40u * 30u * 4u);
  EXPECT_THROW(decode_png_gray8("not a png", &w, &h), core::InputError);
}

std::string scene_error(const std::string& yaml) {
  try {
    raster_scene_from_config(core::ConfigNode::load_string(yaml, "scene.yaml"));
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RasterScene, ReadsASceneAndRejectsBadOnesWithFileLineAndKey) {
  const RasterScene scene = raster_scene_from_config(core::ConfigNode::load_string(R"(
raster: {x: [-0.4, 0.4], y: [-0.3, 0.3], resolution: 128, samples: 2}
shapes:
  - {name: box1, shape: {type: box, size: [0.1, 0.1, 0.1]}, pose: {xyz: [0, 0, 0.05], rpy: [0, 0, 0.5]}}
  - {name: tri, shape: {type: regular_prism, sides: 3, radius: 0.05, height: 0.05}}
)", "scene.yaml"));
  EXPECT_EQ(scene.config.width, 128);
  EXPECT_EQ(scene.config.samples, 2);
  EXPECT_DOUBLE_EQ(scene.config.y_min, -0.3);
  ASSERT_EQ(scene.items.size(), 2u);
  EXPECT_NEAR(scene.items[0].pose.translation().z(), 0.05, 1e-15);

  const std::string dup = scene_error("shapes:\n  - {name: a, shape: {type: sphere, radius: 1}}\n  - {name: a, shape: {type: sphere, radius: 1}}\n");
  EXPECT_NE(dup.find("scene.yaml:3"), std::string::npos) << dup;
  EXPECT_NE(dup.find("used twice"), std::string::npos) << dup;
  const std::string bad_shape = scene_error("shapes:\n  - name: a\n    shape: {type: box, size: [1, 1]}\n");
  EXPECT_NE(bad_shape.find("shapes[0].shape.size"), std::string::npos) << bad_shape;
  const std::string region = scene_error("raster: {x: [0.5, -0.5]}\nshapes: []\n");
  EXPECT_NE(region.find("raster.x"), std::string::npos) << region;
  const std::string size = scene_error("raster: {resolution: 0}\nshapes: []\n");
  EXPECT_NE(size.find("raster.resolution"), std::string::npos) << size;
  EXPECT_NE(scene_error("shapes: [{shape: {type: sphere, radius: 1}}]\n").find("name"), std::string::npos);
  EXPECT_NE(scene_error("objects: []\n").find("objects"), std::string::npos);
}

}  // namespace
}  // namespace dvr::geometry
