# Learning tests: suites are named Learning* so that `ctest -R Learning` selects them. Tests that
# need the network skip (GTEST_SKIP) in a build without libtorch.
dvr_test(dvr_learning_tests
  SOURCES
    targets_test.cc
    dataset_test.cc
    dataset_summary_test.cc
    config_test.cc
    predictor_test.cc
    training_test.cc
    guided_plan_test.cc
  DEPS dvr_learning dvr_planning dvr_hdf5 nlohmann_json::nlohmann_json)
# (dvr_hdf5: dataset_test.cc writes a corrupt file with the HDF5 API itself.)

dvr_test(dvr_learning_cli_tests
  SOURCES cmd_model_test.cc
  DEPS dvr_learning nlohmann_json::nlohmann_json)
target_compile_definitions(dvr_learning_cli_tests PRIVATE DVR_BINARY="$<TARGET_FILE:dvr>")
add_dependencies(dvr_learning_cli_tests dvr)
dvr_link_domains(dvr_learning_tests)
