# A project outside dvr that extends it through its registries, from its own sources only:
# a shape type (ellipsoid), a solver backend (example/projected_gradient) and a search strategy
# (dfs), and an executable that runs a problem through each (main.cc). It uses the installed
# package:
#   cmake --install build --prefix /tmp/dvr
#   cmake -S examples/extension -B /tmp/ext -DCMAKE_PREFIX_PATH=/tmp/dvr && cmake --build /tmp/ext
#   /tmp/ext/dvr_extension        # exit 0 when every check passes
# scripts/check_package.sh does exactly this against a fresh install (docs/extending.md, "Using
# dvr from another project").
cmake_minimum_required(VERSION 3.24)
project(dvr_extension LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(dvr 0.1 REQUIRED)

add_executable(dvr_extension main.cc ellipsoid.cc projected_gradient.cc depth_first_search.cc)
# dvr::domains links every shipped domain whole (their registrations are static objects); the
# example only lists them, to show that the registrations survive linking.
target_link_libraries(dvr_extension PRIVATE dvr::geometry dvr::solvers dvr::logic dvr::planning dvr::domains)
target_compile_options(dvr_extension PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
