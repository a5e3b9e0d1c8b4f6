# The NLP layer: programs, assembly, backends. Each backend has its own .cc; when its library
# is absent the *_stub.cc registers a stand-in that reports "not available in this build".
set(DVR_SOLVERS_SOURCES
  assembly.cc
  attempts.cc
  expression.cc
  problem_file.cc
  program.cc
  registry.cc
)
set(DVR_SOLVERS_DEPS dvr_core Eigen3::Eigen nlohmann_json::nlohmann_json)

if(DVR_WITH_IPOPT)
  list(APPEND DVR_SOLVERS_SOURCES ipopt_solver.cc)
  list(APPEND DVR_SOLVERS_DEPS PkgConfig::IPOPT)
else()
  list(APPEND DVR_SOLVERS_SOURCES ipopt_solver_stub.cc)
endif()
if(DVR_WITH_NLOPT)
  list(APPEND DVR_SOLVERS_SOURCES nlopt_solver.cc)
  list(APPEND DVR_SOLVERS_DEPS NLopt::nlopt)
else()
  list(APPEND DVR_SOLVERS_SOURCES nlopt_solver_stub.cc)
endif()
if(DVR_WITH_CERES)
  list(APPEND DVR_SOLVERS_SOURCES ceres_solver.cc)
  list(APPEND DVR_SOLVERS_DEPS Ceres::ceres)
else()
  list(APPEND DVR_SOLVERS_SOURCES ceres_solver_stub.cc)
endif()

dvr_library(dvr_solvers SOURCES ${DVR_SOLVERS_SOURCES} PUBLIC_DEPS dvr_core Eigen3::Eigen PRIVATE_DEPS ${DVR_SOLVERS_DEPS})
