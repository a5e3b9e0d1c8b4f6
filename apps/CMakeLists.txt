# The `dvr` executable. Each verb is one cmd_*.cc file listed here.
add_executable(dvr
  main.cc
  cmd_solvers.cc
  cmd_render.cc
  cmd_count.cc
  cmd_world.cc
  cmd_motion.cc
  cmd_model.cc
)
target_link_libraries(dvr PRIVATE dvr_learning dvr_motion dvr_kinematics dvr_solvers dvr_geometry dvr_domains dvr_core CLI11::CLI11 nlohmann_json::nlohmann_json)
dvr_target_settings(dvr)
set_target_properties(dvr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `dvr solvers compare` finds the shipped problem files from any working directory of a checkout.
set_source_files_properties(cmd_solvers.cc PROPERTIES COMPILE_DEFINITIONS DVR_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
