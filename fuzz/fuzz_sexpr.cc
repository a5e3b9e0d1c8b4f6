// logic::parse_sexpr: the s-expression reader under the PDDL parser.
#include "fuzz/fuzz_input.h"
#include "logic/sexpr.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dvr::fuzz::run_parser([&] { dvr::logic::parse_sexpr(dvr::fuzz::as_text(data, size), "fuzz.pddl"); });
  return 0;
}
