dvr_test(motion_test
  SOURCES
    path_problem_test.cc
    bounds_test.cc
    features_test.cc
    debug_tmp_test.cc
  DEPS dvr_motion)
