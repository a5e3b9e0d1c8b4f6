#include "core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace dvr::core {

AtomicFile::AtomicFile(std::string path, std::ios::openmode mode)
    : path_(std::move(path)), tmp_path_(path_ + ".tmp." + std::to_string(::getpid())) {
  out_.open(tmp_path_, mode | std::ios::out);
  // The output path is the user's choice (a missing folder, no permission): an input error.
  if (!out_) throw InputError({path_, 0, 0, ""}, std::string("cannot create output file (") + std::strerror(errno) + ")");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw Error(path_ + ": write failed");
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw Error(path_ + ": cannot rename temporary file into place (" + reason + ")");
  }
  committed_ = true;
}

void require_writable(const std::string& path) {
  AtomicFile probe(path);  // not committed: the destructor removes the temporary
}

void write_file_atomically(const std::string& path, const std::string& content, bool binary) {
  AtomicFile file(path, binary ? std::ios::out | std::ios::trunc | std::ios::binary
                               : std::ios::out | std::ios::trunc);
  file.stream() << content;
  file.commit();
}

std::string read_file(const std::string& path) {
  // A directory opens as a stream on Linux and fails only when read (libstdc++ then throws
  // std::ios_base::failure from the stream buffer): refuse it by name first.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError({path, 0, 0, ""}, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0, ""}, "cannot open file");
  std::ostringstream buf;
  try {
    buf << in.rdbuf();
  } catch (const std::ios_base::failure& e) {
    throw InputError({path, 0, 0, ""}, std::string("read error (") + e.what() + ")");
  }
  if (in.bad()) throw InputError({path, 0, 0, ""}, "read error");
  return buf.str();
}

}  // namespace dvr::core
