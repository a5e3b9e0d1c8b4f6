// The step math mirrors libtorch's GRUCell (gate order r, z, n in weight_ih / weight_hh):
//   r = sigma(Wir x + bir + Whr h + bhr),  z = sigma(Wiz x + biz + Whz h + bhz),
//   n = tanh(Win x + bin + r * (Whn h + bhn)),  h' = (1 - z) * n + z * h.
// tests/learning/predictor_test.cc checks it against the libtorch forward pass of whole sequences.
#include "learning/predictor.h"

#include <Eigen/Core>

#include <cmath>
#include <map>

#include "core/error.h"
#include "core/stopwatch.h"

namespace dvr::learning {

namespace {

using MatrixR = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Matrix = Eigen::MatrixXf;  // column-major: one column per action / child
using Vector = Eigen::VectorXf;
using Hidden = std::vector<float>;

struct Layer {
  MatrixR weight;
  Vector bias;
};

Layer take(const std::map<std::string, const NamedArray*>& params, const std::string& name) {
  const NamedArray* w = params.at(name + ".weight");
  const NamedArray* b = params.at(name + ".bias");
  DVR_DEMAND(w->shape.size() == 2 && b->shape.size() == 1, name << ": unexpected parameter ranks");
  Layer l;
  l.weight = Eigen::Map<const MatrixR>(w->values.data(), w->shape[0], w->shape[1]);
  l.bias = Eigen::Map<const Vector>(b->values.data(), b->shape[0]);
  return l;
}

inline float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

}  // namespace

struct NetworkPredictor::Impl {
  std::shared_ptr<const Network> network;
  SceneImages images;
  ModelConfig config;
  Layer step;  // dense layer before the GRU, on [one-hot, action encoding, goal encoding]
  MatrixR w_ih, w_hh;
  Vector b_ih, b_hh;
  std::vector<Layer> head;
  Layer output;

  bool encoded = false;
  double encoding_seconds = 0;
  Matrix input_gates;  // 3H x actions: W_ih x_a + b_ih
  logic::PredictorState root;

  // Scratch reused between calls (the search calls from one thread at a time).
  Vector gh;
  Eigen::ArrayXf rz, candidate;
  Matrix batch_hidden, batch_y;

  void encode(const logic::Task& task) {
    core::Stopwatch watch;
    images.validate(&task, config.uses_goal());
    const int e = config.encoder_width, k = config.num_operator_keys;
    const std::vector<float> action_codes = network->encode_action_images(images.image_pixels().data(), images.num_images());
    const Eigen::Map<const Matrix> codes(action_codes.data(), e, static_cast<Eigen::Index>(images.num_images()));
    // Split the step layer by input block: one-hot columns, action-encoding columns, goal columns.
    const auto w_key = step.weight.leftCols(k);
    const auto w_action = step.weight.middleCols(k, e);
    Vector constant = step.bias;
    if (config.uses_goal()) {
      const std::vector<float> goal = network->encode_goal_images(images.goal_image().data(), 1);
      constant += step.weight.middleCols(k + e, e) * Eigen::Map<const Vector>(goal.data(), e);
    }
    const Matrix per_image = w_action * codes;  // S x distinct images
    const auto num_actions = static_cast<Eigen::Index>(images.num_actions());
    Matrix x(config.step_width, num_actions);
    for (Eigen::Index a = 0; a < num_actions; ++a) {
      const auto id = static_cast<logic::ActionId>(a);
      x.col(a) = (w_key.col(images.operator_key(id)) + per_image.col(images.image_of(id)) + constant).cwiseMax(0.0f);
    }
    input_gates = (w_ih * x).colwise() + b_ih;
    root = std::make_shared<const Hidden>(static_cast<std::size_t>(config.hidden_size), 0.0f);
    encoded = true;
    encoding_seconds = watch.seconds();
  }

  const Hidden& parent_hidden(const logic::PredictorState& parent) const {
    DVR_DEMAND(encoded, "NetworkPredictor: step() before initial()");
    DVR_DEMAND(parent != nullptr, "NetworkPredictor: no parent state (released too early?)");
    return *static_cast<const Hidden*>(parent.get());
  }

  double activate(float raw) const {
    if (config.variant == Variant::kCost) {
      // softplus, stable for large |raw| (libtorch's threshold of 20).
      const double r = raw;
      return config.cost_scale * (r > 20 ? r : std::log1p(std::exp(r)));
    }
    return sigmoid(raw);
  }

  // h' for one action from the parent's recurrent projection gh = W_hh h + b_hh. Vectorized
  // array expressions (Eigen's exp and tanh for float): the gates dominate a step's time.
  template <typename Out>
  void gru(logic::ActionId action, const Eigen::Map<const Vector>& h, Out&& out) {
    const int n = config.hidden_size;
    DVR_DEMAND(action < images.num_actions(), "action " << action << " of " << images.num_actions());
    const auto gi = input_gates.col(action);
    rz = gi.head(2 * n).array() + gh.head(2 * n).array();
    rz = 1.0f / (1.0f + (-rz).exp());
    candidate = (gi.tail(n).array() + rz.head(n) * gh.tail(n).array()).tanh();
    out = ((1.0f - rz.tail(n)) * candidate + rz.tail(n) * h.array()).matrix();
  }

  void recurrent(const Hidden& parent) {
    const Eigen::Map<const Vector> h(parent.data(), config.hidden_size);
    gh.noalias() = w_hh * h;
    gh += b_hh;
  }
};

NetworkPredictor::NetworkPredictor(std::shared_ptr<const Network> network, SceneImages images)
    : impl_(std::make_unique<Impl>()) {
  DVR_DEMAND(network != nullptr, "NetworkPredictor without a network");
  Impl& m = *impl_;
  m.config = network->config();
  if (images.settings() != m.config.image) {
    throw core::Error("scene images of " + std::to_string(images.settings().resolution) + " px x " +
                      std::to_string(images.settings().channels) + " channels, the model expects " +
                      std::to_string(m.config.image.resolution) + " px x " + std::to_string(m.config.image.channels));
  }
  if (images.num_operator_keys() != m.config.num_operator_keys) {
    throw core::Error("scene images with " + std::to_string(images.num_operator_keys()) +
                      " operator keys, the model has " + std::to_string(m.config.num_operator_keys));
  }
  const std::vector<NamedArray> params = network->parameters();
  std::map<std::string, const NamedArray*> by_name;
  for (const auto& p : params) by_name[p.name] = &p;
  m.step = take(by_name, "step");
  const auto array = [&](const std::string& name) { return by_name.at(name); };
  const int h3 = 3 * m.config.hidden_size;
  m.w_ih = Eigen::Map<const MatrixR>(array("gru.weight_ih")->values.data(), h3, m.config.step_width);
  m.w_hh = Eigen::Map<const MatrixR>(array("gru.weight_hh")->values.data(), h3, m.config.hidden_size);
  m.b_ih = Eigen::Map<const Vector>(array("gru.bias_ih")->values.data(), h3);
  m.b_hh = Eigen::Map<const Vector>(array("gru.bias_hh")->values.data(), h3);
  for (std::size_t i = 0; i < m.config.head_widths.size(); ++i) m.head.push_back(take(by_name, "head" + std::to_string(i)));
  m.output = take(by_name, "output");
  m.network = std::move(network);
  m.images = std::move(images);
  m.gh.resize(h3);
  m.rz.resize(2 * m.config.hidden_size);
  m.candidate.resize(m.config.hidden_size);
}

NetworkPredictor::~NetworkPredictor() = default;

logic::PredictionKind NetworkPredictor::kind() const { return prediction_kind(impl_->config.variant); }

logic::PredictorState NetworkPredictor::initial(const logic::Task& task) {
  if (!impl_->encoded) impl_->encode(task);
  return impl_->root;
}

logic::Prediction NetworkPredictor::step(const logic::Task& task, const logic::PredictorState& parent,
                                         logic::ActionId action) {
  Impl& m = *impl_;
  const Hidden& h = m.parent_hidden(parent);
  m.recurrent(h);
  auto next = std::make_shared<Hidden>(static_cast<std::size_t>(m.config.hidden_size));
  Eigen::Map<Vector> out(next->data(), m.config.hidden_size);
  m.gru(action, Eigen::Map<const Vector>(h.data(), m.config.hidden_size), out);
  Vector y = out;
  for (const Layer& l : m.head) y = ((l.weight * y) + l.bias).cwiseMax(0.0f);
  const float raw = m.output.weight.row(0).dot(y) + m.output.bias(0);
  logic::Prediction p;
  p.value = m.activate(raw);
  p.state = std::move(next);
  return p;
}

std::vector<logic::Prediction> NetworkPredictor::step_batch(const logic::Task& task, const logic::PredictorState& parent,
                                                            const std::vector<logic::ActionId>& actions) {
  Impl& m = *impl_;
  std::vector<logic::Prediction> out(actions.size());
  if (actions.empty()) return out;
  const Hidden& h = m.parent_hidden(parent);
  m.recurrent(h);  // shared by all children
  const int n = m.config.hidden_size;
  const auto count = static_cast<Eigen::Index>(actions.size());
  const Eigen::Map<const Vector> hp(h.data(), n);
  m.batch_hidden.resize(n, count);
  for (Eigen::Index c = 0; c < count; ++c) {
    auto next = std::make_shared<Hidden>(static_cast<std::size_t>(n));
    Eigen::Map<Vector> col(next->data(), n);
    m.gru(actions[static_cast<std::size_t>(c)], hp, col);
    m.batch_hidden.col(c) = col;
    out[static_cast<std::size_t>(c)].state = std::move(next);
  }
  const Matrix* y = &m.batch_hidden;
  Matrix layer_out;
  for (const Layer& l : m.head) {
    layer_out = ((l.weight * *y).colwise() + l.bias).cwiseMax(0.0f);
    m.batch_y.swap(layer_out);
    y = &m.batch_y;
  }
  const Eigen::RowVectorXf raw = (m.output.weight.row(0) * *y).array() + m.output.bias(0);
  for (Eigen::Index c = 0; c < count; ++c) out[static_cast<std::size_t>(c)].value = m.activate(raw(c));
  return out;
}

double NetworkPredictor::encoding_seconds() const { return impl_->encoding_seconds; }
const SceneImages& NetworkPredictor::images() const { return impl_->images; }

}  // namespace dvr::learning
