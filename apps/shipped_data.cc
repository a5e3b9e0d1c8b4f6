#include "apps/shipped_data.h"

#include <filesystem>

#ifndef DVR_SOURCE_ROOT
#define DVR_SOURCE_ROOT "."
#endif
#ifndef DVR_DATA_FROM_BIN
#define DVR_DATA_FROM_BIN ""  // <prefix>/bin to <prefix>/share/dvr, e.g. "../share/dvr"
#endif

namespace dvr::apps {

std::string shipped_path(const std::string& relative) {
  if (std::filesystem::exists(relative)) return relative;
  const std::string in_tree = std::string(DVR_SOURCE_ROOT) + "/" + relative;
  if (std::filesystem::exists(in_tree)) return in_tree;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && *DVR_DATA_FROM_BIN) {
    const std::string installed = (exe.parent_path() / DVR_DATA_FROM_BIN / relative).lexically_normal().string();
    if (std::filesystem::exists(installed)) return installed;
  }
  return relative;
}

}  // namespace dvr::apps
