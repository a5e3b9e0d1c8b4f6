# Domain pick_place: two Panda arms, boxes and cylinders, a goal region (see domains/pick_place/).
dvr_embed_files(${CMAKE_CURRENT_BINARY_DIR}/pick_place_files.cc NAMESPACE dvr::domains::pick_place
                FUNCTION embedded_file FILES ${CMAKE_CURRENT_SOURCE_DIR}/domain.pddl
                ${CMAKE_CURRENT_SOURCE_DIR}/planner.yaml)
target_sources(dvr_domains PRIVATE
  ${CMAKE_CURRENT_BINARY_DIR}/pick_place_files.cc
  problem.cc
  sampler.cc
  skills.cc
  motion_scene.cc
  sampler.cc
  images.cc
  domain.cc)
