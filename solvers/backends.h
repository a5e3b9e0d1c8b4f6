// Registration hooks of the built-in backends. Each backend's .cc (or its stub when the library
// is absent) defines its function; solver_registry() calls them all once.
#pragma once

#include "solvers/solver.h"

namespace dvr::solvers {

void register_ipopt_backend(SolverRegistry& registry);   // "ipopt"
void register_nlopt_backends(SolverRegistry& registry);  // "nlopt/slsqp", "nlopt/auglag", "nlopt/mma", "nlopt/ccsaq", "nlopt/cobyla"
void register_ceres_backend(SolverRegistry& registry);   // "ceres/auglag"

// A stand-in registered under `id` when its library is not in this build: capabilities are
// empty and solve() returns Status::kUnsupported with "not available in this build".
std::unique_ptr<Solver> make_unavailable_solver(const std::string& id, const std::string& library);

}  // namespace dvr::solvers
