// logic::parse_problem against each shipped domain (pick_place, pushing).
#include "domains/pick_place/problem.h"
#include "domains/pushing/problem.h"
#include "fuzz/fuzz_input.h"
#include "logic/pddl.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = dvr::fuzz::as_text(data, size);
  dvr::fuzz::run_parser([&] { dvr::logic::parse_problem(text, "problem.pddl", dvr::domains::pick_place::domain()); });
  dvr::fuzz::run_parser([&] { dvr::logic::parse_problem(text, "problem.pddl", dvr::domains::pushing::domain()); });
  return 0;
}
