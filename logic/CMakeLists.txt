# Module logic: PDDL reader and grounding, interned symbolic states, the LGP tree, counting,
# the SkeletonEvaluator / Predictor interfaces and the search strategies. Knows no geometry.
dvr_library(dvr_logic
  SOURCES
    sexpr.cc
    pddl.cc
    task.cc
    state_space.cc
    count.cc
    tree.cc
    search.cc
    search_run.cc
    bfs_search.cc
    multibound_search.cc
    guided_search.cc
  PUBLIC_DEPS dvr_core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
