// `dvr images SCENE.yaml -o DIR [--resolution N]`: writes the learned planner's inputs of a
// planning scene as PNGs for inspection: DIR/goal.png and DIR/image_<k>.png, each the image's
// three channels side by side (depth scaled to 0.15 m = white, then the two masks), and
// DIR/index.txt naming the image and operator key of every grounded action.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "geometry/png.h"
#include "planning/scene.h"

namespace dvr::apps {
namespace {

struct ImagesArgs {
  std::string scene;
  std::string out;
  int resolution = 64;
};

std::string channels_png(const float* px, int resolution, int channels) {
  const int w = resolution * channels;
  std::vector<std::uint8_t> gray(static_cast<std::size_t>(w) * resolution);
  for (int c = 0; c < channels; ++c) {
    const float scale = c == 0 ? 255.0f / 0.15f : 255.0f;  // depth: 15 cm is white
    for (int y = 0; y < resolution; ++y) {
      for (int x = 0; x < resolution; ++x) {
        const float v = px[(static_cast<std::size_t>(c) * resolution + y) * resolution + x] * scale;
        gray[static_cast<std::size_t>(y) * w + c * resolution + x] = static_cast<std::uint8_t>(std::clamp(v, 0.0f, 255.0f));
      }
    }
  }
  return geometry::encode_png_gray8(w, resolution, gray);
}

int run(const ImagesArgs& a) {
  const planning::PlanningScene scene = planning::load_planning_scene(a.scene);
  const logic::Task task = scene.domain->make_task(scene);
  learning::ImageSettings settings;
  settings.resolution = a.resolution;
  const learning::SceneImages images = scene.domain->scene_images(scene, task, settings);
  std::filesystem::create_directories(a.out);
  const std::filesystem::path dir(a.out);
  for (std::size_t k = 0; k < images.num_images(); ++k) {
    core::write_file_atomically((dir / ("image_" + std::to_string(k) + ".png")).string(),
                                channels_png(images.image(static_cast<int>(k)), a.resolution, settings.channels), true);
  }
  core::write_file_atomically((dir / "goal.png").string(),
                              channels_png(images.goal_image().data(), a.resolution, settings.channels), true);
  std::ostringstream index;
  index << "# action\timage\toperator key\n";
  for (logic::ActionId act = 0; act < task.num_actions(); ++act) {
    index << task.action_name(act) << "\timage_" << images.image_of(act) << ".png\t"
          << task.operator_key_name(images.operator_key(act)) << '\n';
  }
  core::write_file_atomically((dir / "index.txt").string(), index.str());
  std::cout << scene.name << ": " << images.num_images() << " action-object images for " << task.num_actions()
            << " actions, and the goal image -> " << a.out << '\n';
  return 0;
}

void add_images(CLI::App& root, CommandContext& context) {
  auto a = std::make_shared<ImagesArgs>();
  CLI::App* images = root.add_subcommand("images", "write a scene's network input images as PNGs");
  images->add_option("scene", a->scene, "planning scene file")->required()->check(CLI::ExistingFile);
  images->add_option("-o,--output", a->out, "output folder")->required();
  images->add_option("--resolution", a->resolution, "pixels per side")->check(CLI::Range(8, 512));
  images->callback([a, &context] { context.exit_code = run(*a); });
}

}  // namespace
DVR_REGISTER_COMMAND(add_images);
}  // namespace dvr::apps
