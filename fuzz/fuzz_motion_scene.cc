// domains::pick_place::load_motion_scene: motion scene files (domains/pick_place/motion_scenes).
#include "domains/pick_place/motion_scene.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dvr::fuzz::write_input(data, size, "motion_scene.yaml");
  dvr::fuzz::run_parser([&] { dvr::domains::pick_place::load_motion_scene(path); });
  return 0;
}
