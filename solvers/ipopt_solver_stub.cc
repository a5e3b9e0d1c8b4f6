// Stand-in when Ipopt is not in this build (DVR_WITH_IPOPT=OFF or not found).
#include "solvers/backends.h"

namespace dvr::solvers {

void register_ipopt_backend(SolverRegistry& registry) {
  registry.add("ipopt", [] { return make_unavailable_solver("ipopt", "Ipopt"); }, "Ipopt interior point");
}

}  // namespace dvr::solvers
