#include "core/job_claims.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace dvr::core {

bool JobClaims::claim(const std::string& job) const {
  const std::string path = (std::filesystem::path(folder_) / job).string();
  const int fd = ::open(path.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::close(fd);
    return true;
  }
  if (errno == EEXIST) return false;
  throw Error("cannot create the claim file " + path + ": " + std::strerror(errno));
}

void JobClaims::reset(const std::string& folder) {
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
  if (!ec) std::filesystem::create_directories(folder, ec);
  if (ec) throw Error("cannot empty the claims folder " + folder + ": " + ec.message());
}

void JobClaims::remove(const std::string& folder) {
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
}

}  // namespace dvr::core
