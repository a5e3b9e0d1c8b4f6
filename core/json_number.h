// Integers read from JSON that dvr wrote (model files, checkpoints, eval run records), checked.
// nlohmann's get<T>() turns a floating-point or out-of-range number into T with a cast whose
// result is undefined; a corrupt file must give an error instead. json_integer<T>(v) throws the
// library's own type_error (id 302), so callers' handlers of nlohmann::json::exception report it
// with their file and key.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

namespace dvr::core {

template <typename T, typename Json>
T json_integer(const Json& v) {
  static_assert(std::is_integral_v<T> && sizeof(T) <= 8, "json_integer reads integers of at most 64 bits");
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<T>::max());
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.template get<std::uint64_t>();  // exact: the value is stored unsigned
    if (u <= kMax) return static_cast<T>(u);
  } else if (v.is_number_integer()) {
    const std::int64_t i = v.template get<std::int64_t>();  // exact: the value is stored signed
    if (i >= 0 ? static_cast<std::uint64_t>(i) <= kMax
               : std::is_signed_v<T> && i >= static_cast<std::int64_t>(std::numeric_limits<T>::min())) {
      return static_cast<T>(i);
    }
  }
  throw Json::type_error::create(302,
                                 "expected an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                                     std::to_string(std::numeric_limits<T>::max()) + "], got " + v.dump(),
                                 &v);
}

}  // namespace dvr::core
