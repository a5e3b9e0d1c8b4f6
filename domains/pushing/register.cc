// Registration of the pushing domain (symbolic side: `dvr count --domain pushing`).
#include "core/error.h"
#include "domains/pushing/problem.h"
#include "domains/symbolic_domains.h"

namespace dvr::domains::pushing {
namespace {

class PushingSymbolic : public SymbolicDomain {
 public:
  const std::string& domain_text() const override { return pushing::domain_text(); }
  std::string domain_source() const override { return kDomainSource; }
  logic::Task make_task(const std::vector<SymbolicObject>& objects) const override {
    DVR_DEMAND(!objects.empty(), "no objects");
    std::vector<PushObject> push_objects;
    for (const auto& o : objects) push_objects.push_back(PushObject{o.name, o.faces});
    return pushing::make_task(push_objects, objects[0].name);
  }
  std::string object_name(int index) const override { return "o" + std::to_string(index + 1); }
};

const SymbolicDomainRegistration kSymbolic(
    "pushing", [] { return std::make_unique<PushingSymbolic>(); },
    "one arm, a hook with two parts, objects with F side faces, one or two pushes");

}  // namespace
}  // namespace dvr::domains::pushing
