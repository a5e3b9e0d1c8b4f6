# Planning benchmarks: path verdicts of the planner's settings against a full-budget reference.
add_executable(verdict_bench verdict_bench.cc)
target_link_libraries(verdict_bench PRIVATE dvr_planning dvr_motion CLI11::CLI11)
dvr_link_domains(verdict_bench)
dvr_target_settings(verdict_bench)

# Pushing path NLPs per backend on given sequences of a scene.
add_executable(push_bench push_bench.cc)
target_link_libraries(push_bench PRIVATE dvr_planning dvr_motion CLI11::CLI11)
dvr_link_domains(push_bench)
dvr_target_settings(push_bench)

# The grounded pushing sequences of at most 4 actions, counted by hand in domains/pushing: 8 + 64
# for a box, 6 + 36 for a triangle, 10 + 100 for a pentagon.
foreach(case "box_one_push;72" "prism_one_push;42" "pentagon_one_push;110")
  list(GET case 0 scene)
  list(GET case 1 count)
  add_test(NAME PushBench.AllSequences.${scene}
           COMMAND push_bench ${PROJECT_SOURCE_DIR}/domains/pushing/scenes/${scene}.yaml --all-sequences 4 --list-sequences)
  set_tests_properties(PushBench.AllSequences.${scene} PROPERTIES PASS_REGULAR_EXPRESSION "^${count} sequences of at most 4 actions\n"
                                                                FAIL_REGULAR_EXPRESSION "push_bench:")
endforeach()
