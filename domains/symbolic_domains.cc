#include "domains/symbolic_domains.h"

#include <cctype>


namespace dvr::domains {
core::Registry<SymbolicDomain>& symbolic_domains() {
  static core::Registry<SymbolicDomain> registry("domain");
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
