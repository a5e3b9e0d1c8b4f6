// Logging through spdlog: one named logger "dvr" writing to stderr.
#pragma once

#include <string>

#include <spdlog/spdlog.h>

namespace dvr::core {

// The project logger (created on first use, writes to stderr).
spdlog::logger& logger();
// Level by name: trace, debug, info, warn, error, off. Unknown names throw InputError.
void set_log_level(const std::string& level);

}  // namespace dvr::core
