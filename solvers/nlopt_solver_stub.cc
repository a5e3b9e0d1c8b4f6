// Stand-in when NLopt is not in this build (DVR_WITH_NLOPT=OFF or not found).
#include "solvers/backends.h"

namespace dvr::solvers {

void register_nlopt_backends(SolverRegistry& registry) {
  for (const char* id : {"nlopt/slsqp", "nlopt/auglag", "nlopt/mma", "nlopt/ccsaq", "nlopt/cobyla"}) {
    std::string name = id;
    registry.add(name, [name] { return make_unavailable_solver(name, "NLopt"); }, "NLopt");
  }
}

}  // namespace dvr::solvers
