#include "learning/model_config.h"

#include <cmath>
#include <sstream>

namespace dvr::learning {

const char* variant_name(Variant variant) {
  switch (variant) {
    case Variant::kFeasibility: return "feasibility";
    case Variant::kCost: return "cost";
    case Variant::kClassifier: return "classifier";
  }
  return "?";
}

logic::PredictionKind prediction_kind(Variant variant) {
  switch (variant) {
    case Variant::kFeasibility: return logic::PredictionKind::kFeasibility;
    case Variant::kCost: return logic::PredictionKind::kCost;
    case Variant::kClassifier: return logic::PredictionKind::kClassifier;
  }
  return logic::PredictionKind::kFeasibility;
}

int ModelConfig::feature_side() const {
  int side = image.resolution;
  for (std::size_t i = 0; i < conv_channels.size(); ++i) side /= pool_size;
  return side;
}

namespace {

// Points a range error at the key's own line when it is present, else at the section.
void check(const core::ConfigNode& section, const char* key, bool ok, const std::string& expected,
           const std::string& got) {
  if (ok) return;
  if (auto node = section.find(key)) node->fail(core::expected_got(expected, got));
  section.fail(std::string(key) + ": " + core::expected_got(expected, got));
}

std::string text_of(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string list_text(const std::vector<int>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
  return out + "]";
}

}  // namespace

ModelConfig parse_model_config(const core::ConfigNode& section) {
  section.require_only_keys({"variant", "operator_keys", "image", "encoder", "step_width", "hidden_size",
                             "head_widths", "cost_scale"});
  ModelConfig c;
  if (auto v = section.find("variant")) {
    const std::string text = v->as<std::string>();
    if (text == "feasibility") {
      c.variant = Variant::kFeasibility;
    } else if (text == "cost") {
      c.variant = Variant::kCost;
    } else if (text == "classifier") {
      c.variant = Variant::kClassifier;
    } else {
      v->fail(core::expected_got("feasibility, cost or classifier", "'" + text + "'"));
    }
  }
  c.num_operator_keys = section.get<int>("operator_keys");
  check(section, "operator_keys", c.num_operator_keys >= 1, "a positive integer", std::to_string(c.num_operator_keys));
  if (auto image = section.find("image")) {
    image->require_only_keys({"resolution", "channels"});
    c.image.resolution = image->get<int>("resolution", c.image.resolution);
    c.image.channels = image->get<int>("channels", c.image.channels);
    check(*image, "resolution", c.image.resolution >= 4 && c.image.resolution <= 1024, "a resolution in 4..1024",
          std::to_string(c.image.resolution));
    check(*image, "channels", c.image.channels >= 1 && c.image.channels <= 16, "1..16 channels",
          std::to_string(c.image.channels));
  }
  if (auto enc = section.find("encoder")) {
    enc->require_only_keys({"conv_channels", "kernel_size", "pool_size", "width"});
    if (auto ch = enc->find("conv_channels")) c.conv_channels = ch->as_vector<int>();
    c.kernel_size = enc->get<int>("kernel_size", c.kernel_size);
    c.pool_size = enc->get<int>("pool_size", c.pool_size);
    c.encoder_width = enc->get<int>("width", c.encoder_width);
    bool channels_ok = !c.conv_channels.empty() && c.conv_channels.size() <= 6;
    for (int n : c.conv_channels) channels_ok = channels_ok && n >= 1 && n <= 512;
    check(*enc, "conv_channels", channels_ok, "1 to 6 layers of 1..512 channels", list_text(c.conv_channels));
    check(*enc, "kernel_size", c.kernel_size >= 1 && c.kernel_size <= 15 && c.kernel_size % 2 == 1,
          "an odd size in 1..15", std::to_string(c.kernel_size));
    check(*enc, "pool_size", c.pool_size >= 1 && c.pool_size <= 4, "a pooling size in 1..4",
          std::to_string(c.pool_size));
    check(*enc, "width", c.encoder_width >= 1 && c.encoder_width <= 4096, "a width in 1..4096",
          std::to_string(c.encoder_width));
  }
  c.step_width = section.get<int>("step_width", c.step_width);
  c.hidden_size = section.get<int>("hidden_size", c.hidden_size);
  if (auto head = section.find("head_widths")) c.head_widths = head->as_vector<int>();
  c.cost_scale = section.get<double>("cost_scale", c.cost_scale);
  check(section, "step_width", c.step_width >= 1 && c.step_width <= 4096, "a width in 1..4096",
        std::to_string(c.step_width));
  check(section, "hidden_size", c.hidden_size >= 1 && c.hidden_size <= 4096, "a width in 1..4096",
        std::to_string(c.hidden_size));
  bool head_ok = c.head_widths.size() <= 6;
  for (int w : c.head_widths) head_ok = head_ok && w >= 1 && w <= 4096;
  check(section, "head_widths", head_ok, "at most 6 widths in 1..4096", list_text(c.head_widths));
  check(section, "cost_scale", c.cost_scale > 0 && std::isfinite(c.cost_scale), "a finite scale > 0",
        text_of(c.cost_scale));
  core::InputLocation where = section.location();
  if (auto image = section.find("image")) where = image->location();
  validate_model_config(c, where);
  return c;
}

void validate_model_config(const ModelConfig& c, const core::InputLocation& where) {
  auto fail = [&](const std::string& key, const std::string& message) {
    core::InputLocation at = where;
    if (at.key.empty() || at.key.find(key) == std::string::npos) at.key = at.key.empty() ? key : at.key + "." + key;
    throw core::InputError(at, message);
  };
  if (c.num_operator_keys < 1) fail("operator_keys", core::expected_got("a positive integer", std::to_string(c.num_operator_keys)));
  if (c.conv_channels.empty()) fail("encoder.conv_channels", "expected at least one convolution");
  if (c.kernel_size < 1 || c.kernel_size % 2 == 0) fail("encoder.kernel_size", core::expected_got("an odd size", std::to_string(c.kernel_size)));
  if (c.pool_size < 1) fail("encoder.pool_size", core::expected_got("a pooling size >= 1", std::to_string(c.pool_size)));
  if (c.feature_side() < 1) {
    fail("resolution", core::expected_got("at least " + std::to_string(static_cast<long>(std::pow(c.pool_size, c.conv_channels.size()))) +
                                              " pixels for " + std::to_string(c.conv_channels.size()) + " poolings by " +
                                              std::to_string(c.pool_size),
                                          std::to_string(c.image.resolution)));
  }
  if (!(c.cost_scale > 0)) fail("cost_scale", core::expected_got("a scale > 0", text_of(c.cost_scale)));
}

const char* selection_name(Selection selection) {
  switch (selection) {
    case Selection::kAuto:
      return "auto";
    case Selection::kLast:
      return "last";
    case Selection::kValidationLoss:
      return "validation_loss";
    case Selection::kValidationAuc:
      return "validation_auc";
  }
  return "?";
}

TrainingConfig parse_training_config(const core::ConfigNode& section) {
  section.require_only_keys({"seed", "epochs", "batch_all", "batch_feasible", "feasible_weight", "learning_rate",
                             "validation_fraction", "dead_prefix_cost", "threads", "checkpoint_every", "eval_batch",
                             "image_cache_mb", "select", "patience"});
  TrainingConfig t;
  const long seed = section.get<long>("seed", static_cast<long>(t.seed));
  check(section, "seed", seed >= 0, "a seed >= 0", std::to_string(seed));
  t.seed = static_cast<std::uint64_t>(seed);
  t.epochs = section.get<int>("epochs", t.epochs);
  t.batch_all = section.get<int>("batch_all", t.batch_all);
  t.batch_feasible = section.get<int>("batch_feasible", t.batch_feasible);
  t.feasible_weight = section.get<double>("feasible_weight", t.feasible_weight);
  t.learning_rate = section.get<double>("learning_rate", t.learning_rate);
  t.validation_fraction = section.get<double>("validation_fraction", t.validation_fraction);
  t.dead_prefix_cost = section.get<double>("dead_prefix_cost", t.dead_prefix_cost);
  t.threads = section.get<int>("threads", t.threads);
  t.checkpoint_every = section.get<int>("checkpoint_every", t.checkpoint_every);
  t.eval_batch = section.get<int>("eval_batch", t.eval_batch);
  t.image_cache_mb = section.get<double>("image_cache_mb", t.image_cache_mb);
  if (section.has("select")) {
    const std::string name = section.get<std::string>("select");
    bool known = false;
    for (Selection s : {Selection::kAuto, Selection::kLast, Selection::kValidationLoss, Selection::kValidationAuc}) {
      if (name == selection_name(s)) {
        t.select = s;
        known = true;
      }
    }
    check(section, "select", known, "auto, last, validation_loss or validation_auc", "\"" + name + "\"");
  }
  t.patience = section.get<int>("patience", t.patience);
  check(section, "patience", t.patience >= 0, "a number of epochs >= 0 (0: no early stop)", std::to_string(t.patience));
  check(section, "epochs", t.epochs >= 1 && t.epochs <= 100000, "1..100000 epochs", std::to_string(t.epochs));
  check(section, "batch_all", t.batch_all >= 1 && t.batch_all <= 100000, "a batch size in 1..100000",
        std::to_string(t.batch_all));
  check(section, "batch_feasible", t.batch_feasible >= 0 && t.batch_feasible <= 100000, "a count in 0..100000",
        std::to_string(t.batch_feasible));
  check(section, "feasible_weight", t.feasible_weight > 0 && std::isfinite(t.feasible_weight), "a finite weight > 0",
        text_of(t.feasible_weight));
  check(section, "learning_rate", t.learning_rate > 0 && t.learning_rate < 1, "a rate in (0, 1)",
        text_of(t.learning_rate));
  check(section, "validation_fraction", t.validation_fraction >= 0 && t.validation_fraction < 1,
        "a fraction in [0, 1)", text_of(t.validation_fraction));
  check(section, "dead_prefix_cost", t.dead_prefix_cost > 0 && std::isfinite(t.dead_prefix_cost),
        "a finite cost > 0", text_of(t.dead_prefix_cost));
  check(section, "threads", t.threads >= 0 && t.threads <= 256, "0 (libtorch's default) or 1..256 threads",
        std::to_string(t.threads));
  check(section, "checkpoint_every", t.checkpoint_every >= 1, "a number of epochs >= 1",
        std::to_string(t.checkpoint_every));
  check(section, "eval_batch", t.eval_batch >= 1 && t.eval_batch <= 100000, "a batch size in 1..100000",
        std::to_string(t.eval_batch));
  check(section, "image_cache_mb", t.image_cache_mb >= 0 && std::isfinite(t.image_cache_mb), "megabytes >= 0",
        text_of(t.image_cache_mb));
  return t;
}

LearningConfig parse_learning_config(const core::ConfigNode& root) {
  root.require_only_keys({"model", "training"});
  LearningConfig c;
  c.model = parse_model_config(root["model"]);
  if (auto t = root.find("training")) c.training = parse_training_config(*t);
  return c;
}

LearningConfig load_learning_config(const std::string& path) {
  return parse_learning_config(core::ConfigNode::load_file(path));
}

std::string model_config_yaml(const ModelConfig& c) {
  std::ostringstream out;
  out.precision(17);
  out << "variant: " << variant_name(c.variant) << "\n"
      << "operator_keys: " << c.num_operator_keys << "\n"
      << "image:\n  resolution: " << c.image.resolution << "\n  channels: " << c.image.channels << "\n"
      << "encoder:\n  conv_channels: " << list_text(c.conv_channels) << "\n  kernel_size: " << c.kernel_size
      << "\n  pool_size: " << c.pool_size << "\n  width: " << c.encoder_width << "\n"
      << "step_width: " << c.step_width << "\n"
      << "hidden_size: " << c.hidden_size << "\n"
      << "head_widths: " << list_text(c.head_widths) << "\n"
      << "cost_scale: " << c.cost_scale << "\n";
  return out.str();
}

bool operator==(const ModelConfig& a, const ModelConfig& b) {
  return a.variant == b.variant && a.image == b.image && a.num_operator_keys == b.num_operator_keys &&
         a.conv_channels == b.conv_channels && a.kernel_size == b.kernel_size && a.pool_size == b.pool_size &&
         a.encoder_width == b.encoder_width && a.step_width == b.step_width && a.hidden_size == b.hidden_size &&
         a.head_widths == b.head_widths && a.cost_scale == b.cost_scale;
}

}  // namespace dvr::learning
