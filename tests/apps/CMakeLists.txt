# Command-line tests: they run the built `dvr` binary (its path is a compile definition).
function(dvr_cli_test name source)
  dvr_test(${name} SOURCES ${source} DEPS nlohmann_json::nlohmann_json ${ARGN})
  target_compile_definitions(${name} PRIVATE DVR_BINARY="$<TARGET_FILE:dvr>")
  add_dependencies(${name} dvr)
endfunction()

dvr_cli_test(dvr_apps_solvers_cli_tests cmd_solvers_test.cc dvr_solvers)
dvr_cli_test(dvr_apps_count_world_cli_tests cmd_count_world_test.cc)
dvr_cli_test(dvr_apps_render_cli_tests cmd_render_test.cc)
dvr_cli_test(dvr_apps_motion_cli_tests cmd_motion_test.cc)
dvr_cli_test(dvr_apps_plan_cli_tests cmd_plan_test.cc dvr_geometry)
dvr_cli_test(dvr_apps_scenes_cli_tests cmd_scenes_test.cc)
dvr_cli_test(dvr_apps_eval_cli_tests cmd_eval_test.cc)
dvr_cli_test(dvr_apps_datagen_cli_tests cmd_datagen_test.cc dvr_learning)
# The viewer in headless Chromium (scripts/packages.txt installs chromium; without it the test
# calls GTEST_SKIP, which gtest_discover_tests reports to ctest as skipped); DVR_VIEWER_AVAILABLE:
# this build embedded the viewer's script.
dvr_cli_test(dvr_apps_view_cli_tests cmd_view_test.cc dvr_geometry Eigen3::Eigen)
target_compile_definitions(dvr_apps_view_cli_tests PRIVATE DVR_VIEWER_AVAILABLE=$<BOOL:${DVR_VIEWER_AVAILABLE}>)
if(DVR_WITH_MPI AND MPIEXEC_EXECUTABLE)
  # --oversubscribe: two ranks on any machine; --allow-run-as-root: CI runs as root; shared
  # memory only, without the single-copy mechanism that containers often forbid (ptrace).
  set(DVR_TEST_MPIRUN "${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe --mca btl self,vader --mca btl_vader_single_copy_mechanism none")
  target_compile_definitions(dvr_apps_datagen_cli_tests PRIVATE DVR_MPIRUN="${DVR_TEST_MPIRUN}")
  target_compile_definitions(dvr_apps_eval_cli_tests PRIVATE DVR_MPIRUN="${DVR_TEST_MPIRUN}")
endif()
