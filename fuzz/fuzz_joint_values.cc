// geometry::parse_joint_values: "v1,v2,..." joint vectors of the command line (--q).
#include "fuzz/fuzz_input.h"
#include "geometry/world.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dvr::fuzz::run_parser([&] { dvr::geometry::parse_joint_values(dvr::fuzz::as_text(data, size)); });
  return 0;
}
