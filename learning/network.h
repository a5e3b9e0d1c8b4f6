// The convolutional-recurrent sequence network (libtorch underneath, behind a pimpl: this header is
// torch-free). Two image encoders (action-object images, goal images): convolutions with ReLU and
// max pooling, then a dense ReLU layer. Per step the input [operator one-hot, encoded action image,
// encoded goal image] (no goal for the classifier variant) goes through a dense ReLU layer into a
// GRU cell (initial state zero); dense ReLU layers and one linear output follow: sigmoid for
// feasibility / classifier, cost_scale * softplus for cost.
//
// The libtorch code is a plugin (libdvr_torch.so) loaded on the first network, so processes that
// plan without a network never pay libtorch's start-up cost (see learning/torch_plugin.h). In a
// build without libtorch, or when the plugin cannot be loaded, every constructor throws
// core::NotAvailableError ("libtorch: not available in this build"); torch_available() tells
// beforehand.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "learning/model_config.h"
#include "learning/scene_images.h"
#include "logic/task.h"

namespace dvr::learning {

// True when this build has libtorch and its plugin loads (the first call loads it, ~0.6 s CPU).
bool torch_available();
// "" when available, else the message of the core::NotAvailableError the network would throw
// ("libtorch: not available in this build", with the plugin's load error when there is one).
std::string torch_unavailable_reason();
// Throws that core::NotAvailableError unless torch_available().
void require_torch();
// libtorch's intra-op thread count for the whole process (n >= 1). Until called, dvr sets 1 thread
// when the first network is created: search steps are tiny and several planner processes share
// the machine, and one thread keeps training bitwise reproducible. Training sets
// TrainingConfig::threads.
void set_torch_threads(int n);
int torch_threads();

// A named parameter tensor as plain floats (row-major over `shape`).
struct NamedArray {
  std::string name;
  std::vector<std::int64_t> shape;
  std::vector<float> values;
};

// One sample for training or evaluation: an action sequence in a scene, with per-prefix targets
// and loss weights (ignored by predict). `images` must outlive the call.
struct SequenceSample {
  const SceneImages* images = nullptr;
  std::vector<logic::ActionId> actions;
  std::vector<float> targets;
  std::vector<float> weights;
};

class Network {
 public:
  // Fresh weights, each uniform in +-1/sqrt(fan in) (libtorch's default bounds; 1/sqrt(hidden) for
  // the GRU) drawn from core::Rng(seed), so the same seed gives the same weights regardless of
  // libtorch's global generator. Throws core::InputError for an invalid config.
  Network(const ModelConfig& config, std::uint64_t seed);
  ~Network();
  Network(Network&&) noexcept;
  Network& operator=(Network&&) noexcept;
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  const ModelConfig& config() const;
  std::size_t num_parameters() const;  // scalars

  // Per sample, per prefix: the prediction after each step (probability or cost).
  std::vector<std::vector<double>> predict(const std::vector<SequenceSample>& batch) const;
  // The loss (mean over samples of the weighted per-prefix terms summed over the prefixes) without
  // gradients; fills `predictions` like predict() when given.
  double evaluate(const std::vector<SequenceSample>& batch, std::vector<std::vector<double>>* predictions) const;

  // Encodes `n` images stored contiguously (SceneImages layout): n x encoder_width floats.
  std::vector<float> encode_action_images(const float* pixels, std::size_t n) const;
  std::vector<float> encode_goal_images(const float* pixels, std::size_t n) const;

  // All parameters by name ("step.weight", "gru.weight_hh", ...), in a fixed order.
  std::vector<NamedArray> parameters() const;
  // Replaces every parameter; throws core::InputError naming `source` and the parameter when one
  // is missing, unexpected or of another shape.
  void set_parameters(const std::vector<NamedArray>& values, const std::string& source);

 private:
  friend class Trainer;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Adam on a network's parameters (the network must outlive the trainer).
class Trainer {
 public:
  Trainer(Network& network, double learning_rate);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // One optimizer step on the batch loss (as Network::evaluate); returns that loss before the step.
  double step(const std::vector<SequenceSample>& batch);
  // The optimizer's state (moments and step counts) as bytes, and back; load_state throws
  // core::InputError naming `source` on bytes it cannot read.
  std::string save_state() const;
  void load_state(const std::string& bytes, const std::string& source);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dvr::learning
