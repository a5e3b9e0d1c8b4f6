// Orthographic top-down rasterizer: renders posed shapes over a rectangular table region into a
// height image (meters above the table plane, 0 = bare table) and one coverage mask per shape.
// Image row 0 is the +y edge of the region, column 0 the -x edge (x right, y up, as seen from
// above). Deterministic (no randomness, fixed sample pattern); the render itself allocates
// nothing once the output image has the right size. Input of the learned planner.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "geometry/shape.h"

namespace dvr::geometry {

struct RasterConfig {
  double x_min = -0.5, x_max = 0.5;  // table region, world meters
  double y_min = -0.5, y_max = 0.5;
  int width = 64, height = 64;       // pixels (columns along x, rows along y)
  double table_z = 0.0;              // heights are measured from this plane
  int samples = 1;                   // anti-aliasing: samples x samples per pixel (1 = off)

  // Throws core::InputError when the region is empty or sizes are out of range (1..4096 pixels,
  // 1..8 samples).
  void validate(const core::InputLocation& where = {}) const;
  // Reads {x: [min, max], y: [min, max], width, height (or resolution: N for both),
  // table_z, samples}; every key optional.
  static RasterConfig from_config(const core::ConfigNode& node);
};

struct RasterItem {
  std::string name;
  ShapePtr shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

struct RasterImage {
  int width = 0, height = 0;
  std::vector<float> depth;               // height * width, row-major
  std::vector<std::vector<float>> masks;  // per item, coverage in [0, 1] (0 or 1 without AA)
  float at(int row, int col) const { return depth[static_cast<std::size_t>(row) * width + col]; }
  float mask_at(std::size_t item, int row, int col) const {
    return masks[item][static_cast<std::size_t>(row) * width + col];
  }
  std::vector<float> samples;  // scratch of the renderer (per-sample heights with anti-aliasing)
};

class Rasterizer {
 public:
  explicit Rasterizer(RasterConfig config);  // validates (throws core::InputError)
  const RasterConfig& config() const { return config_; }
  // Renders into `out`, reusing its buffers. Shapes below the table plane do not raise the
  // height; their masks still show where they are seen from above.
  void render(const std::vector<RasterItem>& items, RasterImage* out) const;
  RasterImage render(const std::vector<RasterItem>& items) const;
  double pixel_width() const { return (config_.x_max - config_.x_min) / config_.width; }
  double pixel_height() const { return (config_.y_max - config_.y_min) / config_.height; }

 private:
  RasterConfig config_;
};

// A scene to render: {raster: {...RasterConfig keys...}, shapes: [{name, shape: {...}, pose: {...}}]}.
struct RasterScene {
  RasterConfig config;
  std::vector<RasterItem> items;
};
// Reads and checks a whole scene (names unique and non-empty, shapes valid, poses valid);
// throws core::InputError naming file, line and key.
RasterScene raster_scene_from_config(const core::ConfigNode& root);

// Output helpers (files are written atomically).
// Height image as 8-bit grayscale PNG, `max_height` (m) mapped to 255.
void write_depth_png(const std::string& path, const RasterImage& image, double max_height);
// One mask as 8-bit grayscale PNG (coverage 1 -> 255).
void write_mask_png(const std::string& path, const RasterImage& image, std::size_t item);
// Raw little-endian float32, row-major: the height image, or all masks stacked [item][row][col].
void write_depth_raw(const std::string& path, const RasterImage& image);
void write_masks_raw(const std::string& path, const RasterImage& image);

}  // namespace dvr::geometry
