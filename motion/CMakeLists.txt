# Module motion: KOMO-style path optimization (timing, generic features, kinematic switches,
# motion worlds, bound levels, trajectories and their rendering). Domain skills live in domains/.
dvr_library(dvr_motion
  SOURCES
    timing.cc
    features.cc
    path_problem.cc
    collisions.cc
    motion_world.cc
    bounds.cc
    trajectory.cc
  PUBLIC_DEPS dvr_solvers dvr_kinematics dvr_geometry Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
