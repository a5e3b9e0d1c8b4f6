# Solver layer tests. Each test file owner appends its own dvr_test block.
dvr_test(dvr_solvers_assembly_tests
  SOURCES assembly_test.cc
  DEPS dvr_solvers)

dvr_test(dvr_solvers_expression_tests
  SOURCES expression_test.cc
  DEPS dvr_solvers)

dvr_test(dvr_solvers_nlopt_tests
  SOURCES nlopt_solver_test.cc
  DEPS dvr_solvers)

# Ipopt backend and the finite-difference derivative checker (tests/testing/jacobian_check).
dvr_test(dvr_solvers_ipopt_tests
  SOURCES ipopt_solver_test.cc
  DEPS dvr_solvers)
dvr_test(dvr_testing_jacobian_check_tests
  SOURCES ../testing/jacobian_check_test.cc
  DEPS dvr_solvers)

dvr_test(dvr_solvers_problem_file_tests
  SOURCES problem_file_test.cc
  DEPS dvr_solvers)

dvr_test(dvr_solvers_problem_file_conformance_tests
  SOURCES problem_file_conformance_test.cc
  DEPS dvr_solvers)

dvr_test(dvr_solvers_ceres_tests
  SOURCES ceres_solver_test.cc
  DEPS dvr_solvers)

dvr_test(dvr_solvers_backend_policy_tests
  SOURCES backend_policy_test.cc
  DEPS dvr_solvers)

# Solver attempts as data (solvers/attempts.h) and each backend's own defaults.
dvr_test(dvr_solvers_attempts_tests
  SOURCES attempts_test.cc
  DEPS dvr_solvers)
