#include "tests/testing/test_paths.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <random>
#include <vector>

namespace dvr::testing {

namespace {

// Scratch folders made by this process, removed when it exits. A forked child (a death test)
// inherits the list but not the ownership: only the creating process removes them.
// DVR_KEEP_SCRATCH=1 keeps them for inspecting a failure.
class ScratchRegistry {
 public:
  void add(const std::filesystem::path& dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(dir);
  }
  ~ScratchRegistry() {
    if (getpid() != owner_) return;
    if (const char* keep = std::getenv("DVR_KEEP_SCRATCH"); keep && std::string(keep) == "1") return;
    for (const auto& dir : dirs_) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);  // best effort: a test may have changed permissions
    }
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
  pid_t owner_ = getpid();
};

ScratchRegistry& registry() {
  static ScratchRegistry r;
  return r;
}

}  // namespace

std::string source_dir() {
  if (const char* env = std::getenv("DVR_SOURCE_DIR")) return env;
  return DVR_TEST_SOURCE_DIR;
}

std::string scratch_dir() {
  std::random_device rd;
  auto base = std::filesystem::temp_directory_path();
  auto& reg = registry();
  for (;;) {
    auto dir = base / ("dvr_test_" + std::to_string(rd()));
    if (std::filesystem::create_directory(dir)) {
      reg.add(dir);
      return dir.string();
    }
  }
}

}  // namespace dvr::testing
