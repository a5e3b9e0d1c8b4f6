# Tests of module domains (sampler; the symbolic pick_place / pushing problems are tested with
# logic in tests/logic). The world-loading and inverse-kinematics checks need dvr_kinematics.
dvr_test(dvr_domains_tests
  SOURCES pick_place/sampler_test.cc pick_place/images_test.cc
  DEPS dvr_kinematics dvr_planning)
dvr_link_domains(dvr_domains_tests)

# The pick_place grasp model and handover variants on real geometry (solves bounds and paths).
dvr_test(pick_place_skills_test
  SOURCES pick_place/skills_test.cc
  DEPS dvr_planning)
dvr_link_domains(pick_place_skills_test)

# The pushing domain on real geometry: shipped scenes (bfs, Ipopt), physics checks of a solved
# push from its solution, the sampler and scene-file errors.
dvr_test(pushing_test
  SOURCES pushing/pushing_test.cc
  DEPS dvr_planning)
dvr_link_domains(pushing_test)
