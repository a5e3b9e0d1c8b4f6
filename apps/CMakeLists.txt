# The `dvr` executable: main.cc dispatches to the verbs, one apps/cmd_*.cc file each (found by
# name, each registers itself with DVR_REGISTER_COMMAND).
file(GLOB DVR_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
# `dvr eval` writes its plotting script (matplotlib) next to the report and runs it.
dvr_embed_files(${CMAKE_CURRENT_BINARY_DIR}/app_files.cc NAMESPACE dvr::apps FUNCTION embedded_app_file
                FILES ${CMAKE_CURRENT_SOURCE_DIR}/plot_eval.py)
add_executable(dvr main.cc worker_pool.cc mpi_world.cc model_predictor.cc shipped_data.cc ${CMAKE_CURRENT_BINARY_DIR}/app_files.cc
               ${DVR_COMMAND_SOURCES})
if(DVR_WITH_MPI)
  target_link_libraries(dvr PRIVATE MPI::MPI_CXX)
  set_source_files_properties(mpi_world.cc PROPERTIES COMPILE_DEFINITIONS "DVR_HAVE_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
endif()
target_link_libraries(dvr PRIVATE dvr_viewer dvr_planning dvr_learning dvr_motion dvr_kinematics dvr_solvers dvr_geometry dvr_core
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
dvr_link_domains(dvr)
dvr_target_settings(dvr)
set_target_properties(dvr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `dvr solvers compare` finds the shipped problem files, and the learned strategies the shipped
# models, from any working directory of a checkout, and an installed dvr finds them in
# <prefix>/share/dvr (relative to the binary, so that the
# prefix given to `cmake --install --prefix` at install time is what counts).
file(RELATIVE_PATH DVR_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/dvr)
set_source_files_properties(shipped_data.cc PROPERTIES COMPILE_DEFINITIONS
                            "DVR_SOURCE_ROOT=\"${PROJECT_SOURCE_DIR}\";DVR_DATA_FROM_BIN=\"${DVR_DATA_FROM_BIN}\"")
set_target_properties(dvr PROPERTIES EXPORT_NAME dvr)
install(TARGETS dvr EXPORT dvrTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
