// planning::load_planner_config: planner configurations (domains/*/planner.yaml).
#include "fuzz/fuzz_input.h"
#include "planning/planner.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dvr::fuzz::write_input(data, size, "planner.yaml");
  dvr::fuzz::run_parser([&] { dvr::planning::load_planner_config(path); });
  return 0;
}
