# Module domains: one folder per domain (its PDDL, skills, scenes, sampler, planner config and
# registration). Every sub-folder with a CMakeLists.txt is a domain: it adds its sources to
# dvr_domains and registers itself from its own files (static registrations), so adding a domain
# edits no list here. Executables link dvr_domains through dvr_link_domains() (whole archive), so
# that the linker keeps registrations nobody references by name.
dvr_library(dvr_domains
  SOURCES symbolic_domains.cc
  PUBLIC_DEPS dvr_planning dvr_logic dvr_motion dvr_core)

file(GLOB DVR_DOMAIN_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${DVR_DOMAIN_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
