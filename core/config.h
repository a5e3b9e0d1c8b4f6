// Typed, location-aware access to YAML configuration and scene files (yaml-cpp underneath).
// Every failed access throws core::InputError naming file, line and key path, e.g.
//   solver.yaml:12: solver.options.max_iter: expected an integer, got "abc"
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/error.h"

namespace dvr::core {

class ConfigNode {
 public:
  // Parses a file; a YAML syntax error or a missing file throws InputError.
  static ConfigNode load_file(const std::string& path);
  // Parses text; `source_name` stands in for the file name in errors.
  static ConfigNode load_string(const std::string& text, const std::string& source_name);

  ConfigNode(YAML::Node node, std::string file, std::string key_path);

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }
  bool has(const std::string& key) const;

  // Required child of a map; throws when this is not a map or the key is missing.
  ConfigNode operator[](const std::string& key) const;
  // Child or nothing when absent (still throws when this node is not a map).
  std::optional<ConfigNode> find(const std::string& key) const;
  // Sequence access.
  std::size_t size() const;
  ConfigNode operator[](std::size_t index) const;
  std::vector<ConfigNode> items() const;  // elements of a sequence (throws otherwise)
  std::vector<std::string> keys() const;   // keys of a map in file order (throws otherwise)

  // Scalar conversions; T in {bool, int, long, double, std::string}.
  template <typename T>
  T as() const;
  template <typename T>
  T get(const std::string& key) const { return (*this)[key].as<T>(); }
  template <typename T>
  T get(const std::string& key, const T& fallback) const {
    auto child = find(key);
    return child ? child->as<T>() : fallback;
  }
  // A sequence of scalars; `expected_size` < 0 accepts any length.
  template <typename T>
  std::vector<T> as_vector(int expected_size = -1) const;

  // Throws naming the first key that is not in `allowed` (catches typos in files).
  void require_only_keys(const std::set<std::string>& allowed) const;

  // Throws InputError at this node with the given message.
  [[noreturn]] void fail(const std::string& message) const;

  InputLocation location() const;
  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }
  const YAML::Node& yaml() const { return node_; }
  std::string scalar_text() const;  // the raw text of a scalar ("" otherwise)

 private:
  std::string key_text(const YAML::Node& key) const;

  YAML::Node node_;
  std::string file_;
  std::string key_path_;
  YAML::Mark mark_;
};

template <>
std::string ConfigNode::as<std::string>() const;
template <>
long ConfigNode::as<long>() const;
template <>
int ConfigNode::as<int>() const;
template <>
double ConfigNode::as<double>() const;
template <>
bool ConfigNode::as<bool>() const;

}  // namespace dvr::core
