// Paths for tests: the source tree (for shipped assets) and a per-test scratch folder.
#pragma once

#include <string>

namespace dvr::testing {

// The repository root (DVR_SOURCE_DIR from ctest, else the compile-time source dir).
std::string source_dir();
// A fresh empty directory under the system temp dir, unique per call. It is removed when the
// process that made it exits, unless DVR_KEEP_SCRATCH=1.
std::string scratch_dir();

}  // namespace dvr::testing
