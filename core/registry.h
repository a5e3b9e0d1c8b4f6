// A name-keyed registry of factories, one per pluggable kind (shapes, solver backends, search
// strategies, domains). Configuration picks implementations by name; an unknown name is an
// InputError listing the known ones.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"

namespace dvr::core {

// Registry<Base, Args...>: factories `std::unique_ptr<Base>(Args...)` keyed by name.
// Each kind keeps one registry object (usually a function-local static); registration is explicit
// (a function that adds the built-in entries) so that static-library linking cannot drop it.
template <typename Base, typename... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Base>(Args...)>;

  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  // Adds a factory; registering the same name twice is a programming error.
  void add(const std::string& name, Factory factory, std::string summary = "") {
    DVR_DEMAND(!name.empty(), "empty " << kind_ << " name");
    DVR_DEMAND(entries_.count(name) == 0, kind_ << " '" << name << "' registered twice");
    entries_[name] = Entry{std::move(factory), std::move(summary)};
  }

  bool contains(const std::string& name) const { return entries_.count(name) != 0; }

  // Creates an instance; unknown names throw InputError(key = `key_for_errors`).
  std::unique_ptr<Base> create(const std::string& name, Args... args,
                               const InputLocation& where = {}) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) {
      throw InputError(where, "unknown " + kind_ + " '" + name + "' (known: " + joined_names() + ")");
    }
    return it->second.factory(std::forward<Args>(args)...);
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& kv : entries_) out.push_back(kv.first);
    return out;
  }
  const std::string& summary(const std::string& name) const { return entries_.at(name).summary; }
  const std::string& kind() const { return kind_; }

  std::string joined_names() const {
    std::string out;
    for (const auto& kv : entries_) out += (out.empty() ? "" : ", ") + kv.first;
    return out;
  }

 private:
  struct Entry {
    Factory factory;
    std::string summary;
  };
  std::string kind_;
  std::map<std::string, Entry> entries_;
};

}  // namespace dvr::core
