// The libtorch plugin (libdvr_torch.so, see learning/torch_plugin.h): the only translation unit of
// dvr that includes libtorch. Keep it that way (compile time, and the plugin's load cost stays out
// of every process that plans without a network); everything else talks to it through network.h.
#include "learning/torch_plugin.h"

#include <torch/torch.h>

#include <atomic>
#include <cstring>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"

namespace dvr::learning {

namespace {

std::atomic<bool> g_threads_chosen{false};

void ensure_thread_default() {
  if (!g_threads_chosen.exchange(true)) at::set_num_threads(1);
}

// Convolutions (same padding, ReLU, max pooling) and a dense ReLU layer.
struct EncoderImpl : torch::nn::Module {
  explicit EncoderImpl(const ModelConfig& c) : pool(c.pool_size) {
    int in = c.image.channels;
    for (std::size_t i = 0; i < c.conv_channels.size(); ++i) {
      convs.push_back(register_module(
          "conv" + std::to_string(i),
          torch::nn::Conv2d(torch::nn::Conv2dOptions(in, c.conv_channels[i], c.kernel_size).padding(c.kernel_size / 2))));
      in = c.conv_channels[i];
    }
    const int side = c.feature_side();
    dense = register_module("dense", torch::nn::Linear(in * side * side, c.encoder_width));
  }
  torch::Tensor forward(torch::Tensor x) {
    for (auto& conv : convs) {
      x = torch::relu(conv->forward(x));
      if (pool > 1) x = torch::max_pool2d(x, {pool, pool});
    }
    return torch::relu(dense->forward(x.flatten(1)));
  }
  int pool;
  std::vector<torch::nn::Conv2d> convs;
  torch::nn::Linear dense{nullptr};
};
TORCH_MODULE(Encoder);

struct NetImpl : torch::nn::Module {
  explicit NetImpl(const ModelConfig& c) {
    action_encoder = register_module("action_encoder", Encoder(c));
    if (c.uses_goal()) goal_encoder = register_module("goal_encoder", Encoder(c));
    const int in = c.num_operator_keys + c.encoder_width * (c.uses_goal() ? 2 : 1);
    step = register_module("step", torch::nn::Linear(in, c.step_width));
    gru = register_module("gru", torch::nn::GRUCell(torch::nn::GRUCellOptions(c.step_width, c.hidden_size)));
    int width = c.hidden_size;
    for (std::size_t i = 0; i < c.head_widths.size(); ++i) {
      head.push_back(register_module("head" + std::to_string(i), torch::nn::Linear(width, c.head_widths[i])));
      width = c.head_widths[i];
    }
    output = register_module("output", torch::nn::Linear(width, 1));
  }
  Encoder action_encoder{nullptr};
  Encoder goal_encoder{nullptr};
  torch::nn::Linear step{nullptr};
  torch::nn::GRUCell gru{nullptr};
  std::vector<torch::nn::Linear> head;
  torch::nn::Linear output{nullptr};
};
TORCH_MODULE(Net);

// Host-side gathering of a batch: the distinct images once, per step the image rows, one-hots,
// targets and weights (zero weight on padding).
struct BatchTensors {
  torch::Tensor action_pixels;  // [N, C, H, W]
  torch::Tensor goal_pixels;    // [M, C, H, W] (undefined without goal)
  torch::Tensor goal_row;       // [B] rows of goal_pixels
  std::vector<torch::Tensor> image_row;  // per step [B] rows of action_pixels
  std::vector<torch::Tensor> one_hot;    // per step [B, K]
  std::vector<torch::Tensor> valid;      // per step [B, 1] 1 inside the sequence, 0 on padding
  torch::Tensor targets;  // [T, B]
  torch::Tensor weights;  // [T, B]
  int steps = 0;
};

class TorchNetwork : public plugin::NetworkBackend {
 public:
  TorchNetwork(const ModelConfig& config, std::uint64_t seed);

  std::size_t num_parameters() const override;
  std::vector<std::vector<double>> predict(const std::vector<SequenceSample>& batch) override;
  double evaluate(const std::vector<SequenceSample>& batch, std::vector<std::vector<double>>* predictions) override;
  std::vector<float> encode_action_images(const float* pixels, std::size_t n) override {
    return encode(net->action_encoder, pixels, n);
  }
  std::vector<float> encode_goal_images(const float* pixels, std::size_t n) override {
    if (!config.uses_goal()) throw core::Error("the classifier variant has no goal encoder");
    return encode(net->goal_encoder, pixels, n);
  }
  std::vector<NamedArray> parameters() const override;
  void set_parameters(const std::vector<NamedArray>& values, const std::string& source) override;

  ModelConfig config;
  mutable Net net{nullptr};  // forward() of libtorch modules is non-const

  BatchTensors gather(const std::vector<SequenceSample>& batch, bool with_targets) const {
    const ImageSettings& is = config.image;
    const std::size_t per_image = is.floats_per_image();
    const auto b_count = static_cast<std::int64_t>(batch.size());
    BatchTensors t;
    std::map<std::pair<const SceneImages*, int>, std::int64_t> action_rows;
    std::map<const SceneImages*, std::int64_t> goal_rows;
    std::vector<std::pair<const SceneImages*, int>> action_order;
    std::vector<const SceneImages*> goal_order;
    for (const auto& s : batch) {
      DVR_DEMAND(s.images != nullptr && !s.actions.empty(), "a batch sample without images or actions");
      DVR_DEMAND(s.images->settings() == is, "scene images of " << s.images->settings().resolution << " px x "
                                                                 << s.images->settings().channels
                                                                 << " channels, the model expects " << is.resolution
                                                                 << " px x " << is.channels);
      DVR_DEMAND(s.images->num_operator_keys() == config.num_operator_keys,
                 "scene images with " << s.images->num_operator_keys() << " operator keys, the model has "
                                      << config.num_operator_keys);
      t.steps = std::max(t.steps, static_cast<int>(s.actions.size()));
      for (logic::ActionId a : s.actions) {
        auto key = std::make_pair(s.images, s.images->image_of(a));
        if (action_rows.emplace(key, static_cast<std::int64_t>(action_order.size())).second) action_order.push_back(key);
      }
      if (config.uses_goal() && goal_rows.emplace(s.images, static_cast<std::int64_t>(goal_order.size())).second) {
        DVR_DEMAND(s.images->has_goal_image(), "scene images without the goal image the model needs");
        goal_order.push_back(s.images);
      }
    }
    t.action_pixels = torch::empty({static_cast<std::int64_t>(action_order.size()), is.channels, is.resolution, is.resolution});
    float* dst = t.action_pixels.data_ptr<float>();
    for (std::size_t i = 0; i < action_order.size(); ++i) {
      std::memcpy(dst + i * per_image, action_order[i].first->image(action_order[i].second), per_image * sizeof(float));
    }
    if (config.uses_goal()) {
      t.goal_pixels = torch::empty({static_cast<std::int64_t>(goal_order.size()), is.channels, is.resolution, is.resolution});
      float* g = t.goal_pixels.data_ptr<float>();
      for (std::size_t i = 0; i < goal_order.size(); ++i) {
        std::memcpy(g + i * per_image, goal_order[i]->goal_image().data(), per_image * sizeof(float));
      }
      t.goal_row = torch::empty({b_count}, torch::kInt64);
      auto gr = t.goal_row.accessor<std::int64_t, 1>();
      for (std::int64_t b = 0; b < b_count; ++b) gr[b] = goal_rows.at(batch[b].images);
    }
    const int k_count = config.num_operator_keys;
    t.targets = torch::zeros({t.steps, b_count});
    t.weights = torch::zeros({t.steps, b_count});
    auto tg = t.targets.accessor<float, 2>();
    auto wt = t.weights.accessor<float, 2>();
    for (int step = 0; step < t.steps; ++step) {
      torch::Tensor rows = torch::zeros({b_count}, torch::kInt64);
      torch::Tensor hot = torch::zeros({b_count, k_count});
      torch::Tensor valid = torch::zeros({b_count, 1});
      auto r = rows.accessor<std::int64_t, 1>();
      auto h = hot.accessor<float, 2>();
      auto v = valid.accessor<float, 2>();
      for (std::int64_t b = 0; b < b_count; ++b) {
        const SequenceSample& s = batch[b];
        if (step >= static_cast<int>(s.actions.size())) continue;
        const logic::ActionId a = s.actions[step];
        r[b] = action_rows.at({s.images, s.images->image_of(a)});
        h[b][s.images->operator_key(a)] = 1.0f;
        v[b][0] = 1.0f;
        if (with_targets) {
          DVR_DEMAND(s.targets.size() == s.actions.size() && s.weights.size() == s.actions.size(),
                     "a sample with " << s.actions.size() << " actions, " << s.targets.size() << " targets and "
                                      << s.weights.size() << " weights");
          tg[step][b] = s.targets[step];
          wt[step][b] = s.weights[step];
        }
      }
      t.image_row.push_back(rows);
      t.one_hot.push_back(hot);
      t.valid.push_back(valid);
    }
    return t;
  }

  // Raw outputs (before the output activation) [T, B].
  torch::Tensor forward(const BatchTensors& t) const {
    torch::Tensor encoded = net->action_encoder->forward(t.action_pixels);
    torch::Tensor goal;
    if (config.uses_goal()) goal = net->goal_encoder->forward(t.goal_pixels).index_select(0, t.goal_row);
    const std::int64_t b_count = t.image_row.empty() ? 0 : t.image_row[0].size(0);
    torch::Tensor h = torch::zeros({b_count, config.hidden_size});
    std::vector<torch::Tensor> outputs;
    for (int step = 0; step < t.steps; ++step) {
      std::vector<torch::Tensor> parts{t.one_hot[step], encoded.index_select(0, t.image_row[step])};
      if (config.uses_goal()) parts.push_back(goal);
      torch::Tensor x = torch::relu(net->step->forward(torch::cat(parts, 1)));
      torch::Tensor next = net->gru->forward(x, h);
      torch::Tensor y = next;
      for (auto& layer : net->head) y = torch::relu(layer->forward(y));
      outputs.push_back(net->output->forward(y).squeeze(1));
      // Finished sequences keep their state (their later outputs carry zero weight anyway).
      h = t.valid[step] * next + (1 - t.valid[step]) * h;
    }
    return torch::stack(outputs, 0);
  }

  torch::Tensor activate(const torch::Tensor& raw) const {
    if (config.variant == Variant::kCost) return config.cost_scale * torch::softplus(raw);
    return torch::sigmoid(raw);
  }

  torch::Tensor loss(const torch::Tensor& raw, const BatchTensors& t) const {
    const double b_count = static_cast<double>(raw.size(1));
    if (config.variant == Variant::kCost) {
      torch::Tensor diff = torch::softplus(raw) - t.targets / config.cost_scale;
      return (t.weights * diff * diff).sum() / b_count;
    }
    return torch::binary_cross_entropy_with_logits(raw, t.targets, t.weights, {}, at::Reduction::Sum) / b_count;
  }

  static std::vector<std::vector<double>> unpack(const torch::Tensor& values, const std::vector<SequenceSample>& batch) {
    torch::Tensor v = values.to(torch::kDouble).contiguous();
    auto a = v.accessor<double, 2>();
    std::vector<std::vector<double>> out(batch.size());
    for (std::size_t b = 0; b < batch.size(); ++b) {
      for (std::size_t step = 0; step < batch[b].actions.size(); ++step) {
        out[b].push_back(a[static_cast<std::int64_t>(step)][static_cast<std::int64_t>(b)]);
      }
    }
    return out;
  }

  std::vector<float> encode(Encoder& encoder, const float* pixels, std::size_t n) const {
    c10::InferenceMode guard;
    const ImageSettings& is = config.image;
    if (n == 0) return {};
    torch::Tensor x = torch::from_blob(const_cast<float*>(pixels), {static_cast<std::int64_t>(n), is.channels, is.resolution, is.resolution});
    torch::Tensor y = encoder->forward(x).contiguous();
    return std::vector<float>(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
  }
};

TorchNetwork::TorchNetwork(const ModelConfig& c, std::uint64_t seed) {
  validate_model_config(c);
  ensure_thread_default();
  config = c;
  net = Net(c);
  torch::NoGradGuard no_grad;
  std::int64_t index = 0;
  auto named = net->named_parameters();
  for (auto& item : named) {
    torch::Tensor& p = item.value();
    double bound = 0;
    if (item.key().rfind("gru.", 0) == 0) {
      bound = 1.0 / std::sqrt(static_cast<double>(c.hidden_size));
    } else {
      // A bias takes the fan in of its layer's weight, which precedes it.
      const std::string weight_name = item.key().substr(0, item.key().rfind('.')) + ".weight";
      const torch::Tensor& w = named[weight_name];
      const double fan_in = static_cast<double>(w.numel() / w.size(0));
      bound = 1.0 / std::sqrt(fan_in);
    }
    core::Rng rng = core::Rng(seed).fork(static_cast<std::uint64_t>(index++));
    std::vector<float> values(static_cast<std::size_t>(p.numel()));
    for (float& v : values) v = static_cast<float>(rng.uniform(-bound, bound));
    p.copy_(torch::from_blob(values.data(), p.sizes()));
  }
}

std::size_t TorchNetwork::num_parameters() const {
  std::size_t n = 0;
  for (const auto& p : net->parameters()) n += static_cast<std::size_t>(p.numel());
  return n;
}

std::vector<std::vector<double>> TorchNetwork::predict(const std::vector<SequenceSample>& batch) {
  if (batch.empty()) return {};
  c10::InferenceMode guard;
  net->eval();
  const BatchTensors t = gather(batch, false);
  return unpack(activate(forward(t)), batch);
}

double TorchNetwork::evaluate(const std::vector<SequenceSample>& batch, std::vector<std::vector<double>>* predictions) {
  if (batch.empty()) return 0;
  c10::InferenceMode guard;
  net->eval();
  const BatchTensors t = gather(batch, true);
  const torch::Tensor raw = forward(t);
  if (predictions) *predictions = unpack(activate(raw), batch);
  return loss(raw, t).item<double>();
}

std::vector<NamedArray> TorchNetwork::parameters() const {
  std::vector<NamedArray> out;
  for (const auto& item : net->named_parameters()) {
    torch::Tensor p = item.value().detach().contiguous();
    NamedArray a;
    a.name = item.key();
    a.shape.assign(p.sizes().begin(), p.sizes().end());
    a.values.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
    out.push_back(std::move(a));
  }
  return out;
}

void TorchNetwork::set_parameters(const std::vector<NamedArray>& values, const std::string& source) {
  std::map<std::string, const NamedArray*> by_name;
  for (const auto& a : values) by_name[a.name] = &a;
  auto params = net->named_parameters();
  for (const auto& a : values) {
    if (!params.contains(a.name)) {
      throw core::InputError({source, 0, 0, a.name}, "unexpected parameter (the model config describes another network)");
    }
  }
  torch::NoGradGuard no_grad;
  for (auto& item : params) {
    auto it = by_name.find(item.key());
    if (it == by_name.end()) throw core::InputError({source, 0, 0, item.key()}, "missing parameter");
    const NamedArray& a = *it->second;
    const std::vector<std::int64_t> shape(item.value().sizes().begin(), item.value().sizes().end());
    std::size_t count = 1;
    for (auto d : a.shape) count *= static_cast<std::size_t>(std::max<std::int64_t>(d, 0));
    if (a.shape != shape || a.values.size() != count) {
      auto text = [](const std::vector<std::int64_t>& s) {
        std::string out;
        for (auto d : s) out += (out.empty() ? "" : " x ") + std::to_string(d);
        return out;
      };
      throw core::InputError({source, 0, 0, a.name}, core::expected_got("shape " + text(shape), text(a.shape)));
    }
    item.value().copy_(torch::from_blob(const_cast<float*>(a.values.data()), item.value().sizes()));
  }
}

class TorchTrainer : public plugin::TrainerBackend {
 public:
  TorchTrainer(TorchNetwork& network, double learning_rate)
      : network_(network), adam_(network.net->parameters(), torch::optim::AdamOptions(learning_rate)) {}

  double step(const std::vector<SequenceSample>& batch) override {
    DVR_DEMAND(!batch.empty(), "an empty training batch");
    network_.net->train();
    const BatchTensors t = network_.gather(batch, true);
    adam_.zero_grad();
    torch::Tensor loss = network_.loss(network_.forward(t), t);
    loss.backward();
    adam_.step();
    return loss.item<double>();
  }

  std::string save_state() const override {
    torch::serialize::OutputArchive archive;
    adam_.save(archive);
    std::ostringstream out;
    archive.save_to(out);
    return out.str();
  }

  void load_state(const std::string& bytes, const std::string& source) override {
    try {
      std::istringstream in(bytes);
      torch::serialize::InputArchive archive;
      archive.load_from(in);
      adam_.load(archive);
    } catch (const c10::Error& e) {
      std::string first_line = e.what_without_backtrace();
      first_line = first_line.substr(0, first_line.find('\n'));
      throw core::InputError({source, 0, 0, "optimizer"}, "unreadable optimizer state (" + first_line + ")");
    }
  }

 private:
  TorchNetwork& network_;
  mutable torch::optim::Adam adam_;  // save() is non-const in libtorch
};

std::unique_ptr<plugin::NetworkBackend> create_network(const ModelConfig& config, std::uint64_t seed) {
  return std::make_unique<TorchNetwork>(config, seed);
}

std::unique_ptr<plugin::TrainerBackend> create_trainer(plugin::NetworkBackend& network, double learning_rate) {
  auto* torch_network = dynamic_cast<TorchNetwork*>(&network);
  DVR_DEMAND(torch_network != nullptr, "a trainer for a network of another backend");
  return std::make_unique<TorchTrainer>(*torch_network, learning_rate);
}

void set_threads(int n) {
  g_threads_chosen = true;
  at::set_num_threads(n);
}

int threads() { return at::get_num_threads(); }

}  // namespace
}  // namespace dvr::learning

extern "C" __attribute__((visibility("default"))) const dvr::learning::plugin::Entry* dvr_torch_plugin_entry() {
  static const dvr::learning::plugin::Entry entry = [] {
    dvr::learning::plugin::Entry e;
    e.abi_version = dvr::learning::plugin::kAbiVersion;
    e.create_network = &dvr::learning::create_network;
    e.create_trainer = &dvr::learning::create_trainer;
    e.set_threads = &dvr::learning::set_threads;
    e.threads = &dvr::learning::threads;
    return e;
  }();
  return &entry;
}
