# Benchmarks of module geometry (run by hand, never by ctest).
dvr_bench(dvr_geometry_bench SOURCES geometry_bench.cc DEPS dvr_geometry)

# Kinematics: dvr's KinematicTree side by side with Orocos KDL (FK and TCP Jacobian of the
# Panda on the same configurations). Without KDL only dvr's figures are printed.
dvr_bench(dvr_kinematics_bench SOURCES kinematics_bench.cc DEPS dvr_kinematics)
if(DVR_WITH_KDL)
  target_link_libraries(dvr_kinematics_bench PRIVATE ${orocos_kdl_LIBRARIES})
  target_include_directories(dvr_kinematics_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_compile_definitions(dvr_kinematics_bench PRIVATE DVR_HAVE_KDL)
endif()
