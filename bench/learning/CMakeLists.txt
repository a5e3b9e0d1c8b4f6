dvr_bench(dvr_learning_bench SOURCES learning_bench.cc DEPS dvr_learning dvr_domains)
target_compile_definitions(dvr_learning_bench PRIVATE DVR_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
