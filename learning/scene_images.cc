#include "learning/scene_images.h"

#include <unordered_map>

#include "core/error.h"

namespace dvr::learning {

SceneImages::SceneImages(ImageSettings settings, std::size_t num_actions, int num_operator_keys)
    : settings_(settings),
      num_operator_keys_(num_operator_keys),
      image_of_action_(num_actions, -1),
      operator_key_(num_actions, -1) {
  DVR_DEMAND(settings.resolution > 0 && settings.channels > 0,
             "image settings " << settings.resolution << " px, " << settings.channels << " channels");
  DVR_DEMAND(num_operator_keys > 0, "num_operator_keys = " << num_operator_keys);
}

int SceneImages::add_image(const std::vector<float>& pixels) {
  if (pixels.size() != settings_.floats_per_image()) {
    throw core::Error("scene images: an action image has " + std::to_string(pixels.size()) + " floats, expected " +
                      std::to_string(settings_.floats_per_image()) + " (" + std::to_string(settings_.channels) +
                      " x " + std::to_string(settings_.resolution) + " x " + std::to_string(settings_.resolution) +
                      ")");
  }
  pixels_.insert(pixels_.end(), pixels.begin(), pixels.end());
  return static_cast<int>(num_images_++);
}

void SceneImages::set_action(logic::ActionId action, int operator_key, int image) {
  DVR_DEMAND(action < image_of_action_.size(), "action " << action << " of " << image_of_action_.size());
  DVR_DEMAND(image >= 0 && static_cast<std::size_t>(image) < num_images_, "image " << image << " of " << num_images_);
  DVR_DEMAND(operator_key >= 0 && operator_key < num_operator_keys_,
             "operator key " << operator_key << " of " << num_operator_keys_);
  image_of_action_[action] = image;
  operator_key_[action] = operator_key;
}

void SceneImages::set_goal_image(std::vector<float> pixels) {
  if (pixels.size() != settings_.floats_per_image()) {
    throw core::Error("scene images: the goal image has " + std::to_string(pixels.size()) + " floats, expected " +
                      std::to_string(settings_.floats_per_image()));
  }
  goal_ = std::move(pixels);
}

const float* SceneImages::image(int image) const {
  DVR_DEMAND(image >= 0 && static_cast<std::size_t>(image) < num_images_, "image " << image << " of " << num_images_);
  return pixels_.data() + static_cast<std::size_t>(image) * settings_.floats_per_image();
}

void SceneImages::validate(const logic::Task* task, bool need_goal) const {
  if (image_of_action_.empty()) throw core::Error("scene images: no actions");
  for (std::size_t a = 0; a < image_of_action_.size(); ++a) {
    if (image_of_action_[a] < 0) {
      throw core::Error("scene images: action " + std::to_string(a) +
                        (task ? " " + task->action_name(static_cast<logic::ActionId>(a)) : std::string()) +
                        " has no image");
    }
  }
  if (need_goal && goal_.empty()) throw core::Error("scene images: no goal image (the model needs one)");
  if (task) {
    if (task->num_actions() != image_of_action_.size()) {
      throw core::Error("scene images: " + std::to_string(image_of_action_.size()) + " actions, the task has " +
                        std::to_string(task->num_actions()));
    }
    if (task->num_operator_keys() != num_operator_keys_) {
      throw core::Error("scene images: " + std::to_string(num_operator_keys_) + " operator keys, the task has " +
                        std::to_string(task->num_operator_keys()));
    }
  }
}

std::string object_part_key(const logic::Task& task, logic::ActionId action) {
  std::string key;
  for (const std::string& name : task.object_part(action)) key += (key.empty() ? "" : " ") + name;
  return key;
}

SceneImages build_scene_images(const logic::Task& task, const ImageSettings& settings,
                               const ActionImageRenderer& render_action, std::vector<float> goal) {
  SceneImages images(settings, task.num_actions(), task.num_operator_keys());
  std::unordered_map<std::string, int> image_of_key;
  for (logic::ActionId a = 0; a < task.num_actions(); ++a) {
    const std::string key = object_part_key(task, a);
    auto it = image_of_key.find(key);
    if (it == image_of_key.end()) it = image_of_key.emplace(key, images.add_image(render_action(task, a))).first;
    images.set_action(a, task.operator_key(a), it->second);
  }
  if (!goal.empty()) images.set_goal_image(std::move(goal));
  return images;
}

}  // namespace dvr::learning
