# Module domains. Symbolic part (issue 5): the shipped PDDL files, embedded into the library at
# configure time so that `dvr` works from any directory, and problem generators per domain.
# Scene samplers (pick_place/sampler.cc, issue 10) need only dvr_core.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/pick_place/domain.pddl DVR_PICK_PLACE_PDDL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/pushing/domain.pddl DVR_PUSHING_PDDL)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/pick_place/domain.pddl ${CMAKE_CURRENT_SOURCE_DIR}/pushing/domain.pddl)
configure_file(embedded_pddl.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_pddl.cc @ONLY)

dvr_library(dvr_domains
  SOURCES
    ${CMAKE_CURRENT_BINARY_DIR}/embedded_pddl.cc
    symbolic_domains.cc
    pick_place/problem.cc
    pick_place/sampler.cc
    pushing/problem.cc
  PUBLIC_DEPS dvr_logic dvr_core)
