// planning::load_planning_scene: planning scene files (domains/*/scenes), every registered domain.
#include "fuzz/fuzz_input.h"
#include "planning/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dvr::fuzz::write_input(data, size, "scene.yaml");
  dvr::fuzz::run_parser([&] { dvr::planning::load_planning_scene(path); });
  return 0;
}
