// Model files (`dvr train -o MODEL`) and training checkpoints: one container holding the model
// config, the image settings, a format version, free-form metadata and the weights (and, for a
// checkpoint, the optimizer state and the training progress). The container is dvr's own (layout
// in docs/datasets.md, "Model files"): a signature, a JSON header, raw little-endian float32
// tensors, and a 64-bit checksum over everything, so truncated, foreign and corrupt files are told
// apart in one line. The container code is torch-free; only building the Network needs libtorch.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "learning/model_config.h"
#include "learning/network.h"

namespace dvr::learning {

constexpr int kModelFormatVersion = 1;

struct Model {
  ModelConfig config;
  std::shared_ptr<Network> network;
  std::map<std::string, std::string> metadata;  // e.g. domain, dataset, epochs, final metrics
};

// Writes atomically; throws core::InputError when the path cannot be written.
void save_model(const std::string& path, const Network& network, const std::map<std::string, std::string>& metadata = {});
// Throws a one-line core::InputError naming the file for a missing, truncated, foreign or corrupt
// file or a newer format version, and core::NotAvailableError without libtorch.
Model load_model(const std::string& path);
// A JSON description for `dvr model info --json`: format version, variant, config (as a JSON
// object), image settings, parameter count, tensors with shapes, metadata.
std::string model_info_json(const Model& model, const std::string& path);
// The same as readable text (several lines).
std::string model_info_text(const Model& model, const std::string& path);

// A training checkpoint: the network's weights, the optimizer state and the progress so far.
struct Checkpoint {
  ModelConfig config;
  std::vector<NamedArray> parameters;
  // The weights of the epoch selected so far (TrainingConfig::select), stored as tensors named
  // "best/<name>"; empty in checkpoints written before model selection.
  std::vector<NamedArray> best_parameters;
  std::string optimizer_state;  // Trainer::save_state()
  int epochs_done = 0;
  std::string fingerprint;      // of the training inputs (config and dataset); resume checks it
  std::string history_json;     // per-epoch metrics so far (training.cc owns the schema)
};
void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// Same errors as load_model (no libtorch needed).
Checkpoint read_checkpoint(const std::string& path);

}  // namespace dvr::learning
