// `dvr render SCENE.yaml -o out.png`: the top-down height image of a scene of posed shapes, one
// mask PNG per shape (out_mask_<name>.png), raw float32 arrays (out.depth.f32, out.masks.f32)
// and a JSON sidecar (out.json) describing them. The whole scene is checked before any file is
// written, so a bad scene leaves nothing behind.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "core/config.h"
#include "geometry/raster.h"

namespace dvr::apps {
namespace {

struct RenderOptions {
  std::string scene;
  std::string output = "render.png";
  int resolution = 0;  // 0 = from the scene file
  int samples = 0;
  double max_height = 0.3;
};

std::string stem_of(const std::string& path) {
  const std::string ext = ".png";
  if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0) {
    return path.substr(0, path.size() - ext.size());
  }
  return path;
}

void run_render(const RenderOptions& o) {
  const core::ConfigNode root = core::ConfigNode::load_file(o.scene);
  geometry::RasterScene scene = geometry::raster_scene_from_config(root);
  if (o.resolution > 0) scene.config.width = scene.config.height = o.resolution;
  if (o.samples > 0) scene.config.samples = o.samples;
  if (!(o.max_height > 0.0)) throw core::InputError({"", 0, 0, "--max-height"}, "expected a positive height");
  const geometry::Rasterizer rasterizer(scene.config);
  const geometry::RasterImage image = rasterizer.render(scene.items);

  const std::string stem = stem_of(o.output);
  geometry::write_depth_png(o.output, image, o.max_height);
  nlohmann::json meta;
  meta["scene"] = o.scene;
  meta["width"] = image.width;
  meta["height"] = image.height;
  meta["x"] = {scene.config.x_min, scene.config.x_max};
  meta["y"] = {scene.config.y_min, scene.config.y_max};
  meta["table_z"] = scene.config.table_z;
  meta["samples"] = scene.config.samples;
  meta["depth_png"] = o.output;
  meta["depth_png_max_height"] = o.max_height;
  meta["depth_raw"] = stem + ".depth.f32";
  meta["masks_raw"] = stem + ".masks.f32";
  meta["layout"] = "float32 little-endian, row-major, row 0 = +y edge, column 0 = -x edge; masks [shape][row][col]";
  meta["shapes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < scene.items.size(); ++i) {
    const std::string mask_path = stem + "_mask_" + scene.items[i].name + ".png";
    geometry::write_mask_png(mask_path, image, i);
    meta["shapes"].push_back({{"name", scene.items[i].name}, {"type", scene.items[i].shape->type()}, {"mask_png", mask_path}});
  }
  geometry::write_depth_raw(stem + ".depth.f32", image);
  geometry::write_masks_raw(stem + ".masks.f32", image);
  core::write_file_atomically(stem + ".json", meta.dump(2) + "\n");
  std::cout << "wrote " << o.output << " (" << image.width << " x " << image.height << ", "
            << scene.items.size() << " shapes) and masks, raw arrays, " << stem << ".json\n";
}

void add_render(CLI::App& root, CommandContext& context) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* cmd = root.add_subcommand("render", "Render the top-down height image and masks of a scene");
  cmd->add_option("scene", options->scene, "scene YAML: {raster: {...}, shapes: [{name, shape, pose}]}")->required();
  cmd->add_option("-o,--output", options->output, "output depth PNG; masks and raw arrays go next to it");
  cmd->add_option("--resolution", options->resolution, "override the image size (pixels per side)");
  cmd->add_option("--samples", options->samples, "override anti-aliasing samples per pixel side");
  cmd->add_option("--max-height", options->max_height, "height (m) shown as white in the depth PNG");
  cmd->callback([options, &context] {
    run_render(*options);
    context.exit_code = 0;
  });
}

}  // namespace
DVR_REGISTER_COMMAND(add_render);
}  // namespace dvr::apps
