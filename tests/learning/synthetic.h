// Synthetic scenes for the learning tests: square objects on a small top-down image, images
// rendered from the scene parameters (so datasets carry parameters only, as real ones do), and a
// small network config that trains in seconds.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/rng.h"
#include "learning/model_config.h"
#include "learning/scene_images.h"
#include "learning/training.h"

namespace dvr::learning::testing {

// A compact network for tests: the paper's 5 / 10 / 10 convolutions on 16 x 16 images, narrow
// dense layers.
inline ModelConfig small_model(int operator_keys, Variant variant = Variant::kFeasibility) {
  ModelConfig c;
  c.variant = variant;
  c.num_operator_keys = operator_keys;
  c.image.resolution = 16;
  c.image.channels = 3;
  c.encoder_width = 32;
  c.step_width = 32;
  c.hidden_size = 32;
  c.head_widths = {32};
  return c;
}

// Scene parameters: per object its square's top-left pixel (x, y); side `kSide` pixels.
constexpr int kSide = 4;

inline void paint(std::vector<float>& image, int resolution, int channel, int x0, int y0, float value) {
  for (int y = y0; y < y0 + kSide && y < resolution; ++y) {
    for (int x = x0; x < x0 + kSide && x < resolution; ++x) {
      image[(static_cast<std::size_t>(channel) * resolution + y) * resolution + x] = value;
    }
  }
}

// Objects are numbered 0..n-1; action a concerns object a / keys with operator key a % keys.
// Action image: depth of all objects (0.05 m), the action's object mask, zeros. Goal image: depth,
// object 0's mask, a fixed goal region in the bottom rows.
inline SceneImages render_squares(const std::vector<float>& parameters, const ImageSettings& settings, int keys) {
  const int n = static_cast<int>(parameters.size() / 2);
  const int r = settings.resolution;
  SceneImages images(settings, static_cast<std::size_t>(n * keys), keys);
  std::vector<float> depth(settings.floats_per_image(), 0.0f);
  for (int o = 0; o < n; ++o) {
    paint(depth, r, 0, static_cast<int>(parameters[2 * o]), static_cast<int>(parameters[2 * o + 1]), 0.05f);
  }
  for (int o = 0; o < n; ++o) {
    std::vector<float> image = depth;
    paint(image, r, 1, static_cast<int>(parameters[2 * o]), static_cast<int>(parameters[2 * o + 1]), 1.0f);
    const int index = images.add_image(image);
    for (int k = 0; k < keys; ++k) images.set_action(static_cast<logic::ActionId>(o * keys + k), k, index);
  }
  std::vector<float> goal = depth;
  paint(goal, r, 1, static_cast<int>(parameters[0]), static_cast<int>(parameters[1]), 1.0f);
  for (int y = r - 3; y < r; ++y) {
    for (int x = 0; x < r; ++x) goal[(2 * static_cast<std::size_t>(r) + y) * r + x] = 1.0f;
  }
  images.set_goal_image(std::move(goal));
  return images;
}

inline bool left_half(const std::vector<float>& parameters, int object, int resolution) {
  return parameters[2 * object] + kSide / 2.0 < resolution / 2.0;
}

// Scenes of `objects` squares; the first two objects lie in the left half, the others anywhere,
// all with a margin of one pixel from the image's middle so that "left" is unambiguous. Every
// ordered pair of distinct objects is a length-2 sequence (second operator key at random); it is
// path-feasible exactly when both objects lie in the left half: a rule only the images reveal.
// With two left objects per scene, eq. 6 makes the target of a one-action prefix 1 exactly when
// its object is left.
inline Dataset left_half_dataset(int scenes, int objects, int keys, int resolution, std::uint64_t seed) {
  Dataset d;
  d.domain = "synthetic";
  core::Rng rng(seed);
  for (int s = 0; s < scenes; ++s) {
    SceneRecord scene;
    scene.id = static_cast<std::uint64_t>(1000 + s);
    const int half = resolution / 2;
    for (int o = 0; o < objects; ++o) {
      const bool left = o < 2 || rng.bernoulli(0.5);
      // Square [x, x + side) left: its centre <= half - 1; right: centre >= half + 1.
      const long x = left ? rng.integer(0, half - 1 - kSide / 2) : rng.integer(half + 1 - kSide / 2, resolution - kSide);
      scene.parameters.push_back(static_cast<float>(x));
      scene.parameters.push_back(static_cast<float>(rng.integer(0, resolution - kSide)));
    }
    for (int a = 0; a < objects; ++a) {
      for (int b = 0; b < objects; ++b) {
        if (a == b) continue;
        EvaluatedSequence q;
        // The first action's key is fixed per object, so all pairs starting with object a share
        // that prefix (eq. 6 then sees a feasible continuation whenever a is left).
        q.actions = {static_cast<logic::ActionId>(a * keys + a % keys),
                     static_cast<logic::ActionId>(b * keys + rng.integer(0, keys - 1))};
        const bool fa = left_half(scene.parameters, a, resolution);
        const bool fb = left_half(scene.parameters, b, resolution);
        // Pose bound decides a right-hand first object; otherwise the path NLP decides.
        if (!fa) {
          q.verdicts = {Verdict::kInfeasible, Verdict::kUnknown};
          q.levels = {0, kNoLevel};
        } else {
          q.verdicts = {Verdict::kFeasible, fb ? Verdict::kFeasible : Verdict::kInfeasible};
          q.levels = {1, 2};
        }
        q.seconds = {0.01f, 0.1f};
        q.path_cost = fa && fb ? 1.0 + 0.1 * b : 0.0;
        scene.sequences.push_back(q);
      }
    }
    d.scenes.push_back(std::move(scene));
  }
  return d;
}

}  // namespace dvr::learning::testing
