#include "domains/pick_place/problem.h"

#include <set>

#include "domains/symbolic_domains.h"

namespace dvr::domains {
namespace pick_place {

const std::string* embedded_file(const std::string& name);  // generated (domains/pick_place/CMakeLists.txt)

const std::string& domain_text() { return *embedded_file("domain.pddl"); }

const logic::Domain& domain() {
  static const logic::Domain kDomain = logic::parse_domain(domain_text(), kDomainSource);
  return kDomain;
}

std::string problem_text(const std::vector<std::string>& boxes, const std::string& target) {
  if (boxes.empty()) throw core::InputError(core::InputLocation{"", 0, 0, "objects"}, "a pick-and-place problem needs at least one box");
  std::set<std::string> reserved;
  for (const auto& c : domain().constants) reserved.insert(c.name);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string key = "objects[" + std::to_string(i) + "].name";
    require_pddl_name(boxes[i], key);
    if (reserved.count(boxes[i])) {
      throw core::InputError(core::InputLocation{"", 0, 0, key}, "'" + boxes[i] + "' is a constant of the pick_place domain");
    }
    if (!seen.insert(boxes[i]).second) throw core::InputError(core::InputLocation{"", 0, 0, key}, "duplicate object '" + boxes[i] + "'");
  }
  if (!seen.count(target)) throw core::InputError(core::InputLocation{"", 0, 0, "goal"}, "target '" + target + "' is not one of the boxes");
  std::string text = "(define (problem pick_place_" + std::to_string(boxes.size()) + ")\n  (:domain pick_place)\n  (:objects";
  for (const auto& b : boxes) text += " " + b;
  text += " - box)\n  (:init (free left) (free right)";
  for (const auto& b : boxes) text += "\n    (on " + b + " table)";
  text += ")\n  (:goal (on " + target + " goal)))\n";
  return text;
}

logic::Task make_task(const std::vector<std::string>& boxes, const std::string& target) {
  const logic::Problem problem = logic::parse_problem(problem_text(boxes, target), "<generated pick_place problem>", domain());
  return logic::Task::ground(domain(), problem);
}

}  // namespace pick_place
}  // namespace dvr::domains
