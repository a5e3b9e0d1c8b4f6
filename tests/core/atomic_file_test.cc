#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "tests/testing/test_paths.h"

namespace dvr::core {
namespace {

TEST(AtomicFile, NothingAppearsUntilCommit) {
  auto dir = testing::scratch_dir();
  std::string path = dir + "/out.txt";
  {
    AtomicFile file(path);
    file.stream() << "hello";
    EXPECT_FALSE(std::filesystem::exists(path));
    file.commit();
  }
  EXPECT_EQ(read_file(path), "hello");
}

TEST(AtomicFile, AbandonedWriteLeavesOldContentAndNoTemporary) {
  auto dir = testing::scratch_dir();
  std::string path = dir + "/out.txt";
  write_file_atomically(path, "old");
  {
    AtomicFile file(path);
    file.stream() << "new but unfinished";
  }
  EXPECT_EQ(read_file(path), "old");
  int entries = 0;
  for ([[maybe_unused]] auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, UnwritableTargetIsAnInputErrorNamingThePath) {
  try {
    AtomicFile file("/nonexistent/dir/x.txt");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/dir/x.txt: cannot create output file", 0), 0u) << e.what();
  }
}

TEST(RequireWritable, LeavesTheFolderAsItWasOrNamesTheUnwritablePath) {
  auto dir = testing::scratch_dir();
  require_writable(dir + "/new.txt");
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "neither the target nor a temporary is left";
  write_file_atomically(dir + "/old.txt", "kept");
  require_writable(dir + "/old.txt");
  EXPECT_EQ(read_file(dir + "/old.txt"), "kept");
  try {
    require_writable(dir + "/missing/x.txt");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing/x.txt: cannot create output file"), std::string::npos) << e.what();
  }
}

TEST(ReadFile, MissingFileIsInputError) { EXPECT_THROW(read_file("/nonexistent/x"), InputError); }

}  // namespace
}  // namespace dvr::core
