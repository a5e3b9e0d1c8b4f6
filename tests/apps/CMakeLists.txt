# Command-line tests: they run the built `dvr` binary (its path is a compile definition).
dvr_test(dvr_apps_solvers_cli_tests
  SOURCES cmd_solvers_test.cc
  DEPS dvr_solvers nlohmann_json::nlohmann_json)
target_compile_definitions(dvr_apps_solvers_cli_tests PRIVATE DVR_BINARY="$<TARGET_FILE:dvr>")
add_dependencies(dvr_apps_solvers_cli_tests dvr)

dvr_test(dvr_apps_count_world_cli_tests
  SOURCES cmd_count_world_test.cc
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(dvr_apps_count_world_cli_tests PRIVATE DVR_BINARY="$<TARGET_FILE:dvr>")
add_dependencies(dvr_apps_count_world_cli_tests dvr)

dvr_test(dvr_apps_render_cli_tests
  SOURCES cmd_render_test.cc
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(dvr_apps_render_cli_tests PRIVATE DVR_BINARY="$<TARGET_FILE:dvr>")
add_dependencies(dvr_apps_render_cli_tests dvr)

dvr_test(dvr_apps_motion_cli_tests
  SOURCES cmd_motion_test.cc
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(dvr_apps_motion_cli_tests PRIVATE DVR_BINARY="$<TARGET_FILE:dvr>")
add_dependencies(dvr_apps_motion_cli_tests dvr)

dvr_test(dvr_apps_scenes_cli_tests
  SOURCES cmd_scenes_test.cc
  DEPS)
target_compile_definitions(dvr_apps_scenes_cli_tests PRIVATE DVR_BINARY="$<TARGET_FILE:dvr>")
add_dependencies(dvr_apps_scenes_cli_tests dvr)
