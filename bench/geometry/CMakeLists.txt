# Benchmarks of module geometry (run by hand, never by ctest).
dvr_bench(dvr_geometry_bench SOURCES geometry_bench.cc DEPS dvr_geometry)
