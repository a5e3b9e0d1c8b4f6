// Output files are never half-written: content goes to "<path>.tmp.<pid>" and is renamed over
// the target only when complete. An interrupted or failed write leaves the old file (or none).
#pragma once

#include <fstream>
#include <string>

namespace dvr::core {

class AtomicFile {
 public:
  // Opens the temporary file; throws core::InputError naming the path when it cannot be created
  // (missing folder, no permission).
  explicit AtomicFile(std::string path, std::ios::openmode mode = std::ios::out | std::ios::trunc);
  ~AtomicFile();  // removes the temporary if commit() was not called
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& temporary_path() const { return tmp_path_; }
  // Flushes, closes and renames onto the target; throws core::Error on any I/O failure.
  void commit();

 private:
  std::string path_;
  std::string tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Checks before a long computation that `path` can be written (creates and removes the
// temporary next to it); throws core::InputError naming the path otherwise.
void require_writable(const std::string& path);
// Convenience: writes `content` atomically.
void write_file_atomically(const std::string& path, const std::string& content, bool binary = false);
// Reads a whole file; throws InputError naming the file when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace dvr::core
