// motion::load_bound_options: bound options (motion/configs/*.yaml), on top of the shipped defaults.
#include "fuzz/fuzz_input.h"
#include "motion/bounds.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dvr::fuzz::write_input(data, size, "bounds.yaml");
  dvr::fuzz::run_parser([&] { dvr::motion::load_bound_options(path); });
  return 0;
}
