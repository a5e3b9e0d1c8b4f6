// logic::parse_domain: PDDL domain files (domains/*/domain.pddl).
#include "fuzz/fuzz_input.h"
#include "logic/pddl.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dvr::fuzz::run_parser([&] { dvr::logic::parse_domain(dvr::fuzz::as_text(data, size), "domain.pddl"); });
  return 0;
}
