dvr_test(motion_test
  SOURCES
    path_problem_test.cc
    bounds_test.cc
    bound_options_test.cc
    features_test.cc
    contact_test.cc
    quasi_static_test.cc
    trajectory_test.cc
  DEPS dvr_motion nlohmann_json::nlohmann_json)
# The bound and trajectory tests solve the pick-and-place motion scenes (domains/pick_place).
dvr_link_domains(motion_test)
