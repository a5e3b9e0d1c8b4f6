add_executable(motion_bench motion_bench.cc)
target_link_libraries(motion_bench PRIVATE dvr_motion CLI11::CLI11)
dvr_target_settings(motion_bench)
target_compile_definitions(motion_bench PRIVATE DVR_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
