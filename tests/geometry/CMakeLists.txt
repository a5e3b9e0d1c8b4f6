# Tests of module geometry.
dvr_test(dvr_geometry_tests
  SOURCES shape_test.cc distance_test.cc raster_test.cc collision_world_test.cc
  DEPS dvr_geometry)

# Kinematic trees, URDF loading and world files (dvr_kinematics).
dvr_test(dvr_kinematics_tests
  SOURCES kinematics_test.cc urdf_test.cc world_test.cc
  DEPS dvr_kinematics)
