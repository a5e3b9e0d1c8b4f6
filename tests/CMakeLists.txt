# Shared test utilities (finite-difference checkers, source paths).
add_library(dvr_testing STATIC testing/test_paths.cc testing/jacobian_check.cc)
target_include_directories(dvr_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dvr_testing PUBLIC dvr_core dvr_solvers Eigen3::Eigen GTest::gtest)
dvr_target_settings(dvr_testing)
target_compile_definitions(dvr_testing PRIVATE DVR_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(module core geometry solvers motion logic domains apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
