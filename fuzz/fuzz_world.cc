// geometry::load_world: YAML world files (domains/assets/*_world.yaml), URDFs included.
#include "fuzz/fuzz_input.h"
#include "geometry/world.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dvr::fuzz::write_input(data, size, "world.yaml");
  dvr::fuzz::run_parser([&] { dvr::geometry::load_world(path); });
  return 0;
}
