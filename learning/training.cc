#include "learning/training.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <list>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_number.h"
#include "core/stopwatch.h"
#include "learning/model_file.h"

namespace dvr::learning {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

using Prefix = std::vector<logic::ActionId>;

// Folds `value` into the entry of every prefix of every sequence with a known F.
template <typename Fold>
std::map<Prefix, float> prefix_table(const SceneRecord& scene, float initial, Fold fold,
                                     const std::function<bool(const EvaluatedSequence&, float*)>& value_of) {
  std::map<Prefix, float> table;
  for (const EvaluatedSequence& q : scene.sequences) {
    float value = 0;
    if (!value_of(q, &value)) continue;
    Prefix prefix;
    for (logic::ActionId a : q.actions) {
      prefix.push_back(a);
      auto it = table.emplace(prefix, initial).first;
      it->second = fold(it->second, value);
    }
  }
  return table;
}

std::vector<std::vector<float>> lookup(const SceneRecord& scene, const std::map<Prefix, float>& table) {
  std::vector<std::vector<float>> out;
  for (const EvaluatedSequence& q : scene.sequences) {
    std::vector<float> y;
    if (q.feasibility() == Verdict::kUnknown) {
      y.assign(q.length(), kNaN);
    } else {
      Prefix prefix;
      for (logic::ActionId a : q.actions) {
        prefix.push_back(a);
        y.push_back(table.at(prefix));
      }
    }
    out.push_back(std::move(y));
  }
  return out;
}

}  // namespace

std::vector<std::vector<float>> feasibility_targets(const SceneRecord& scene) {
  const auto table = prefix_table(
      scene, 0.0f, [](float a, float b) { return std::max(a, b); },
      [](const EvaluatedSequence& q, float* v) {
        const Verdict f = q.feasibility();
        *v = f == Verdict::kFeasible ? 1.0f : 0.0f;
        return f != Verdict::kUnknown;
      });
  return lookup(scene, table);
}

std::vector<std::vector<float>> cost_targets(const SceneRecord& scene, double dead_prefix_cost) {
  const float dead = static_cast<float>(dead_prefix_cost);
  const auto table = prefix_table(
      scene, dead, [](float a, float b) { return std::min(a, b); },
      [dead](const EvaluatedSequence& q, float* v) {
        const Verdict f = q.feasibility();
        *v = f == Verdict::kFeasible ? static_cast<float>(q.path_cost) : dead;
        return f != Verdict::kUnknown;
      });
  return lookup(scene, table);
}

std::vector<std::vector<float>> classifier_targets(const SceneRecord& scene) {
  std::vector<std::vector<float>> out;
  for (const EvaluatedSequence& q : scene.sequences) {
    std::vector<float> y;
    bool dead = false;
    for (std::size_t k = 0; k < q.length(); ++k) {
      dead = dead || q.verdicts[k] == Verdict::kInfeasible;
      y.push_back(dead ? 0.0f : q.verdicts[k] == Verdict::kFeasible ? 1.0f : kNaN);
    }
    out.push_back(std::move(y));
  }
  return out;
}

// The cost variant's targets are the cheapest feasible completion's path cost, capped at
// dead_prefix_cost (the target of a prefix without one). A feasible cost at or above the cap
// would be indistinguishable from a dead prefix, so it is bad input, named by its key.
void check_dead_prefix_cost(const Dataset& data, const LearningConfig& config, const std::string& config_source,
                            const std::string& data_source) {
  if (config.model.variant != Variant::kCost) return;
  double highest = -std::numeric_limits<double>::infinity();
  for (const SceneRecord& scene : data.scenes) {
    for (const EvaluatedSequence& q : scene.sequences) {
      if (q.feasibility() == Verdict::kFeasible) highest = std::max(highest, q.path_cost);
    }
  }
  const double cap = config.training.dead_prefix_cost;
  if (highest >= cap) {
    std::ostringstream m;
    m << "expected a cost above every feasible path cost of the data, got " << cap << " (the highest in "
      << (data_source.empty() ? std::string("the dataset") : data_source) << " is " << highest
      << "; such targets would equal a dead prefix's)";
    throw core::InputError({config_source, 0, 0, "training.dead_prefix_cost"}, m.str());
  }
}

std::vector<TrainingSample> make_samples(const Dataset& data, const std::vector<std::size_t>& scenes, Variant variant,
                                         const TrainingConfig& config) {
  std::vector<TrainingSample> out;
  for (std::size_t s : scenes) {
    const SceneRecord& scene = data.scenes.at(s);
    const auto targets = variant == Variant::kFeasibility ? feasibility_targets(scene)
                         : variant == Variant::kCost      ? cost_targets(scene, config.dead_prefix_cost)
                                                          : classifier_targets(scene);
    for (std::size_t q = 0; q < scene.sequences.size(); ++q) {
      TrainingSample sample;
      sample.scene = s;
      sample.sequence = q;
      bool any = false;
      for (float y : targets[q]) {
        const bool known = !std::isnan(y);
        any = any || known;
        const bool feasible = variant == Variant::kCost ? y < config.dead_prefix_cost : y >= 0.5f;
        sample.targets.push_back(known ? y : 0.0f);
        sample.weights.push_back(!known ? 0.0f : feasible ? static_cast<float>(config.feasible_weight) : 1.0f);
      }
      if (!any) continue;
      sample.feasible = scene.sequences[q].feasibility() == Verdict::kFeasible;
      out.push_back(std::move(sample));
    }
  }
  return out;
}

std::vector<Batch> epoch_batches(std::size_t num_samples, const std::vector<std::size_t>& feasible, int batch_all,
                                 int batch_feasible, core::Rng& rng) {
  DVR_DEMAND(batch_all >= 1 && batch_feasible >= 0, "batch sizes " << batch_all << " + " << batch_feasible);
  std::vector<std::size_t> order(num_samples);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), rng.engine());
  std::vector<Batch> out;
  const auto per = static_cast<std::size_t>(batch_all);
  for (std::size_t start = 0; start < num_samples; start += per) {
    Batch b;
    const std::size_t end = std::min(num_samples, start + per);
    b.samples.assign(order.begin() + static_cast<std::ptrdiff_t>(start), order.begin() + static_cast<std::ptrdiff_t>(end));
    b.from_all = b.samples.size();
    if (!feasible.empty()) {
      for (int i = 0; i < batch_feasible; ++i) {
        b.samples.push_back(feasible[static_cast<std::size_t>(rng.integer(0, static_cast<long>(feasible.size()) - 1))]);
      }
    }
    out.push_back(std::move(b));
  }
  return out;
}

namespace {

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::pair<std::vector<std::size_t>, std::vector<std::size_t>> split_scenes(const Dataset& data, double fraction,
                                                                           std::uint64_t seed) {
  const std::size_t n = data.scenes.size();
  const std::uint64_t salt = mix64(seed + 0x9E3779B97F4A7C15ull);
  // u = hash(seed, id) / 2^64 is uniform in [0, 1); a scene validates iff u < fraction.
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = static_cast<double>(mix64(salt ^ data.scenes[i].id) >> 11) * 0x1.0p-53;
  std::vector<std::size_t> train, validation;
  for (std::size_t i = 0; i < n; ++i) (u[i] < fraction ? validation : train).push_back(i);
  // Tiny datasets: keep at least one scene on each side when a split is asked for.
  if (fraction > 0 && n >= 2 && validation.empty()) {
    const auto lowest = static_cast<std::size_t>(std::min_element(u.begin(), u.end()) - u.begin());
    validation.push_back(lowest);
    train.erase(std::find(train.begin(), train.end(), lowest));
  }
  if (train.empty() && n >= 1) {
    const auto highest = static_cast<std::size_t>(std::max_element(u.begin(), u.end()) - u.begin());
    train.push_back(highest);
    validation.erase(std::find(validation.begin(), validation.end(), highest));
  }
  return {train, validation};
}

double roc_auc(const std::vector<double>& scores, const std::vector<int>& labels) {
  DVR_DEMAND(scores.size() == labels.size(), "roc_auc: " << scores.size() << " scores, " << labels.size() << " labels");
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  // Sum of the positives' ranks (1-based, ties share their average rank).
  double rank_sum = 0;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double average_rank = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) {
      if (labels[order[k]]) {
        rank_sum += average_rank;
        ++positives;
      }
    }
    i = j;
  }
  const std::size_t negatives = scores.size() - positives;
  if (positives == 0 || negatives == 0) return std::numeric_limits<double>::quiet_NaN();
  const double p = static_cast<double>(positives);
  return (rank_sum - p * (p + 1) / 2) / (p * static_cast<double>(negatives));
}

BinaryMetrics binary_metrics(const std::vector<double>& scores, const std::vector<int>& labels, double threshold) {
  BinaryMetrics m;
  m.count = scores.size();
  std::size_t tp = 0, fp = 0, tn = 0, fn = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const bool predicted = scores[i] >= threshold;
    if (labels[i]) {
      ++m.positives;
      (predicted ? tp : fn)++;
    } else {
      (predicted ? fp : tn)++;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.accuracy = m.count ? static_cast<double>(tp + tn) / static_cast<double>(m.count) : nan;
  m.precision = tp + fp ? static_cast<double>(tp) / static_cast<double>(tp + fp) : nan;
  m.recall = tp + fn ? static_cast<double>(tp) / static_cast<double>(tp + fn) : nan;
  m.auc = roc_auc(scores, labels);
  return m;
}

namespace {

// Rendered images per scene, least recently used out beyond the byte limit. Entries in use by a
// batch stay alive through their shared_ptr even when evicted.
class ImageCache {
 public:
  ImageCache(const Dataset& data, SceneImageSource& source, const ModelConfig& model, double limit_mb)
      : data_(data), source_(source), model_(model), limit_(static_cast<std::size_t>(limit_mb * 1024 * 1024)) {}

  std::shared_ptr<const SceneImages> get(std::size_t scene) {
    auto it = entries_.find(scene);
    if (it != entries_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second.position);
      return it->second.images;
    }
    auto images = std::make_shared<const SceneImages>(render(scene));
    lru_.push_front(scene);
    entries_[scene] = {images, lru_.begin()};
    bytes_ += images->memory_bytes();
    while (bytes_ > limit_ && lru_.size() > 1) {
      const std::size_t victim = lru_.back();
      lru_.pop_back();
      bytes_ -= entries_.at(victim).images->memory_bytes();
      entries_.erase(victim);
    }
    ++renders_;
    return images;
  }
  std::size_t renders() const { return renders_; }

 private:
  SceneImages render(std::size_t scene) {
    const SceneRecord& record = data_.scenes[scene];
    SceneImages images = source_.images(record, model_.image);
    const std::string where = "scene " + std::to_string(record.id) + ": ";
    if (images.settings() != model_.image) {
      throw core::Error(where + "the image source rendered " + std::to_string(images.settings().resolution) + " px x " +
                        std::to_string(images.settings().channels) + " channels, the model expects " +
                        std::to_string(model_.image.resolution) + " px x " + std::to_string(model_.image.channels));
    }
    if (images.num_operator_keys() != model_.num_operator_keys) {
      throw core::Error(where + "the image source gives " + std::to_string(images.num_operator_keys()) +
                        " operator keys, the model config says operator_keys: " + std::to_string(model_.num_operator_keys));
    }
    try {
      images.validate(nullptr, model_.uses_goal());
    } catch (const core::Error& e) {
      throw core::Error(where + e.what());
    }
    for (const auto& q : record.sequences) {
      for (logic::ActionId a : q.actions) {
        if (a >= images.num_actions()) {
          throw core::Error(where + "action id " + std::to_string(a) + " of the dataset, but the scene has " +
                            std::to_string(images.num_actions()) + " actions");
        }
      }
    }
    return images;
  }

  struct Entry {
    std::shared_ptr<const SceneImages> images;
    std::list<std::size_t>::iterator position;
  };
  const Dataset& data_;
  SceneImageSource& source_;
  const ModelConfig& model_;
  std::size_t limit_;
  std::size_t bytes_ = 0;
  std::size_t renders_ = 0;
  std::list<std::size_t> lru_;
  std::unordered_map<std::size_t, Entry> entries_;
};

std::vector<SequenceSample> to_network_samples(const Dataset& data, const std::vector<TrainingSample>& samples,
                                               const std::vector<std::size_t>& indices, ImageCache& cache,
                                               std::vector<std::shared_ptr<const SceneImages>>& hold) {
  std::vector<SequenceSample> out;
  out.reserve(indices.size());
  for (std::size_t i : indices) {
    const TrainingSample& s = samples[i];
    hold.push_back(cache.get(s.scene));
    SequenceSample n;
    n.images = hold.back().get();
    n.actions = data.scenes[s.scene].sequences[s.sequence].actions;
    n.targets = s.targets;
    n.weights = s.weights;
    out.push_back(std::move(n));
  }
  return out;
}

struct Validation {
  double loss = std::numeric_limits<double>::quiet_NaN();
  BinaryMetrics metrics;
};

Validation validate(const Network& network, const Dataset& data, const std::vector<TrainingSample>& samples,
                    ImageCache& cache, const LearningConfig& config) {
  Validation v;
  if (samples.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    v.metrics.accuracy = v.metrics.precision = v.metrics.recall = v.metrics.auc = nan;
    return v;
  }
  const bool cost = config.model.variant == Variant::kCost;
  const double dead = config.training.dead_prefix_cost;
  std::vector<double> scores;
  std::vector<int> labels;
  double loss_sum = 0;
  std::size_t scene = std::numeric_limits<std::size_t>::max();
  std::map<Prefix, bool> seen;  // distinct prefixes of the current scene
  const auto chunk = static_cast<std::size_t>(config.training.eval_batch);
  for (std::size_t start = 0; start < samples.size(); start += chunk) {
    std::vector<std::size_t> indices;
    for (std::size_t i = start; i < std::min(samples.size(), start + chunk); ++i) indices.push_back(i);
    std::vector<std::shared_ptr<const SceneImages>> hold;
    const auto batch = to_network_samples(data, samples, indices, cache, hold);
    std::vector<std::vector<double>> predictions;
    loss_sum += network.evaluate(batch, &predictions) * static_cast<double>(batch.size());
    for (std::size_t b = 0; b < batch.size(); ++b) {
      const TrainingSample& s = samples[indices[b]];
      if (s.scene != scene) {
        scene = s.scene;
        seen.clear();
      }
      Prefix prefix;
      for (std::size_t k = 0; k < batch[b].actions.size(); ++k) {
        prefix.push_back(batch[b].actions[k]);
        if (s.weights[k] == 0 || !seen.emplace(prefix, true).second) continue;
        const double p = predictions[b][k];
        scores.push_back(cost ? -p : p);
        labels.push_back(cost ? (s.targets[k] < dead ? 1 : 0) : (s.targets[k] >= 0.5f ? 1 : 0));
      }
    }
  }
  v.loss = loss_sum / static_cast<double>(samples.size());
  v.metrics = binary_metrics(scores, labels, cost ? -dead / 2 : 0.5);
  return v;
}

std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

// What must agree for a checkpoint to be resumed: the model, the sampling-relevant training
// settings and the dataset's contents. Epochs, threads and caching may change.
std::string fingerprint(const Dataset& data, const LearningConfig& config) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const std::string model = model_config_yaml(config.model);
  h = fnv(h, model.data(), model.size());
  const TrainingConfig& t = config.training;
  char text[256];
  std::snprintf(text, sizeof text, "%llu %d %d %.17g %.17g %.17g %.17g", static_cast<unsigned long long>(t.seed),
                t.batch_all, t.batch_feasible, t.feasible_weight, t.learning_rate, t.validation_fraction,
                t.dead_prefix_cost);
  h = fnv(h, text, std::strlen(text));
  for (const SceneRecord& s : data.scenes) {
    h = fnv(h, &s.id, sizeof s.id);
    h = fnv(h, s.parameters.data(), s.parameters.size() * sizeof(float));
    for (const EvaluatedSequence& q : s.sequences) {
      h = fnv(h, q.actions.data(), q.actions.size() * sizeof(logic::ActionId));
      h = fnv(h, q.verdicts.data(), q.verdicts.size());
      h = fnv(h, q.levels.data(), q.levels.size());
      h = fnv(h, &q.path_cost, sizeof q.path_cost);
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace

std::string history_json(const std::vector<EpochMetrics>& history) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  // NaN is not JSON: null stands for "not available".
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  for (const auto& e : history) {
    out.push_back({{"epoch", e.epoch},
                   {"train_loss", num(e.train_loss)},
                   {"validation_loss", num(e.validation_loss)},
                   {"accuracy", num(e.validation.accuracy)},
                   {"precision", num(e.validation.precision)},
                   {"recall", num(e.validation.recall)},
                   {"auc", num(e.validation.auc)},
                   {"validation_prefixes", e.validation.count},
                   {"validation_feasible", e.validation.positives},
                   {"seconds", e.seconds}});
  }
  return out.dump();
}

std::vector<EpochMetrics> history_from_json(const std::string& text, const std::string& source) {
  std::vector<EpochMetrics> out;
  auto num = [](const nlohmann::json& v) {
    return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
  };
  try {
    for (const auto& e : nlohmann::json::parse(text)) {
      EpochMetrics m;
      m.epoch = core::json_integer<int>(e.at("epoch"));
      m.train_loss = num(e.at("train_loss"));
      m.validation_loss = num(e.at("validation_loss"));
      m.validation.accuracy = num(e.at("accuracy"));
      m.validation.precision = num(e.at("precision"));
      m.validation.recall = num(e.at("recall"));
      m.validation.auc = num(e.at("auc"));
      m.validation.count = core::json_integer<std::size_t>(e.at("validation_prefixes"));
      m.validation.positives = core::json_integer<std::size_t>(e.at("validation_feasible"));
      m.seconds = e.at("seconds").get<double>();
      out.push_back(m);
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError({source, 0, 0, "history"}, std::string("unreadable training history (") + e.what() + ")");
  }
  return out;
}

int selected_epoch(const std::vector<EpochMetrics>& history, Selection select, Variant variant) {
  if (history.empty()) return 0;
  if (select == Selection::kAuto) {
    select = variant == Variant::kCost ? Selection::kValidationLoss : Selection::kValidationAuc;
  }
  if (select == Selection::kLast) return history.back().epoch;
  const bool auc = select == Selection::kValidationAuc;
  int best = 0;
  double best_value = 0;
  for (const EpochMetrics& m : history) {
    const double v = auc ? m.validation.auc : m.validation_loss;
    if (!std::isfinite(v)) continue;
    if (best == 0 || (auc ? v > best_value : v < best_value)) {
      best = m.epoch;
      best_value = v;
    }
  }
  return best == 0 ? history.back().epoch : best;
}

bool patience_exhausted(const std::vector<EpochMetrics>& history, Selection select, Variant variant, int patience) {
  if (patience <= 0 || select == Selection::kLast || history.empty()) return false;
  return history.back().epoch - selected_epoch(history, select, variant) >= patience;
}

TrainingResult train(const Dataset& data, SceneImageSource& source, const LearningConfig& config,
                     const TrainingOptions& options) {
  require_torch();
  validate_dataset(data);
  validate_model_config(config.model);
  check_dead_prefix_cost(data, config, options.config_source, options.data_source);
  const TrainingConfig& tc = config.training;
  if (tc.threads > 0) set_torch_threads(tc.threads);
  const core::Rng root(tc.seed);
  TrainingResult result;
  const auto [train_scenes, validation_scenes] = split_scenes(data, tc.validation_fraction, tc.seed);
  const std::vector<TrainingSample> samples = make_samples(data, train_scenes, config.model.variant, tc);
  const std::vector<TrainingSample> validation = make_samples(data, validation_scenes, config.model.variant, tc);
  if (samples.empty()) {
    throw core::InputError({"", 0, 0, "dataset"}, "no training sample: " + std::to_string(train_scenes.size()) +
                                                      " training scenes without a sequence of known feasibility");
  }
  std::vector<std::size_t> feasible;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].feasible) feasible.push_back(i);
  }
  result.train_scenes = train_scenes.size();
  result.validation_scenes = validation_scenes.size();
  result.train_samples = samples.size();
  result.validation_samples = validation.size();
  result.feasible_train_samples = feasible.size();

  auto network = std::make_shared<Network>(config.model, root.fork(1).seed() ^ 0x6e6574ull);
  Trainer trainer(*network, tc.learning_rate);
  const std::string print = fingerprint(data, config);
  int epochs_done = 0;
  std::vector<NamedArray> best_parameters;  // of the epoch selected so far
  if (options.resume && !options.checkpoint_path.empty() && std::filesystem::exists(options.checkpoint_path)) {
    const Checkpoint k = read_checkpoint(options.checkpoint_path);
    if (k.fingerprint != print || k.config != config.model) {
      throw core::InputError({options.checkpoint_path, 0, 0, ""},
                             "the checkpoint belongs to another dataset or config (expected fingerprint " + print +
                                 ", found " + k.fingerprint + "); delete it to start over");
    }
    network->set_parameters(k.parameters, options.checkpoint_path);
    trainer.load_state(k.optimizer_state, options.checkpoint_path);
    epochs_done = k.epochs_done;
    result.history = history_from_json(k.history_json, options.checkpoint_path);
    result.resumed = true;
    // (A checkpoint from before model selection has no best weights: its last ones stand in.)
    best_parameters = k.best_parameters.empty() ? k.parameters : k.best_parameters;
  }
  const Variant variant = config.model.variant;
  // A run resumed after its patience ran out (killed before the model was written) is done.
  bool early = patience_exhausted(result.history, tc.select, variant, tc.patience);

  ImageCache cache(data, source, config.model, tc.image_cache_mb);
  const std::size_t per_epoch = (samples.size() + static_cast<std::size_t>(tc.batch_all) - 1) / static_cast<std::size_t>(tc.batch_all);
  core::ProgressBar bar("train", per_epoch * static_cast<std::size_t>(tc.epochs), options.progress);
  bar.set(per_epoch * static_cast<std::size_t>(std::min(epochs_done, tc.epochs)));
  std::size_t trained = 0;
  double train_seconds = 0;
  int run_epochs = 0;
  bool interrupted = false;
  for (int epoch = epochs_done + 1; epoch <= tc.epochs && !early; ++epoch) {
    if (options.stop_after_epochs > 0 && run_epochs >= options.stop_after_epochs) break;
    core::Stopwatch watch;
    core::Rng rng = root.fork(100 + static_cast<std::uint64_t>(epoch));
    const std::vector<Batch> batches = epoch_batches(samples.size(), feasible, tc.batch_all, tc.batch_feasible, rng);
    double loss_sum = 0;
    for (const Batch& b : batches) {
      if (core::interrupt_requested()) {
        interrupted = true;
        break;
      }
      std::vector<std::shared_ptr<const SceneImages>> hold;
      const auto batch = to_network_samples(data, samples, b.samples, cache, hold);
      loss_sum += trainer.step(batch);
      trained += batch.size();
      bar.advance();
    }
    train_seconds += watch.seconds();
    if (interrupted) break;  // the partial epoch is dropped: a resume redoes it from the checkpoint
    EpochMetrics m;
    m.epoch = epoch;
    m.train_loss = loss_sum / static_cast<double>(batches.size());
    const Validation v = validate(*network, data, validation, cache, config);
    m.validation_loss = v.loss;
    m.validation = v.metrics;
    m.seconds = watch.seconds();
    result.history.push_back(m);
    ++run_epochs;
    if (selected_epoch(result.history, tc.select, variant) == epoch) best_parameters = network->parameters();
    early = patience_exhausted(result.history, tc.select, variant, tc.patience);
    const bool stopping =
        epoch == tc.epochs || early || (options.stop_after_epochs > 0 && run_epochs >= options.stop_after_epochs);
    if (!options.checkpoint_path.empty() && (epoch % tc.checkpoint_every == 0 || stopping)) {
      Checkpoint k;
      k.config = config.model;
      k.parameters = network->parameters();
      k.best_parameters = best_parameters;
      k.optimizer_state = trainer.save_state();
      k.epochs_done = epoch;
      k.fingerprint = print;
      k.history_json = history_json(result.history);
      write_checkpoint(options.checkpoint_path, k);
    }
    if (options.on_epoch) options.on_epoch(m);
  }
  bar.finish();
  result.finished =
      !interrupted && (early || (result.history.empty() ? epochs_done : result.history.back().epoch) >= tc.epochs);
  if (result.finished && !result.history.empty()) {
    result.selected_epoch = selected_epoch(result.history, tc.select, variant);
    result.stopped_early = result.history.back().epoch < tc.epochs;
    if (result.selected_epoch != result.history.back().epoch) network->set_parameters(best_parameters, "the selected epoch");
  }
  result.network = std::move(network);
  result.samples_per_second = train_seconds > 0 ? static_cast<double>(trained) / train_seconds : 0;
  return result;
}

TrainingResult train_to_file(
    const TrainRequest& request,
    const std::function<std::unique_ptr<SceneImageSource>(const std::string& domain)>& source_for_domain) {
  const LearningConfig config = load_learning_config(request.config_path);
  core::require_writable(request.output_path);
  const Dataset data = read_dataset(request.data_path);
  std::unique_ptr<SceneImageSource> source = source_for_domain(data.domain);
  DVR_DEMAND(source != nullptr, "no image source for domain " << data.domain);
  TrainingOptions options;
  options.checkpoint_path = request.output_path + ".ckpt";
  options.resume = request.resume;
  options.progress = request.progress;
  options.on_epoch = request.on_epoch;
  options.config_source = request.config_path;
  options.data_source = request.data_path;
  TrainingResult result = train(data, *source, config, options);
  const std::string plot = request.plot_path.empty() ? request.output_path + ".loss.png" : request.plot_path;
  if (!result.history.empty()) write_loss_plot(plot, result.history);
  if (result.finished) {
    std::map<std::string, std::string> metadata;
    metadata["domain"] = data.domain;
    metadata["dataset"] = request.data_path;
    metadata["config"] = request.config_path;
    metadata["epochs"] = std::to_string(result.history.size());
    metadata["select"] = selection_name(config.training.select);
    metadata["selected_epoch"] = std::to_string(result.selected_epoch);
    metadata["train_scenes"] = std::to_string(result.train_scenes);
    metadata["validation_scenes"] = std::to_string(result.validation_scenes);
    metadata["history"] = history_json(result.history);
    save_model(request.output_path, *result.network, metadata);
    std::remove(options.checkpoint_path.c_str());
  }
  return result;
}

}  // namespace dvr::learning
