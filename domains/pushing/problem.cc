#include "domains/pushing/problem.h"

#include <set>

#include "domains/symbolic_domains.h"

namespace dvr::domains {
namespace pushing {

const std::string* embedded_file(const std::string& name);  // generated (domains/pushing/CMakeLists.txt)

const std::string& domain_text() { return *embedded_file("domain.pddl"); }

const logic::Domain& domain() {
  static const logic::Domain kDomain = logic::parse_domain(domain_text(), kDomainSource);
  return kDomain;
}

std::string problem_text(const std::vector<PushObject>& objects, const std::string& target) {
  if (objects.empty()) throw core::InputError(core::InputLocation{"", 0, 0, "objects"}, "a pushing problem needs at least one object");
  const std::set<std::string> reserved = {"hook", "hook_shaft", "hook_blade"};
  std::set<std::string> seen;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string key = "objects[" + std::to_string(i) + "]";
    require_pddl_name(objects[i].name, key + ".name");
    if (reserved.count(objects[i].name)) {
      throw core::InputError(core::InputLocation{"", 0, 0, key + ".name"}, "'" + objects[i].name + "' names the hook or one of its parts");
    }
    if (!seen.insert(objects[i].name).second) {
      throw core::InputError(core::InputLocation{"", 0, 0, key + ".name"}, "duplicate object '" + objects[i].name + "'");
    }
    if (objects[i].faces < 1) {
      throw core::InputError(core::InputLocation{"", 0, 0, key + ".faces"},
                             core::expected_got("at least 1 side face", std::to_string(objects[i].faces)));
    }
  }
  if (!seen.count(target)) throw core::InputError(core::InputLocation{"", 0, 0, "goal"}, "target '" + target + "' is not one of the objects");
  std::string text = "(define (problem pushing_" + std::to_string(objects.size()) + ")\n  (:domain pushing)\n";
  text += "  (:objects hook - tool hook_shaft hook_blade - part";
  for (const auto& o : objects) text += " " + o.name;
  text += " - movable";
  for (const auto& o : objects) {
    for (int f = 1; f <= o.faces; ++f) text += " " + o.name + "_f" + std::to_string(f);
  }
  text += " - face)\n  (:init (hand-empty) (part-of hook_shaft hook) (part-of hook_blade hook)";
  for (const auto& o : objects) {
    for (int f = 1; f <= o.faces; ++f) text += "\n    (face-of " + o.name + "_f" + std::to_string(f) + " " + o.name + ")";
  }
  text += ")\n  (:goal (at-goal " + target + ")))\n";
  return text;
}

logic::Task make_task(const std::vector<PushObject>& objects, const std::string& target) {
  const logic::Problem problem = logic::parse_problem(problem_text(objects, target), "<generated pushing problem>", domain());
  return logic::Task::ground(domain(), problem);
}

}  // namespace pushing
}  // namespace dvr::domains
