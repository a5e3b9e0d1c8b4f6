// Container layout (all integers little-endian; dvr targets x86-64 / little-endian hosts):
//   [0, 8)    signature "DVRMODEL"
//   [8, 12)   u32 format version
//   [12, 20)  u64 header length L
//   [20, 20+L) header: JSON {kind, config (YAML text of the model section), image, metadata,
//             tensors: [{name, shape, offset}], blobs: [{name, offset, size}], payload_size, ...}
//   then      payload_size bytes: tensors as float32 and blobs, at their offsets
//   last 8    u64 FNV-1a 64 of every preceding byte
#include "learning/model_file.h"

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_number.h"

namespace dvr::learning {

namespace {

constexpr char kSignature[8] = {'D', 'V', 'R', 'M', 'O', 'D', 'E', 'L'};
constexpr std::size_t kFixedHead = 20;
constexpr std::size_t kTail = 8;

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T>
T get(const std::string& in, std::size_t offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof(T));
  return value;
}

struct Container {
  nlohmann::ordered_json header;
  std::vector<NamedArray> tensors;
  std::map<std::string, std::string> blobs;
};

std::string encode(Container c) {
  std::string payload;
  nlohmann::ordered_json tensors = nlohmann::ordered_json::array();
  for (const auto& t : c.tensors) {
    tensors.push_back({{"name", t.name}, {"shape", t.shape}, {"offset", payload.size()}});
    payload.append(reinterpret_cast<const char*>(t.values.data()), t.values.size() * sizeof(float));
  }
  nlohmann::ordered_json blobs = nlohmann::ordered_json::array();
  for (const auto& kv : c.blobs) {
    blobs.push_back({{"name", kv.first}, {"offset", payload.size()}, {"size", kv.second.size()}});
    payload += kv.second;
  }
  c.header["tensors"] = tensors;
  c.header["blobs"] = blobs;
  c.header["payload_size"] = payload.size();
  const std::string header = c.header.dump();
  std::string out(kSignature, sizeof kSignature);
  put<std::uint32_t>(out, kModelFormatVersion);
  put<std::uint64_t>(out, header.size());
  out += header;
  out += payload;
  put<std::uint64_t>(out, fnv1a(out.data(), out.size()));
  return out;
}

Container decode(const std::string& path, const std::string& expected_kind) {
  const std::string bytes = core::read_file(path);
  auto fail = [&](const std::string& message) -> void {
    throw core::InputError({path, 0, 0, ""}, message + " (expected a dvr " + expected_kind + " file, see docs/datasets.md)");
  };
  if (bytes.size() >= sizeof kSignature && std::memcmp(bytes.data(), kSignature, sizeof kSignature) != 0) {
    fail("not a dvr model file (no DVRMODEL signature)");
  }
  if (bytes.size() < kFixedHead + kTail) fail("truncated file (" + std::to_string(bytes.size()) + " bytes)");
  const auto version = get<std::uint32_t>(bytes, 8);
  if (version != static_cast<std::uint32_t>(kModelFormatVersion)) {
    fail("format version " + std::to_string(version) + ", this build reads version " + std::to_string(kModelFormatVersion));
  }
  const auto header_size = get<std::uint64_t>(bytes, 12);
  if (header_size > bytes.size() - kFixedHead - kTail) fail("truncated file (" + std::to_string(bytes.size()) + " bytes)");
  Container c;
  try {
    c.header = nlohmann::ordered_json::parse(bytes.begin() + kFixedHead,
                                             bytes.begin() + static_cast<std::ptrdiff_t>(kFixedHead + header_size));
  } catch (const nlohmann::json::exception&) {
    fail("corrupt header");
  }
  std::uint64_t payload_size = 0;
  try {
    payload_size = core::json_integer<std::uint64_t>(c.header.at("payload_size"));
  } catch (const nlohmann::json::exception&) {
    fail("corrupt header (no payload size)");
  }
  const std::uint64_t expected_size = kFixedHead + header_size + payload_size + kTail;
  if (bytes.size() < expected_size) {
    fail("truncated file (" + std::to_string(bytes.size()) + " of " + std::to_string(expected_size) + " bytes)");
  }
  if (bytes.size() > expected_size) {
    fail("trailing data (" + std::to_string(bytes.size()) + " bytes, " + std::to_string(expected_size) + " expected)");
  }
  const std::size_t body = bytes.size() - kTail;
  if (get<std::uint64_t>(bytes, body) != fnv1a(bytes.data(), body)) fail("corrupt file (checksum mismatch)");
  const std::string kind = c.header.value("kind", "");
  if (kind != expected_kind) fail("this is a dvr " + (kind.empty() ? std::string("?") : kind) + " file");
  const std::size_t payload = kFixedHead + header_size;
  try {
    for (const auto& t : c.header.at("tensors")) {
      NamedArray a;
      a.name = t.at("name").get<std::string>();
      if (!t.at("shape").is_array()) fail("corrupt header (tensor " + a.name + ": shape is not an array)");
      for (const auto& d : t.at("shape")) a.shape.push_back(core::json_integer<std::int64_t>(d));
      // The element count, checked against the payload dimension by dimension: the product of
      // the shape could overflow 64 bits and wrap to a small number.
      const std::uint64_t max_count = payload_size / sizeof(float);
      std::uint64_t count = 1;
      for (auto d : a.shape) {
        if (d < 0) fail("negative dimension in " + a.name);
        const auto n = static_cast<std::uint64_t>(d);
        if (n != 0 && count > max_count / n) fail("tensor " + a.name + " out of bounds");
        count *= n;
      }
      const auto offset = core::json_integer<std::uint64_t>(t.at("offset"));
      if (offset > payload_size || count * sizeof(float) > payload_size - offset) fail("tensor " + a.name + " out of bounds");
      a.values.resize(count);
      // (memcpy with the null data() of an empty vector is undefined even for 0 bytes.)
      if (count > 0) std::memcpy(a.values.data(), bytes.data() + payload + offset, count * sizeof(float));
      c.tensors.push_back(std::move(a));
    }
    for (const auto& b : c.header.at("blobs")) {
      const auto offset = core::json_integer<std::uint64_t>(b.at("offset"));
      const auto size = core::json_integer<std::uint64_t>(b.at("size"));
      if (offset > payload_size || size > payload_size - offset) fail("blob out of bounds");
      c.blobs[b.at("name").get<std::string>()] = bytes.substr(payload + offset, size);
    }
  } catch (const nlohmann::json::exception&) {
    fail("corrupt header (tensor table)");
  }
  return c;
}

nlohmann::ordered_json image_json(const ImageSettings& s) {
  return {{"resolution", s.resolution}, {"channels", s.channels}};
}

ModelConfig config_of(const Container& c, const std::string& path) {
  std::string yaml;
  try {
    yaml = c.header.at("config").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    throw core::InputError({path, 0, 0, "config"}, "missing model config");
  }
  return parse_model_config(core::ConfigNode::load_string(yaml, path + ":config"));
}

}  // namespace

void save_model(const std::string& path, const Network& network, const std::map<std::string, std::string>& metadata) {
  Container c;
  c.header["kind"] = "model";
  c.header["config"] = model_config_yaml(network.config());
  c.header["image"] = image_json(network.config().image);
  c.header["metadata"] = metadata;
  c.tensors = network.parameters();
  core::write_file_atomically(path, encode(std::move(c)), true);
}

Model load_model(const std::string& path) {
  const Container c = decode(path, "model");
  Model m;
  m.config = config_of(c, path);
  try {
    m.metadata = c.header.value("metadata", std::map<std::string, std::string>{});
  } catch (const nlohmann::json::exception&) {
    throw core::InputError({path, 0, 0, "metadata"}, "expected a map of strings");
  }
  m.network = std::make_shared<Network>(m.config, 0);
  m.network->set_parameters(c.tensors, path);
  return m;
}

namespace {

nlohmann::ordered_json config_json(const ModelConfig& c) {
  return {{"variant", variant_name(c.variant)},
          {"operator_keys", c.num_operator_keys},
          {"image", image_json(c.image)},
          {"encoder",
           {{"conv_channels", c.conv_channels},
            {"kernel_size", c.kernel_size},
            {"pool_size", c.pool_size},
            {"width", c.encoder_width}}},
          {"step_width", c.step_width},
          {"hidden_size", c.hidden_size},
          {"head_widths", c.head_widths},
          {"cost_scale", c.cost_scale}};
}

}  // namespace

std::string model_info_json(const Model& model, const std::string& path) {
  nlohmann::ordered_json out;
  out["file"] = path;
  out["format_version"] = kModelFormatVersion;
  out["variant"] = variant_name(model.config.variant);
  out["prediction"] = model.config.variant == Variant::kCost ? "cost" : "probability";
  out["uses_goal"] = model.config.uses_goal();
  out["image"] = image_json(model.config.image);
  out["config"] = config_json(model.config);
  out["parameters"] = model.network->num_parameters();
  nlohmann::ordered_json tensors = nlohmann::ordered_json::array();
  for (const auto& t : model.network->parameters()) tensors.push_back({{"name", t.name}, {"shape", t.shape}});
  out["tensors"] = tensors;
  out["metadata"] = model.metadata;
  return out.dump();
}

std::string model_info_text(const Model& model, const std::string& path) {
  const ModelConfig& c = model.config;
  std::ostringstream out;
  out << path << ": dvr model (format " << kModelFormatVersion << "), variant " << variant_name(c.variant)
      << (c.uses_goal() ? "" : " (goal-independent)") << "\n";
  out << "  images: " << c.image.channels << " x " << c.image.resolution << " x " << c.image.resolution
      << ", operator keys: " << c.num_operator_keys << "\n";
  out << "  encoder: conv";
  for (int ch : c.conv_channels) out << " " << ch;
  out << " (" << c.kernel_size << "x" << c.kernel_size << ", pool " << c.pool_size << "), dense " << c.encoder_width
      << "\n";
  out << "  step: dense " << c.step_width << ", GRU " << c.hidden_size << ", head";
  if (c.head_widths.empty()) out << " -";
  for (int w : c.head_widths) out << " " << w;
  out << ", output " << (c.variant == Variant::kCost ? "softplus" : "sigmoid") << "\n";
  out << "  parameters: " << model.network->num_parameters() << "\n";
  for (const auto& kv : model.metadata) out << "  " << kv.first << ": " << kv.second << "\n";
  return out.str();
}

constexpr const char* kBestPrefix = "best/";  // checkpoint tensors of the selected epoch

void write_checkpoint(const std::string& path, const Checkpoint& checkpoint) {
  Container c;
  c.header["kind"] = "checkpoint";
  c.header["config"] = model_config_yaml(checkpoint.config);
  c.header["image"] = image_json(checkpoint.config.image);
  c.header["epochs_done"] = checkpoint.epochs_done;
  c.header["fingerprint"] = checkpoint.fingerprint;
  c.header["history"] = checkpoint.history_json;
  c.tensors = checkpoint.parameters;
  for (NamedArray a : checkpoint.best_parameters) {
    a.name = kBestPrefix + a.name;
    c.tensors.push_back(std::move(a));
  }
  c.blobs["optimizer"] = checkpoint.optimizer_state;
  core::write_file_atomically(path, encode(std::move(c)), true);
}

Checkpoint read_checkpoint(const std::string& path) {
  const Container c = decode(path, "checkpoint");
  Checkpoint k;
  k.config = config_of(c, path);
  for (const NamedArray& a : c.tensors) {
    if (a.name.rfind(kBestPrefix, 0) == 0) {
      k.best_parameters.push_back(a);
      k.best_parameters.back().name = a.name.substr(std::string(kBestPrefix).size());
    } else {
      k.parameters.push_back(a);
    }
  }
  try {
    k.epochs_done = core::json_integer<int>(c.header.at("epochs_done"));
    k.fingerprint = c.header.at("fingerprint").get<std::string>();
    k.history_json = c.header.at("history").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    throw core::InputError({path, 0, 0, ""}, "corrupt checkpoint header (expected epochs_done, fingerprint, history)");
  }
  auto it = c.blobs.find("optimizer");
  if (it == c.blobs.end()) throw core::InputError({path, 0, 0, "optimizer"}, "missing optimizer state");
  k.optimizer_state = it->second;
  return k;
}

}  // namespace dvr::learning
