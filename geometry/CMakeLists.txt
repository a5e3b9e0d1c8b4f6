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
# Robot descriptions shipped with dvr (domains/assets/*.urdf) are built in: a world file names
# them as `urdf: "dvr:panda.urdf"` (geometry/world.h).
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
file(GLOB DVR_BUILTIN_URDFS ${PROJECT_SOURCE_DIR}/domains/assets/*.urdf)
dvr_embed_files(${CMAKE_CURRENT_BINARY_DIR}/builtin_urdfs.cc NAMESPACE dvr::geometry FUNCTION builtin_urdf
                FILES ${DVR_BUILTIN_URDFS})
dvr_library(dvr_kinematics
  SOURCES
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_urdfs.cc
    kinematics.cc
    urdf.cc
    world.cc
  PUBLIC_DEPS dvr_geometry
  PRIVATE_DEPS PkgConfig::URDFDOM PkgConfig::TINYXML)
