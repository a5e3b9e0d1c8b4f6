# The `dvr` executable. Each verb is one cmd_*.cc file listed here.
add_executable(dvr
  main.cc
)
target_link_libraries(dvr PRIVATE dvr_core CLI11::CLI11 nlohmann_json::nlohmann_json)
dvr_target_settings(dvr)
set_target_properties(dvr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
