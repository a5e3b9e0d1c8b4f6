// Pushing problems from a scene's objects: one hook (two parts) on the table, every object with
// as many side faces as its shape has (4 for a box, 3 for a triangular prism, 5 for a pentagonal
// prism); the goal is "the target object is at its goal pose". The domain file is
// domains/pushing/domain.pddl (embedded in the binary). Bad names or face counts (< 1) throw
// core::InputError.
#pragma once

#include <string>
#include <vector>

#include "logic/pddl.h"
#include "logic/task.h"

namespace dvr::domains::pushing {

constexpr const char* kDomainSource = "domains/pushing/domain.pddl";

struct PushObject {
  std::string name;
  int faces = 4;
};

const std::string& domain_text();
const logic::Domain& domain();  // parsed once
std::string problem_text(const std::vector<PushObject>& objects, const std::string& target);
logic::Task make_task(const std::vector<PushObject>& objects, const std::string& target);

}  // namespace dvr::domains::pushing
