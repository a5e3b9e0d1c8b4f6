// The model and training configuration (learning/configs/*.yaml): a `model` section (the network's
// shape and variant) and a `training` section (sampling, optimizer, split, seed). Unknown keys and
// bad values throw core::InputError naming file, line and key.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "learning/scene_images.h"
#include "logic/interfaces.h"

namespace dvr::learning {

// feasibility: P(prefix completes to a feasible plan), sigmoid output, with the goal image.
// cost: expected path cost of the best feasible completion, softplus output, with the goal image.
// classifier: feasibility of the prefix's own NLP, sigmoid output, no goal input.
enum class Variant { kFeasibility, kCost, kClassifier };
const char* variant_name(Variant variant);  // "feasibility", "cost", "classifier"
logic::PredictionKind prediction_kind(Variant variant);

struct ModelConfig {
  Variant variant = Variant::kFeasibility;
  ImageSettings image;
  int num_operator_keys = 0;  // one-hot width: logic::Task::num_operator_keys() of the domain
  // Image encoders: convolutions (same padding, ReLU, max pooling after each), then a dense layer.
  std::vector<int> conv_channels = {5, 10, 10};
  int kernel_size = 5;   // odd
  int pool_size = 2;
  int encoder_width = 100;
  int step_width = 100;  // dense layer on [one-hot, action encoding, goal encoding] before the GRU
  int hidden_size = 100; // GRU state
  std::vector<int> head_widths = {100};  // dense ReLU layers between the GRU and the output
  double cost_scale = 1.0;  // cost variant: prediction = cost_scale * softplus(output)

  bool uses_goal() const { return variant != Variant::kClassifier; }
  // Side length of the encoder's last feature map (resolution after all poolings).
  int feature_side() const;
};

// Which epoch's weights a finished training run keeps (TrainingConfig::select): the last, or the
// best by a validation metric (the first of equals). auto: the ROC AUC for the feasibility and
// classifier variants (the guided search uses the ranking), the loss for the cost variant.
enum class Selection { kAuto, kLast, kValidationLoss, kValidationAuc };
const char* selection_name(Selection selection);  // "auto", "last", "validation_loss", "validation_auc"

struct TrainingConfig {
  std::uint64_t seed = 1;          // weight initialization, split and batch sampling
  int epochs = 20;
  int batch_all = 32;              // per batch, drawn without replacement from all samples
  int batch_feasible = 16;         // per batch, drawn with replacement from the feasible samples
  double feasible_weight = 2.0;    // loss weight of terms whose target is feasible
  double learning_rate = 5e-4;     // Adam
  double validation_fraction = 0.2;  // share of scenes held out (split by scene)
  double dead_prefix_cost = 100.0; // cost variant: target of a prefix without feasible completion
  int threads = 1;                 // libtorch intra-op threads during training (0 = libtorch's default)
  int checkpoint_every = 1;        // epochs between checkpoints (when a checkpoint path is given)
  int eval_batch = 256;            // sequences per forward pass when validating
  double image_cache_mb = 2048;    // rendered scene images kept in memory (least recently used out)
  Selection select = Selection::kAuto;  // the epoch whose weights the model keeps
  // Early stop: end the run once this many epochs passed without a better selection metric
  // (0: never; ignored with select: last).
  int patience = 0;
};

struct LearningConfig {
  ModelConfig model;
  TrainingConfig training;
};

// Parses a whole file with `model` and (optional) `training` sections.
LearningConfig load_learning_config(const std::string& path);
LearningConfig parse_learning_config(const core::ConfigNode& root);
ModelConfig parse_model_config(const core::ConfigNode& section);
TrainingConfig parse_training_config(const core::ConfigNode& section);
// Throws core::InputError(where) on inconsistent values (shared with programmatic use).
void validate_model_config(const ModelConfig& config, const core::InputLocation& where = {});
// The model section as YAML text that parse_model_config reads back to an equal config (stored in
// model files).
std::string model_config_yaml(const ModelConfig& config);
bool operator==(const ModelConfig& a, const ModelConfig& b);
inline bool operator!=(const ModelConfig& a, const ModelConfig& b) { return !(a == b); }

}  // namespace dvr::learning
