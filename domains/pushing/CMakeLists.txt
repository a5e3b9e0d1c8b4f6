# Domain pushing: one Panda arm, a hook, objects pushed quasi-statically to a goal pose.
dvr_embed_files(${CMAKE_CURRENT_BINARY_DIR}/pushing_files.cc NAMESPACE dvr::domains::pushing
                FUNCTION embedded_file FILES ${CMAKE_CURRENT_SOURCE_DIR}/domain.pddl
                ${CMAKE_CURRENT_SOURCE_DIR}/planner.yaml)
target_sources(dvr_domains PRIVATE
  ${CMAKE_CURRENT_BINARY_DIR}/pushing_files.cc
  problem.cc
  skills.cc
  images.cc
  sampler.cc
  domain.cc
  register.cc)
