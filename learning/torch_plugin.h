// The boundary between dvr_learning and its libtorch plugin (internal to learning/; torch-free).
//
// Why a plugin: Debian's libtorch_cpu pulls in about 290 shared libraries (OpenCV, FFmpeg, GDAL,
// Qt, ...) and registers its operators at load time, which costs 0.6 s of CPU per process start
// whether or not a network is used. Linked into `dvr`, every verb (and every CLI test) would pay
// it. So the libtorch code lives in a shared module, libdvr_torch.so (learning/torch_network.cc),
// that network.cc loads with dlopen on first use of a network. Both sides are built by the same
// compiler in the same build, so C++ types cross the boundary; kAbiVersion guards against a stale
// plugin.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "learning/network.h"

namespace dvr::learning::plugin {

constexpr int kAbiVersion = 1;

class NetworkBackend {
 public:
  virtual ~NetworkBackend() = default;
  virtual std::size_t num_parameters() const = 0;
  virtual std::vector<std::vector<double>> predict(const std::vector<SequenceSample>& batch) = 0;
  virtual double evaluate(const std::vector<SequenceSample>& batch, std::vector<std::vector<double>>* predictions) = 0;
  virtual std::vector<float> encode_action_images(const float* pixels, std::size_t n) = 0;
  virtual std::vector<float> encode_goal_images(const float* pixels, std::size_t n) = 0;
  virtual std::vector<NamedArray> parameters() const = 0;
  virtual void set_parameters(const std::vector<NamedArray>& values, const std::string& source) = 0;
};

class TrainerBackend {
 public:
  virtual ~TrainerBackend() = default;
  virtual double step(const std::vector<SequenceSample>& batch) = 0;
  virtual std::string save_state() const = 0;
  virtual void load_state(const std::string& bytes, const std::string& source) = 0;
};

struct Entry {
  int abi_version = 0;
  std::unique_ptr<NetworkBackend> (*create_network)(const ModelConfig& config, std::uint64_t seed) = nullptr;
  std::unique_ptr<TrainerBackend> (*create_trainer)(NetworkBackend& network, double learning_rate) = nullptr;
  void (*set_threads)(int threads) = nullptr;
  int (*threads)() = nullptr;
};

}  // namespace dvr::learning::plugin

// The plugin's only exported symbol.
extern "C" const dvr::learning::plugin::Entry* dvr_torch_plugin_entry();
