# `cmake --install BUILD [--prefix P]`: dvr as a CMake package (docs/extending.md, "Using dvr from
# another project"). The libraries were put into the export set dvrTargets by dvr_library(); this
# file adds the public headers, the data the dvr binary reads at run time, and the package files
# P/lib/cmake/dvr/{dvrConfig,dvrConfigVersion,dvrTargets}.cmake.
include(CMakePackageConfigHelpers)

# Headers keep their layer folders under include/dvr, so "solvers/solver.h" resolves against the
# include directory every dvr:: target carries (P/include/dvr). Only the library layers; apps/,
# tests/ and bench/ are not part of the package.
foreach(layer core geometry solvers motion logic learning planning domains viewer)
  file(GLOB_RECURSE headers RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/${layer}/*.h)
  foreach(header ${headers})
    get_filename_component(dir ${header} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${header} DESTINATION ${DVR_INSTALL_INCLUDEDIR}/${dir})
  endforeach()
endforeach()

# Data of the dvr binary: the shipped solver test problems are the default of `dvr solvers compare`
# (looked up in P/share/dvr, apps/cmd_solvers.cc). Everything else it needs is embedded; the
# scenes, worlds and configurations are installed as ready-made inputs
# (`dvr plan P/share/dvr/domains/pick_place/scenes/handover.yaml`); the trained models in models/
# are the learned strategies' default (apps/shipped_data.h).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/nlp DESTINATION ${DVR_INSTALL_DATADIR}/data FILES_MATCHING PATTERN "*.json")
foreach(dir domains/assets domains/pick_place/scenes domains/pick_place/motion_scenes domains/pushing/scenes
            motion/configs learning/configs models)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${dir})
    get_filename_component(parent ${dir} DIRECTORY)
    # (Training checkpoints, MODEL.ckpt, are committed between sessions while a model trains;
    # they are not data of the installed binary.)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir} DESTINATION ${DVR_INSTALL_DATADIR}/${parent} PATTERN "*.ckpt" EXCLUDE)
  endif()
endforeach()

set(DVR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dvr)
install(EXPORT dvrTargets NAMESPACE dvr:: DESTINATION ${DVR_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dvrConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dvrConfig.cmake
                              INSTALL_DESTINATION ${DVR_INSTALL_CMAKEDIR}
                              PATH_VARS DVR_INSTALL_DATADIR DVR_INSTALL_PLUGINDIR)
# 0.x: a minor version may break the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dvrConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dvrConfig.cmake ${PROJECT_BINARY_DIR}/dvrConfigVersion.cmake
        DESTINATION ${DVR_INSTALL_CMAKEDIR})
