#include "core/config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/atomic_file.h"

namespace dvr::core {
namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a sequence";
  return quoted(node.Scalar());
}

bool parse_integer(const std::string& text, long* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  long value = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  *out = value;
  return true;
}

bool parse_double(const std::string& text, double* out) {
  if (text == ".inf" || text == ".Inf" || text == "+.inf" || text == "inf") {
    *out = std::numeric_limits<double>::infinity();
    return true;
  }
  if (text == "-.inf" || text == "-.Inf" || text == "-inf") {
    *out = -std::numeric_limits<double>::infinity();
    return true;
  }
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  double value = std::strtod(text.c_str(), &end);
  if (errno == ERANGE || end != text.c_str() + text.size() || std::isnan(value)) return false;
  *out = value;
  return true;
}

}  // namespace

// The text of a map key. YAML allows any node as a key ("{[a, b]: 1}", "? {a: 1}"), dvr files use
// scalars only: yaml-cpp's own conversion would throw its bad-conversion exception here.
std::string ConfigNode::key_text(const YAML::Node& key) const {
  if (key.IsScalar()) return key.Scalar();
  if (key.IsNull()) return "null";  // "~: 1", "null: 1" (as yaml-cpp spells it)
  const YAML::Mark m = key.Mark();
  throw InputError({file_, m.is_null() ? 0 : m.line + 1, 0, key_path_},
                   expected_got("a plain key", describe(key) + " as a key"));
}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string key_path)
    : node_(std::move(node)), file_(std::move(file)), key_path_(std::move(key_path)) {
  if (node_.IsDefined()) mark_ = node_.Mark();
}

ConfigNode ConfigNode::load_file(const std::string& path) { return load_string(read_file(path), path); }

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& source_name) {
  try {
    return ConfigNode(YAML::Load(text), source_name, "");
  } catch (const YAML::Exception& e) {
    throw InputError({source_name, e.mark.line + 1, e.mark.column + 1, ""},
                     "YAML syntax error: " + e.msg);
  }
}

InputLocation ConfigNode::location() const {
  int line = mark_.is_null() ? 0 : mark_.line + 1;
  int column = mark_.is_null() ? 0 : mark_.column + 1;
  return {file_, line, column, key_path_};
}

void ConfigNode::fail(const std::string& message) const {
  InputLocation loc = location();
  loc.column = 0;  // line and key are enough for a reader, columns add noise
  throw InputError(loc, message);
}

bool ConfigNode::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

std::optional<ConfigNode> ConfigNode::find(const std::string& key) const {
  if (is_null()) return std::nullopt;
  if (!node_.IsMap()) fail(expected_got("a map", describe(node_)));
  YAML::Node child = node_[key];
  if (!child.IsDefined()) return std::nullopt;
  std::string path = key_path_.empty() ? key : key_path_ + "." + key;
  return ConfigNode(child, file_, path);
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  auto child = find(key);
  if (!child) {
    std::string path = key_path_.empty() ? key : key_path_ + "." + key;
    InputLocation loc = location();
    loc.column = 0;
    loc.key = path;
    throw InputError(loc, "missing required key");
  }
  return *child;
}

std::size_t ConfigNode::size() const {
  if (!node_.IsSequence()) fail(expected_got("a sequence", describe(node_)));
  return node_.size();
}

ConfigNode ConfigNode::operator[](std::size_t index) const {
  if (index >= size()) fail("index " + std::to_string(index) + " out of range");
  return ConfigNode(node_[index], file_, key_path_ + "[" + std::to_string(index) + "]");
}

std::vector<ConfigNode> ConfigNode::items() const {
  std::vector<ConfigNode> out;
  std::size_t n = size();
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back((*this)[i]);
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  if (!node_.IsMap()) fail(expected_got("a map", describe(node_)));
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(key_text(kv.first));
  return out;
}

void ConfigNode::require_only_keys(const std::set<std::string>& allowed) const {
  for (const auto& key : keys()) {
    if (allowed.count(key) == 0) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      std::string path = key_path_.empty() ? key : key_path_ + "." + key;
      YAML::Mark m;
      for (const auto& kv : node_) {
        if (key_text(kv.first) == key) m = kv.first.Mark();
      }
      throw InputError({file_, m.is_null() ? 0 : m.line + 1, 0, path},
                       "unknown key (expected one of: " + known + ")");
    }
  }
}

std::string ConfigNode::scalar_text() const { return node_.IsScalar() ? node_.Scalar() : std::string(); }

template <>
std::string ConfigNode::as<std::string>() const {
  if (!node_.IsScalar()) fail(expected_got("a string", describe(node_)));
  return node_.Scalar();
}

template <>
long ConfigNode::as<long>() const {
  long value = 0;
  if (!node_.IsScalar() || !parse_integer(node_.Scalar(), &value)) {
    fail(expected_got("an integer", describe(node_)));
  }
  return value;
}

template <>
int ConfigNode::as<int>() const {
  long value = as<long>();
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    fail(expected_got("an integer in the 32-bit range", describe(node_)));
  }
  return static_cast<int>(value);
}

template <>
double ConfigNode::as<double>() const {
  double value = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), &value)) {
    fail(expected_got("a number", describe(node_)));
  }
  return value;
}

template <>
bool ConfigNode::as<bool>() const {
  if (node_.IsScalar()) {
    const std::string& s = node_.Scalar();
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  }
  fail(expected_got("a boolean (true or false)", describe(node_)));
}

template <typename T>
std::vector<T> ConfigNode::as_vector(int expected_size) const {
  if (!node_.IsSequence()) {
    fail(expected_got(expected_size >= 0 ? "a sequence of " + std::to_string(expected_size) + " values"
                                         : "a sequence",
                      describe(node_)));
  }
  if (expected_size >= 0 && static_cast<int>(node_.size()) != expected_size) {
    fail(expected_got("a sequence of " + std::to_string(expected_size) + " values",
                      std::to_string(node_.size()) + " values"));
  }
  std::vector<T> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].as<T>());
  return out;
}

template std::vector<double> ConfigNode::as_vector<double>(int) const;
template std::vector<int> ConfigNode::as_vector<int>(int) const;
template std::vector<long> ConfigNode::as_vector<long>(int) const;
template std::vector<std::string> ConfigNode::as_vector<std::string>(int) const;
template std::vector<bool> ConfigNode::as_vector<bool>(int) const;

}  // namespace dvr::core
