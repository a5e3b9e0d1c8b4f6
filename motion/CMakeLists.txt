# Module motion: KOMO-style path optimization (timing, generic features, kinematic switches,
# motion worlds, bound levels, trajectories and their rendering). Domain skills live in domains/.
# The default bound options (solver attempts per level) are data, embedded at configure time so
# that dvr works from any directory.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/configs/bounds.yaml DVR_DEFAULT_BOUNDS_YAML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/configs/bounds.yaml)
configure_file(embedded_bounds.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_bounds.cc @ONLY)

dvr_library(dvr_motion
  SOURCES
    ${CMAKE_CURRENT_BINARY_DIR}/embedded_bounds.cc
    timing.cc
    features.cc
    path_problem.cc
    collisions.cc
    collision_policy.cc
    contact.cc
    quasi_static.cc
    motion_world.cc
    bounds.cc
    trajectory.cc
  PUBLIC_DEPS dvr_solvers dvr_kinematics dvr_geometry Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
