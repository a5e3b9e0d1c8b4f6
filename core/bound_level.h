// The three LGP bound levels of an action sequence, from cheapest to exact, shared by logic/
// (which decides which level to ask for) and motion/ (which builds and solves the NLP of a
// level). Dependency-free so that neither layer has to know the other.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace dvr::core {

enum class BoundLevel : std::uint8_t { kPose = 0, kSequence = 1, kPath = 2 };
constexpr int kNumBoundLevels = 3;

// "pose", "sequence", "path".
inline const char* bound_level_name(BoundLevel level) {
  switch (level) {
    case BoundLevel::kPose: return "pose";
    case BoundLevel::kSequence: return "sequence";
    case BoundLevel::kPath: return "path";
  }
  return "?";
}

// The level named `name`, or nothing.
inline std::optional<BoundLevel> parse_bound_level(const std::string& name) {
  for (int i = 0; i < kNumBoundLevels; ++i) {
    const auto level = static_cast<BoundLevel>(i);
    if (name == bound_level_name(level)) return level;
  }
  return std::nullopt;
}

}  // namespace dvr::core
