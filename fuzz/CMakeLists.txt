# libFuzzer harnesses, one per parser (docs/fuzzing.md). Configured only with -DDVR_FUZZ=ON and
# clang; scripts/fuzz.sh builds them in build-fuzz/ and runs them on the seed corpora. The dvr
# libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined (dvr_target_settings);
# the harnesses link libFuzzer's main.

# Per-process input files and the exception policy shared by the harnesses.
add_library(dvr_fuzz_input STATIC fuzz_input.cc)
target_include_directories(dvr_fuzz_input PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dvr_fuzz_input PUBLIC dvr_core)
target_compile_definitions(dvr_fuzz_input PRIVATE DVR_FUZZ_ASSETS_DIR="${PROJECT_SOURCE_DIR}/domains/assets")
dvr_target_settings(dvr_fuzz_input)

set(DVR_FUZZERS "")
# dvr_fuzzer(NAME DEPS...): the executable fuzz/fuzz_NAME from fuzz_NAME.cc.
function(dvr_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE dvr_fuzz_input ${ARGN})
  dvr_target_settings(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  set(DVR_FUZZERS ${DVR_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

dvr_fuzzer(sexpr dvr_logic)
dvr_fuzzer(pddl_domain dvr_logic)
dvr_fuzzer(pddl_problem dvr_logic dvr_domains)
dvr_fuzzer(world dvr_kinematics)
dvr_fuzzer(joint_values dvr_kinematics)
dvr_fuzzer(urdf dvr_kinematics)
dvr_fuzzer(motion_scene dvr_domains)
dvr_fuzzer(planning_scene dvr_planning dvr::domains)
dvr_fuzzer(planner_config dvr_planning)
dvr_fuzzer(bound_options dvr_motion)
dvr_fuzzer(solver_plan dvr_solvers)
dvr_fuzzer(learning_config dvr_learning_types)
dvr_fuzzer(problem_file dvr_solvers)
dvr_fuzzer(expression dvr_solvers)
dvr_fuzzer(dataset dvr_learning dvr_hdf5)
dvr_fuzzer(model_file dvr_learning)

# Seeds that are not shipped files (PDDL problems, datasets, model files), from dvr's writers.
add_executable(dvr_fuzz_make_seeds make_seeds.cc)
target_link_libraries(dvr_fuzz_make_seeds PRIVATE dvr_domains dvr_learning)
dvr_target_settings(dvr_fuzz_make_seeds)
set_target_properties(dvr_fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)

# The harness names, one a line, for scripts/fuzz.sh.
string(REPLACE ";" "\n" DVR_FUZZER_LINES "${DVR_FUZZERS}")
file(WRITE ${PROJECT_BINARY_DIR}/fuzz/harnesses.txt "${DVR_FUZZER_LINES}\n")
