// Training the network on a dataset: prefix targets (the paper's eq. 6), oversampled batches,
// Adam, a validation split by scene, per-epoch metrics, checkpoints and resume, a loss plot.
// Torch-free: the tensor work happens behind learning/network.h.
//
// Samples are evaluated sequences (all their prefixes enter the loss); `dvr train` is
//   train_to_file({data, config, output, resume}, source)
// where `source` renders a dataset scene's images (the domain's encoder, plugged in by domains/).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/rng.h"
#include "learning/dataset.h"
#include "learning/model_config.h"
#include "learning/network.h"
#include "learning/scene_images.h"

namespace dvr::learning {

// ---- Targets ---------------------------------------------------------------------------------

// Per sequence of `scene`, per prefix k: y_k = max over the scene's sequences with known F that
// share the prefix a_1..a_k of F (eq. 6: a feasible sequence makes each of its prefixes 1, an
// infeasible one leaves a prefix 0 unless a feasible sequence shares it). Sequences with unknown F
// get targets from the others but no target of their own: NaN.
std::vector<std::vector<float>> feasibility_targets(const SceneRecord& scene);
// Per prefix the minimum path cost over feasible sequences sharing it, `dead_prefix_cost` when
// none is feasible; NaN for sequences with unknown F.
std::vector<std::vector<float>> cost_targets(const SceneRecord& scene, double dead_prefix_cost);
// Goal-independent classifier: the feasibility of the prefix's own bound NLP: 1 when its verdict
// is feasible, 0 when it or an earlier prefix is infeasible, NaN when unknown.
std::vector<std::vector<float>> classifier_targets(const SceneRecord& scene);

// ---- Samples and batches ---------------------------------------------------------------------

struct TrainingSample {
  std::size_t scene = 0;     // index into Dataset::scenes
  std::size_t sequence = 0;  // index into SceneRecord::sequences
  std::vector<float> targets;
  std::vector<float> weights;  // feasible_weight where the target is feasible, 1 otherwise, 0 unknown
  bool feasible = false;       // F = 1: eligible for the oversampled part of a batch
};

// Every sample of the given scenes for `variant` (sequences without any known target are left
// out). Weight of a term: config.feasible_weight when its target counts as feasible (probability
// 1, or a cost below dead_prefix_cost), 1 otherwise, 0 where the target is unknown.
std::vector<TrainingSample> make_samples(const Dataset& data, const std::vector<std::size_t>& scenes, Variant variant,
                                         const TrainingConfig& config);

// The cost variant caps its targets at training.dead_prefix_cost, so a feasible path cost at or
// above it would look like a dead prefix: core::InputError (file `config_source`, key
// training.dead_prefix_cost) naming the highest feasible cost of the data. Other variants: no-op.
void check_dead_prefix_cost(const Dataset& data, const LearningConfig& config, const std::string& config_source,
                            const std::string& data_source);

// One batch: `from_all` sample indices drawn without replacement from all samples (one epoch
// walks a permutation), then the ones drawn with replacement from the feasible samples.
struct Batch {
  std::vector<std::size_t> samples;
  std::size_t from_all = 0;
};
// The batches of one epoch: ceil(num_samples / batch_all) batches; each takes the next batch_all
// of a fresh permutation (the last one the remainder) plus batch_feasible feasible samples (none
// when `feasible` is empty).
std::vector<Batch> epoch_batches(std::size_t num_samples, const std::vector<std::size_t>& feasible, int batch_all,
                                 int batch_feasible, core::Rng& rng);

// Validation split by scene: a scene validates when hash(seed, scene id) / 2^64 < fraction, so a
// scene stays on its side when scenes are added or merged in another order (about fraction * S
// scenes; at least one on each side when fraction > 0 and S >= 2). Returns {training scene
// indices, validation scene indices}, each ascending.
std::pair<std::vector<std::size_t>, std::vector<std::size_t>> split_scenes(const Dataset& data, double fraction,
                                                                           std::uint64_t seed);

// ---- Metrics ---------------------------------------------------------------------------------

struct BinaryMetrics {
  double accuracy = 0, precision = 0, recall = 0;  // of the feasible class, at threshold 0.5
  double auc = 0;  // ROC AUC of the scores (NaN when one class is absent)
  std::size_t count = 0, positives = 0;
};
// `scores` higher = more feasible; `labels` 1 feasible / 0 not; `threshold` on the scores.
BinaryMetrics binary_metrics(const std::vector<double>& scores, const std::vector<int>& labels, double threshold);
// Mann-Whitney estimate of P(score of a positive > score of a negative), ties counted half.
double roc_auc(const std::vector<double>& scores, const std::vector<int>& labels);

struct EpochMetrics {
  int epoch = 0;  // 1-based
  double train_loss = 0;       // mean batch loss during the epoch
  double validation_loss = 0;  // loss over all validation samples after the epoch (NaN: none)
  // Over the distinct (scene, prefix) pairs of the validation scenes (NaN: no validation data).
  // Cost variant: "feasible" = predicted cost below dead_prefix_cost / 2, scores = -cost.
  BinaryMetrics validation;
  double seconds = 0;
};

// ---- Training --------------------------------------------------------------------------------

// Renders a dataset scene's images. Called lazily, at most once per scene while its images stay in
// the cache; must return images for the dataset's action ids at `settings`.
class SceneImageSource {
 public:
  virtual ~SceneImageSource() = default;
  virtual SceneImages images(const SceneRecord& scene, const ImageSettings& settings) = 0;
};

class FunctionImageSource : public SceneImageSource {
 public:
  using Function = std::function<SceneImages(const SceneRecord& scene, const ImageSettings& settings)>;
  explicit FunctionImageSource(Function f) : f_(std::move(f)) {}
  SceneImages images(const SceneRecord& scene, const ImageSettings& settings) override { return f_(scene, settings); }

 private:
  Function f_;
};

struct TrainingOptions {
  std::string checkpoint_path;  // "" = no checkpoints
  bool resume = false;          // continue from checkpoint_path when it exists (same inputs)
  int stop_after_epochs = 0;    // > 0: return after this many epochs of this run (as if killed)
  core::ProgressBar::Mode progress = core::ProgressBar::Mode::kAuto;
  std::function<void(const EpochMetrics&)> on_epoch;  // after each epoch
  // Names of the inputs for error messages (the config file, the dataset file); "" = unnamed.
  std::string config_source;
  std::string data_source;
};

// The epoch (1-based) whose weights TrainingConfig::select keeps, given the history so far: the
// last one for kLast, else the first with the best validation metric (highest AUC, lowest
// loss; kAuto by `variant`, see Selection). Epochs whose metric is NaN never win; with no
// finite value at all, the last epoch. 0 for an empty history.
int selected_epoch(const std::vector<EpochMetrics>& history, Selection select, Variant variant);
// Whether a run with `patience` (> 0) stops after the history's last epoch: that many epochs
// have passed since the selected one. Never for kLast or patience 0.
bool patience_exhausted(const std::vector<EpochMetrics>& history, Selection select, Variant variant, int patience);

struct TrainingResult {
  // A finished run: the selected epoch's weights (TrainingConfig::select); else the weights
  // after the last epoch run.
  std::shared_ptr<Network> network;
  int selected_epoch = 0;            // of a finished run (0 otherwise)
  bool stopped_early = false;        // finished by TrainingConfig::patience before `epochs`
  std::vector<EpochMetrics> history; // every epoch so far, including resumed ones
  bool finished = false;             // all configured epochs are done, or the patience ran out
  bool resumed = false;
  std::size_t train_scenes = 0, validation_scenes = 0;
  std::size_t train_samples = 0, validation_samples = 0, feasible_train_samples = 0;
  double samples_per_second = 0;     // training sequences per wall second in this run
};

// Trains from the dataset. With libtorch absent throws core::NotAvailableError. Stops early
// (finished = false, nothing written past the last checkpoint) on core::interrupt_requested().
// A resumed run gives the same weights as an uninterrupted one (same thread count). Throws
// core::InputError when the dataset has no training sample or a checkpoint belongs to other inputs.
TrainingResult train(const Dataset& data, SceneImageSource& source, const LearningConfig& config,
                     const TrainingOptions& options = {});

// The history as JSON and back (checkpoints, model metadata).
std::string history_json(const std::vector<EpochMetrics>& history);
std::vector<EpochMetrics> history_from_json(const std::string& text, const std::string& source);

// The whole `dvr train` run: reads the data and the config, trains (checkpoints at
// <output>.ckpt, resumed with `resume`), writes the model and a loss plot (<output>.loss.png by
// default) and removes the checkpoint when finished.
struct TrainRequest {
  std::string data_path;
  std::string config_path;
  std::string output_path;
  bool resume = false;
  std::string plot_path;  // "" = <output>.loss.png
  core::ProgressBar::Mode progress = core::ProgressBar::Mode::kAuto;
  std::function<void(const EpochMetrics&)> on_epoch;
};
// `source_for_domain(domain)` gives the image source for the dataset's domain.
TrainingResult train_to_file(const TrainRequest& request,
                             const std::function<std::unique_ptr<SceneImageSource>(const std::string& domain)>& source_for_domain);

// Loss curves (train / validation loss) and validation metrics per epoch as an RGB PNG with axes
// and a legend, written atomically.
void write_loss_plot(const std::string& path, const std::vector<EpochMetrics>& history);

}  // namespace dvr::learning
