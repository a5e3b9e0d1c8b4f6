# Module motion: KOMO-style path optimization (timing, features, kinematic switches, skills,
# bound levels, trajectories and their rendering).
dvr_library(dvr_motion
  SOURCES
    timing.cc
    features.cc
    path_problem.cc
    collisions.cc
    skills.cc
    bounds.cc
    scene.cc
    trajectory.cc
  PUBLIC_DEPS dvr_solvers dvr_kinematics dvr_geometry Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
