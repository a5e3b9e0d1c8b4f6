cmake_minimum_required(VERSION 3.20)
project(dvr VERSION 0.1.0 LANGUAGES CXX)

# Task and motion planning in the logic-geometric programming style.
# Modules (dependencies point downward): apps -> domains -> planning -> learning -> logic,
# motion -> solvers -> geometry -> core (logic and motion do not know each other); apps -> viewer
# -> core (the 3-D plan viewer page, which reads the trajectory JSON that motion writes). Each module is one static library with explicit sources.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(DVR_WERROR "Treat warnings as errors (on in CI)" OFF)
option(DVR_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(DVR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DVR_BUILD_BENCH "Build the benchmarks" ON)
option(DVR_WITH_IPOPT "Build the Ipopt backend" ON)
option(DVR_WITH_NLOPT "Build the NLopt backends" ON)
option(DVR_WITH_CERES "Build the Ceres augmented-Lagrangian backend" ON)
option(DVR_WITH_KDL "Build the Orocos KDL comparison benchmark" ON)
option(DVR_WITH_TORCH "Build the learned predictor and training with libtorch" ON)
option(DVR_WITH_MPI "Build dvr datagen's MPI mode (mpirun) when MPI is found" ON)
option(DVR_FUZZ "Build the libFuzzer harnesses of fuzz/ instead of dvr (clang only, docs/fuzzing.md)" OFF)

# The fuzz build is a build directory of its own (scripts/fuzz.sh: build-fuzz, CC=clang
# CXX=clang++): every dvr library instrumented for libFuzzer with AddressSanitizer and UBSan, the
# harnesses, and nothing else (no dvr binary, tests, benchmarks, torch plugin or MPI).
if(DVR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DVR_FUZZ=ON needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  if(DVR_SANITIZE)
    message(FATAL_ERROR "DVR_FUZZ=ON brings its own sanitizers: leave DVR_SANITIZE off")
  endif()
  foreach(unused DVR_BUILD_TESTS DVR_BUILD_BENCH DVR_WITH_TORCH DVR_WITH_MPI)
    set(${unused} OFF)
  endforeach()
endif()

# Use ccache when the machine has it (developer speed only; never required).
find_program(DVR_CCACHE ccache)
if(DVR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${DVR_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# Install layout (`cmake --install build --prefix P`): libraries in P/lib, headers in
# P/include/dvr/<layer>/ (included as "solvers/solver.h"), the package files in P/lib/cmake/dvr
# (find_package(dvr), targets dvr::<layer>), the dvr binary in P/bin and its data in P/share/dvr.
include(GNUInstallDirs)
set(DVR_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/dvr)
set(DVR_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/dvr)
set(DVR_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/dvr)
include(DvrHelpers)
include(DvrDependencies)

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(solvers)
add_subdirectory(motion)
add_subdirectory(logic)
add_subdirectory(learning)
add_subdirectory(planning)
add_subdirectory(domains)
if(DVR_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(viewer)
  add_subdirectory(apps)
  include(DvrInstall)
endif()

if(DVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DVR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
