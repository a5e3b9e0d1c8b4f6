#include "tests/testing/test_paths.h"

#include <cstdlib>
#include <filesystem>
#include <random>

namespace dvr::testing {

std::string source_dir() {
  if (const char* env = std::getenv("DVR_SOURCE_DIR")) return env;
  return DVR_TEST_SOURCE_DIR;
}

std::string scratch_dir() {
  std::random_device rd;
  auto base = std::filesystem::temp_directory_path();
  for (;;) {
    auto dir = base / ("dvr_test_" + std::to_string(rd()));
    if (std::filesystem::create_directory(dir)) return dir.string();
  }
}

}  // namespace dvr::testing
