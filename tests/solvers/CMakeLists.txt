# Solver layer tests. Each test file owner appends its own dvr_test block.
dvr_test(dvr_solvers_assembly_tests
  SOURCES assembly_test.cc
  DEPS dvr_solvers)
