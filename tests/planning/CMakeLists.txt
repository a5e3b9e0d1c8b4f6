# planning/: scene files, the cached skeleton evaluator and plan_scene on the shipped
# pick-and-place scenes (real geometry, Ipopt).
dvr_test(planning_test
  SOURCES
    scene_test.cc
    evaluator_test.cc
    plan_test.cc
    eval_test.cc
  DEPS dvr_planning nlohmann_json::nlohmann_json)
dvr_link_domains(planning_test)
