# Domain pushing: one Panda arm, a hook, objects pushed to a goal pose (symbolic side so far).
dvr_embed_files(${CMAKE_CURRENT_BINARY_DIR}/pushing_files.cc NAMESPACE dvr::domains::pushing
                FUNCTION embedded_file FILES ${CMAKE_CURRENT_SOURCE_DIR}/domain.pddl)
target_sources(dvr_domains PRIVATE
  ${CMAKE_CURRENT_BINARY_DIR}/pushing_files.cc
  problem.cc
  register.cc)
