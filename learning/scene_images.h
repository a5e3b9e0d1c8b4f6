// What a domain's image encoder hands to the network: per grounded action an action-object image
// and an operator key, and one goal image, all rendered from the initial scene. Torch-free (plain
// floats) so that domains/ can fill it without libtorch.
//
// Layout of every image: `channels` x H x W floats, channel-major then row-major
// (index = (c * H + y) * W + x), H = W = resolution, y = 0 the first row. Channels:
//   action-object image: 0 depth (height above the table, meters), 1 mask of the action's object
//                        (0 / 1), 2 mask of its second object argument (place surface / region,
//                        or the pushed face; zeros when there is none);
//   goal image:          0 depth, 1 mask of the target object, 2 mask of the goal region (or the
//                        object's footprint at its goal pose).
// The encoders in learning/ treat the channels alike; the meaning is the domain's contract.
//
// Actions whose object-part arguments agree (e.g. "(grasp left b1 m1)" and "(grasp right b1 m3)")
// see the same image, so images are stored once and indexed per action: the encoding cost then
// scales with the number of distinct images, not with the number of actions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "logic/task.h"

namespace dvr::learning {

struct ImageSettings {
  int resolution = 64;  // H = W, pixels
  int channels = 3;     // per image (action-object and goal images alike)

  std::size_t floats_per_image() const {
    return static_cast<std::size_t>(channels) * resolution * resolution;
  }
  bool operator==(const ImageSettings& o) const { return resolution == o.resolution && channels == o.channels; }
  bool operator!=(const ImageSettings& o) const { return !(*this == o); }
};

class SceneImages {
 public:
  SceneImages() = default;
  // An empty set for `num_actions` actions (every action still unassigned) and `num_operator_keys`
  // one-hot positions (logic::Task::num_operator_keys()).
  SceneImages(ImageSettings settings, std::size_t num_actions, int num_operator_keys);

  const ImageSettings& settings() const { return settings_; }
  std::size_t num_actions() const { return image_of_action_.size(); }
  int num_operator_keys() const { return num_operator_keys_; }
  std::size_t num_images() const { return num_images_; }  // distinct action-object images

  // Appends a distinct action-object image (floats_per_image() floats); returns its index.
  int add_image(const std::vector<float>& pixels);
  // Assigns image `image` (from add_image) and operator key to an action.
  void set_action(logic::ActionId action, int operator_key, int image);
  void set_goal_image(std::vector<float> pixels);

  bool action_assigned(logic::ActionId action) const { return image_of_action_.at(action) >= 0; }
  int image_of(logic::ActionId action) const { return image_of_action_.at(action); }
  int operator_key(logic::ActionId action) const { return operator_key_.at(action); }
  // Pointer to the floats_per_image() floats of distinct image `image`.
  const float* image(int image) const;
  const std::vector<float>& image_pixels() const { return pixels_; }  // all distinct images, stacked
  const std::vector<float>& goal_image() const { return goal_; }
  bool has_goal_image() const { return !goal_.empty(); }

  // Throws core::Error unless every action has an image and a key, sizes agree, and (when given)
  // the task has as many actions and operator keys. `need_goal`: the goal image must be set.
  void validate(const logic::Task* task, bool need_goal) const;

  std::size_t memory_bytes() const { return (pixels_.size() + goal_.size()) * sizeof(float); }

 private:
  ImageSettings settings_;
  int num_operator_keys_ = 0;
  std::size_t num_images_ = 0;
  std::vector<float> pixels_;
  std::vector<int> image_of_action_;
  std::vector<int> operator_key_;
  std::vector<float> goal_;
};

// The key under which actions share an image: their object-part argument names, space separated
// ("b1 table"). Two actions get the same image exactly when their keys are equal.
std::string object_part_key(const logic::Task& task, logic::ActionId action);

// Builds the images of one scene for `task`: `render_action(task, action)` is called once per
// distinct object-part key (with the first action of that key) and must return
// floats_per_image() floats; `goal` is the goal image (empty for a goal-independent model).
// Operator keys come from task.operator_key(). Throws core::Error on a wrong image size.
using ActionImageRenderer = std::function<std::vector<float>(const logic::Task& task, logic::ActionId action)>;
SceneImages build_scene_images(const logic::Task& task, const ImageSettings& settings,
                               const ActionImageRenderer& render_action, std::vector<float> goal);

}  // namespace dvr::learning
