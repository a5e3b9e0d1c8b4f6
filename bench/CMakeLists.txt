# Benchmarks: one executable per module, built in Release settings, never run by ctest.
foreach(module geometry solvers motion logic learning planning)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
