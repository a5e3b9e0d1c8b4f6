# Module planning: the glue above logic/ and motion/ (neither knows the other): the geometric
# domain interface and registry, planning scene files, the skeleton evaluator over the motion
# bounds (with its cache) and plan_scene().
dvr_library(dvr_planning
  SOURCES
    scene.cc
    evaluator.cc
    planner.cc
    eval.cc
    datagen.cc
  PUBLIC_DEPS dvr_learning dvr_logic dvr_motion dvr_core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
