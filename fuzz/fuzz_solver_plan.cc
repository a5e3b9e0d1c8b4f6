// solvers::parse_plan: a solver plan (one attempt or a list) as YAML text.
#include "core/config.h"
#include "fuzz/fuzz_input.h"
#include "solvers/attempts.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dvr::fuzz::run_parser([&] {
    dvr::solvers::parse_plan(dvr::core::ConfigNode::load_string(dvr::fuzz::as_text(data, size), "plan.yaml"));
  });
  return 0;
}
