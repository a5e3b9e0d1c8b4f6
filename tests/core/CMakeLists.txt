dvr_test(dvr_core_tests
  SOURCES allocator_test.cc config_test.cc error_test.cc registry_test.cc rng_test.cc progress_test.cc atomic_file_test.cc stopwatch_test.cc job_claims_test.cc json_number_test.cc
  DEPS dvr_core)
