#include "domains/symbolic_domains.h"

#include <cctype>

#include "domains/pick_place/problem.h"
#include "domains/pushing/problem.h"

namespace dvr::domains {
namespace {

class PickPlaceSymbolic : public SymbolicDomain {
 public:
  const std::string& domain_text() const override { return pick_place::domain_text(); }
  std::string domain_source() const override { return pick_place::kDomainSource; }
  logic::Task make_task(const std::vector<SymbolicObject>& objects) const override {
    DVR_DEMAND(!objects.empty(), "no objects");
    std::vector<std::string> names;
    for (const auto& o : objects) names.push_back(o.name);
    return pick_place::make_task(names, names[0]);
  }
  std::string object_name(int index) const override { return "b" + std::to_string(index + 1); }
};

class PushingSymbolic : public SymbolicDomain {
 public:
  const std::string& domain_text() const override { return pushing::domain_text(); }
  std::string domain_source() const override { return pushing::kDomainSource; }
  logic::Task make_task(const std::vector<SymbolicObject>& objects) const override {
    DVR_DEMAND(!objects.empty(), "no objects");
    std::vector<pushing::PushObject> push_objects;
    for (const auto& o : objects) push_objects.push_back(pushing::PushObject{o.name, o.faces});
    return pushing::make_task(push_objects, objects[0].name);
  }
  std::string object_name(int index) const override { return "o" + std::to_string(index + 1); }
};

}  // namespace

const core::Registry<SymbolicDomain>& symbolic_domains() {
  static const core::Registry<SymbolicDomain> registry = [] {
    core::Registry<SymbolicDomain> r("domain");
    r.add("pick_place", [] { return std::make_unique<PickPlaceSymbolic>(); },
          "two arms, boxes, surfaces table and goal, grasp modes 1..4");
    r.add("pushing", [] { return std::make_unique<PushingSymbolic>(); },
          "one arm, a hook with two parts, objects with F side faces, one or two pushes");
    return r;
  }();
  return registry;
}

void require_pddl_name(const std::string& name, const std::string& what) {
  bool ok = !name.empty() && std::islower(static_cast<unsigned char>(name[0]));
  for (char c : name) {
    ok = ok && (std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) ||
                c == '_' || c == '-');
  }
  if (!ok) {
    throw core::InputError(core::InputLocation{"", 0, 0, what},
                           core::expected_got("a PDDL name [a-z][a-z0-9_-]*", "'" + name + "'"));
  }
}

}  // namespace dvr::domains
