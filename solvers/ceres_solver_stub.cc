// Stand-in when Ceres is not in this build (DVR_WITH_CERES=OFF or not found).
#include "solvers/backends.h"

namespace dvr::solvers {

void register_ceres_backend(SolverRegistry& registry) {
  registry.add("ceres/auglag", [] { return make_unavailable_solver("ceres/auglag", "Ceres"); },
               "augmented Lagrangian around Ceres");
}

}  // namespace dvr::solvers
