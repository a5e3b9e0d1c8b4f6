#include "core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include "core/error.h"

namespace dvr::core {

spdlog::logger& logger() {
  static std::shared_ptr<spdlog::logger> instance = [] {
    auto existing = spdlog::get("dvr");
    if (existing) return existing;
    auto made = spdlog::stderr_color_mt("dvr");
    made->set_pattern("[%l] %v");
    made->set_level(spdlog::level::warn);
    return made;
  }();
  return *instance;
}

void set_log_level(const std::string& level) {
  auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw InputError({"", 0, 0, "log-level"},
                     expected_got("one of trace, debug, info, warn, error, off", "\"" + level + "\""));
  }
  logger().set_level(parsed);
}

}  // namespace dvr::core
