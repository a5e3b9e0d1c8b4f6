# Solver backends side by side on scalable sparse problems (a plain executable printing tables;
# the problems are the header-only ones of tests/testing/scalable_problems.h).
add_executable(dvr_solvers_bench solvers_bench.cc)
target_link_libraries(dvr_solvers_bench PRIVATE dvr_solvers dvr_core CLI11::CLI11)
dvr_target_settings(dvr_solvers_bench)
