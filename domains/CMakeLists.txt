# Module domains: one folder per domain (its PDDL, skills, scenes, sampler, planner config and
# registration). Every sub-folder with a CMakeLists.txt is a domain: it adds its sources to
# dvr_domains and registers itself from its own files (static registrations), so adding a domain
# edits no list here. Executables link dvr_domains through dvr_link_domains() (whole archive), so
# that the linker keeps registrations nobody references by name.
dvr_library(dvr_domains EXPORT_NAME domains_archive
  SOURCES symbolic_domains.cc
  PUBLIC_DEPS dvr_planning dvr_logic dvr_motion dvr_core)
# dvr::domains: the archive linked whole (CMake >= 3.24), for executables here and for consumers
# of the installed package alike; dvr::domains_archive is the plain archive (links only what is
# referenced, so the registrations are lost unless something names them).
add_library(dvr_domains_whole INTERFACE)
# (install(EXPORT) does not rename targets inside $<LINK_LIBRARY:...>: name the exported one.)
target_link_libraries(dvr_domains_whole INTERFACE
                      "$<BUILD_INTERFACE:$<LINK_LIBRARY:WHOLE_ARCHIVE,dvr_domains>>"
                      "$<INSTALL_INTERFACE:$<LINK_LIBRARY:WHOLE_ARCHIVE,dvr::domains_archive>>")
set_target_properties(dvr_domains_whole PROPERTIES EXPORT_NAME domains)
add_library(dvr::domains ALIAS dvr_domains_whole)
install(TARGETS dvr_domains_whole EXPORT dvrTargets)

file(GLOB DVR_DOMAIN_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${DVR_DOMAIN_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
