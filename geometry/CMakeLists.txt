# Module geometry.
# dvr_geometry: shapes (CGAL hulls), signed distances (FCL, libccd), collision world, rasterizer
# (libpng). CGAL and FCL stay out of public headers so that dependents compile fast.
dvr_library(dvr_geometry
  SOURCES
    shape.cc
    shape_hull.cc
    distance.cc
    distance_exact.cc
    collision_world.cc
    raster.cc
    png.cc
  PUBLIC_DEPS dvr_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::FCL PkgConfig::CCD CGAL::CGAL PNG::PNG)

# dvr_kinematics: kinematic trees, forward kinematics and Jacobians, URDF loading (urdfdom; TinyXML
# for the validation pass that gives errors with line numbers), world files.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
dvr_library(dvr_kinematics
  SOURCES
    kinematics.cc
    urdf.cc
    world.cc
  PUBLIC_DEPS dvr_geometry
  PRIVATE_DEPS PkgConfig::URDFDOM PkgConfig::TINYXML)
