dvr_test(dvr_logic_tests
  SOURCES
    count_test.cc
    search_test.cc
    pddl_test.cc
    tree_test.cc
  DEPS dvr_logic dvr_domains nlohmann_json::nlohmann_json)
