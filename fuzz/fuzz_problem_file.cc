// solvers::parse_problem_file: NLP problem files (JSON, data/nlp/*.json).
#include "fuzz/fuzz_input.h"
#include "solvers/problem_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dvr::fuzz::run_parser([&] { dvr::solvers::parse_problem_file(dvr::fuzz::as_text(data, size), "problems.json"); });
  return 0;
}
