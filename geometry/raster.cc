// Top-down rasterizer: one vertical ray per sample, cast only over each shape's world bounds.
#include "geometry/raster.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <set>

#include "core/atomic_file.h"
#include "geometry/png.h"

namespace dvr::geometry {
namespace {

core::InputLocation child_location(const core::ConfigNode& node, const std::string& key) {
  auto child = node.find(key);
  return child ? child->location() : node.location();
}

}  // namespace

void RasterConfig::validate(const core::InputLocation& where) const {
  auto fail = [&](const std::string& what) { throw core::InputError(where, what); };
  if (!(std::isfinite(x_min) && std::isfinite(x_max) && x_max > x_min)) {
    fail(core::expected_got("an x range [min, max] with min < max",
                            "[" + std::to_string(x_min) + ", " + std::to_string(x_max) + "]"));
  }
  if (!(std::isfinite(y_min) && std::isfinite(y_max) && y_max > y_min)) {
    fail(core::expected_got("a y range [min, max] with min < max",
                            "[" + std::to_string(y_min) + ", " + std::to_string(y_max) + "]"));
  }
  if (width < 1 || width > 4096 || height < 1 || height > 4096) {
    fail(core::expected_got("an image size of 1..4096 pixels", std::to_string(width) + " x " + std::to_string(height)));
  }
  if (samples < 1 || samples > 8) fail(core::expected_got("samples in 1..8", std::to_string(samples)));
  if (!std::isfinite(table_z)) fail("table_z must be finite");
}

RasterConfig RasterConfig::from_config(const core::ConfigNode& node) {
  node.require_only_keys({"x", "y", "width", "height", "resolution", "table_z", "samples"});
  RasterConfig c;
  if (auto x = node.find("x")) {
    const auto v = x->as_vector<double>(2);
    c.x_min = v[0], c.x_max = v[1];
    if (!(v[1] > v[0])) {
      x->fail(core::expected_got("[min, max] with min < max", "[" + x->items()[0].scalar_text() + ", " + x->items()[1].scalar_text() + "]"));
    }
  }
  if (auto y = node.find("y")) {
    const auto v = y->as_vector<double>(2);
    c.y_min = v[0], c.y_max = v[1];
    if (!(v[1] > v[0])) {
      y->fail(core::expected_got("[min, max] with min < max", "[" + y->items()[0].scalar_text() + ", " + y->items()[1].scalar_text() + "]"));
    }
  }
  if (node.has("resolution")) {
    if (node.has("width") || node.has("height")) node["resolution"].fail("give either resolution or width/height");
    c.width = c.height = node.get<int>("resolution");
  }
  c.width = node.get<int>("width", c.width);
  c.height = node.get<int>("height", c.height);
  c.table_z = node.get<double>("table_z", c.table_z);
  c.samples = node.get<int>("samples", c.samples);
  const char* size_key = node.has("resolution") ? "resolution" : (node.has("width") ? "width" : "height");
  if (c.width < 1 || c.width > 4096 || c.height < 1 || c.height > 4096) {
    throw core::InputError(child_location(node, size_key),
                           core::expected_got("an image size of 1..4096 pixels",
                                              std::to_string(c.width) + " x " + std::to_string(c.height)));
  }
  if (c.samples < 1 || c.samples > 8) {
    node["samples"].fail(core::expected_got("samples in 1..8", std::to_string(c.samples)));
  }
  c.validate(node.location());
  return c;
}

Rasterizer::Rasterizer(RasterConfig config) : config_(config) { config_.validate(); }

RasterImage Rasterizer::render(const std::vector<RasterItem>& items) const {
  RasterImage image;
  render(items, &image);
  return image;
}

void Rasterizer::render(const std::vector<RasterItem>& items, RasterImage* out) const {
  const int w = config_.width, h = config_.height, k = config_.samples;
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  out->width = w;
  out->height = h;
  out->depth.assign(pixels, 0.0f);
  out->masks.resize(items.size());
  for (auto& m : out->masks) m.assign(pixels, 0.0f);
  // Per-sample heights: a sample grid of (w k) x (h k); with k = 1 it is the image itself.
  const int sw = w * k, sh = h * k;
  float* heights = out->depth.data();
  if (k > 1) {
    out->samples.assign(static_cast<std::size_t>(sw) * sh, 0.0f);
    heights = out->samples.data();
  }
  const double dx = (config_.x_max - config_.x_min) / sw, dy = (config_.y_max - config_.y_min) / sh;
  const float inv_samples = 1.0f / static_cast<float>(k * k);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const RasterItem& item = items[i];
    DVR_DEMAND(item.shape != nullptr, "raster item '" << item.name << "' has no shape");
    const Aabb box = item.shape->aabb(item.pose);
    // Sample columns / rows whose centres may fall inside the bounds.
    const int c0 = std::max(0, static_cast<int>(std::floor((box.lo.x() - config_.x_min) / dx - 0.5)));
    const int c1 = std::min(sw - 1, static_cast<int>(std::ceil((box.hi.x() - config_.x_min) / dx - 0.5)));
    const int r0 = std::max(0, static_cast<int>(std::floor((config_.y_max - box.hi.y()) / dy - 0.5)));
    const int r1 = std::min(sh - 1, static_cast<int>(std::ceil((config_.y_max - box.lo.y()) / dy - 0.5)));
    if (c0 > c1 || r0 > r1) continue;
    const Eigen::Isometry3d inv = item.pose.inverse();
    const double top = box.hi.z() + 1.0;
    const Eigen::Vector3d dir = inv.linear() * Eigen::Vector3d(0.0, 0.0, -1.0);
    float* mask = out->masks[i].data();
    for (int r = r0; r <= r1; ++r) {
      const double y = config_.y_max - (r + 0.5) * dy;
      for (int c = c0; c <= c1; ++c) {
        const double x = config_.x_min + (c + 0.5) * dx;
        double t_in, t_out;
        if (!item.shape->intersect_line(inv * Eigen::Vector3d(x, y, top), dir, &t_in, &t_out)) continue;
        const std::size_t pixel = static_cast<std::size_t>(r / k) * w + (c / k);
        mask[pixel] += inv_samples;
        const float z = static_cast<float>(top - t_in - config_.table_z);
        float& cell = heights[static_cast<std::size_t>(r) * sw + c];
        cell = std::max(cell, z);
      }
    }
  }
  if (k > 1) {
    for (int r = 0; r < sh; ++r) {
      for (int c = 0; c < sw; ++c) {
        out->depth[static_cast<std::size_t>(r / k) * w + (c / k)] += heights[static_cast<std::size_t>(r) * sw + c] * inv_samples;
      }
    }
  }
  // Sums of 1/k^2 can land a hair above 1.
  for (auto& m : out->masks) {
    for (auto& v : m) v = std::min(v, 1.0f);
  }
}

RasterScene raster_scene_from_config(const core::ConfigNode& root) {
  root.require_only_keys({"raster", "shapes"});
  RasterScene scene;
  if (auto raster = root.find("raster")) scene.config = RasterConfig::from_config(*raster);
  const core::ConfigNode shapes = root["shapes"];
  std::set<std::string> names;
  for (const auto& entry : shapes.items()) {
    entry.require_only_keys({"name", "shape", "pose"});
    RasterItem item;
    const core::ConfigNode name = entry["name"];
    item.name = name.as<std::string>();
    if (item.name.empty()) name.fail("expected a non-empty name");
    for (char ch : item.name) {
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-')) {
        name.fail(core::expected_got("a name of letters, digits, '_' and '-'", "\"" + item.name + "\""));
      }
    }
    if (!names.insert(item.name).second) name.fail("shape name \"" + item.name + "\" used twice");
    item.shape = shape_from_config(entry["shape"]);
    if (auto pose = entry.find("pose")) item.pose = pose_from_config(*pose);
    scene.items.push_back(std::move(item));
  }
  return scene;
}

namespace {
std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

void write_floats(const std::string& path, const float* data, std::size_t count) {
  std::string bytes(count * sizeof(float), '\0');
  // Raw little-endian float32: this machine's layout on x86-64 / aarch64.
  std::memcpy(bytes.data(), data, bytes.size());
  core::write_file_atomically(path, bytes, true);
}
}  // namespace

void write_depth_png(const std::string& path, const RasterImage& image, double max_height) {
  DVR_DEMAND(max_height > 0.0, "max_height = " << max_height);
  std::vector<std::uint8_t> px(image.depth.size());
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = to_byte(image.depth[i] / max_height);
  core::write_file_atomically(path, encode_png_gray8(image.width, image.height, px), true);
}

void write_mask_png(const std::string& path, const RasterImage& image, std::size_t item) {
  DVR_DEMAND(item < image.masks.size(), "mask " << item << " of " << image.masks.size());
  std::vector<std::uint8_t> px(image.masks[item].size());
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = to_byte(image.masks[item][i]);
  core::write_file_atomically(path, encode_png_gray8(image.width, image.height, px), true);
}

void write_depth_raw(const std::string& path, const RasterImage& image) {
  write_floats(path, image.depth.data(), image.depth.size());
}

void write_masks_raw(const std::string& path, const RasterImage& image) {
  std::vector<float> all;
  all.reserve(image.masks.size() * image.depth.size());
  for (const auto& m : image.masks) all.insert(all.end(), m.begin(), m.end());
  write_floats(path, all.data(), all.size());
}

}  // namespace dvr::geometry
