// geometry::load_urdf_file: URDF robot descriptions (urdfdom + the TinyXML validation pass).
#include "fuzz/fuzz_input.h"
#include "geometry/urdf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dvr::fuzz::write_input(data, size, "robot.urdf");
  dvr::fuzz::run_parser([&] {
    dvr::geometry::UrdfRobot robot;
    dvr::geometry::load_urdf_file(path, &robot);
  });
  return 0;
}
