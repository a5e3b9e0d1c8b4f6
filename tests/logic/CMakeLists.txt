dvr_test(dvr_logic_tests
  SOURCES
    count_test.cc
  DEPS dvr_logic dvr_domains)
