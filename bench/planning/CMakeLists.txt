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
