// The domains known by name at the symbolic level (PDDL text + problem generator), for verbs
// such as `dvr count` that need no geometry. Unknown names throw core::InputError listing the
// known ones.
#pragma once

#include <string>
#include <vector>

#include "core/registry.h"
#include "logic/task.h"

namespace dvr::domains {

// One object of a scene as the symbolic layer sees it.
struct SymbolicObject {
  std::string name;
  int faces = 4;  // side faces of its shape (used by pushing)
};

class SymbolicDomain {
 public:
  virtual ~SymbolicDomain() = default;
  virtual const std::string& domain_text() const = 0;
  virtual std::string domain_source() const = 0;  // e.g. "domains/pick_place/domain.pddl"
  // The goal concerns objects[0].
  virtual logic::Task make_task(const std::vector<SymbolicObject>& objects) const = 0;
  // Default object names ("b1".. for pick_place, "o1".. for pushing).
  virtual std::string object_name(int index) const = 0;
};

// Every domain folder registers its entry from its own files (DVR_REGISTER_SYMBOLIC_DOMAIN).
core::Registry<SymbolicDomain>& symbolic_domains();

struct SymbolicDomainRegistration {
  SymbolicDomainRegistration(const std::string& name, core::Registry<SymbolicDomain>::Factory factory,
                             const std::string& summary) {
    symbolic_domains().add(name, std::move(factory), summary);
  }
};

// Throws InputError(key = `what`) unless `name` is a PDDL identifier [a-z][a-z0-9_-]*.
void require_pddl_name(const std::string& name, const std::string& what);

}  // namespace dvr::domains
