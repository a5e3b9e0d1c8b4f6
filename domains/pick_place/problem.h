// Pick-and-place problems from a scene's boxes: every box starts on the table, both arms free,
// and the goal is "the target box rests on the goal surface". Arms, surfaces and grasp modes are
// constants of the shipped domain (domains/pick_place/domain.pddl, embedded in the binary).
// Names must be PDDL identifiers ([a-z][a-z0-9_-]*) distinct from the constants; violations
// throw core::InputError naming the offending object.
#pragma once

#include <string>
#include <vector>

#include "logic/pddl.h"
#include "logic/task.h"

namespace dvr::domains::pick_place {

constexpr const char* kDomainSource = "domains/pick_place/domain.pddl";

const std::string& domain_text();
const logic::Domain& domain();  // parsed once
std::string problem_text(const std::vector<std::string>& boxes, const std::string& target);
logic::Task make_task(const std::vector<std::string>& boxes, const std::string& target);

}  // namespace dvr::domains::pick_place
