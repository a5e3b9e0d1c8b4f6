// core::json_integer: integers read back from dvr's own JSON, with floating-point and
// out-of-range values rejected by a library exception instead of an undefined cast.
#include "core/json_number.h"

#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

namespace dvr::core {
namespace {

using nlohmann::json;

TEST(JsonInteger, ReadsIntegersInRangeExactly) {
  EXPECT_EQ(json_integer<int>(json::parse("42")), 42);
  EXPECT_EQ(json_integer<int>(json::parse("-7")), -7);
  EXPECT_EQ(json_integer<std::uint64_t>(json::parse("18446744073709551615")), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(json_integer<std::int64_t>(json::parse("-9223372036854775808")), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(json_integer<int>(json::parse("2147483647")), std::numeric_limits<int>::max());
  EXPECT_EQ(json_integer<int>(json::parse("-2147483648")), std::numeric_limits<int>::min());
}

TEST(JsonInteger, RejectsFloatsOutOfRangeValuesAndOtherTypes) {
  // The fuzz finding: a payload size of 4.4e20 (a float beyond 64 bits).
  for (const char* text : {"4.44444e+20", "1.5", "3.0", "true", "\"12\"", "null", "[1]"}) {
    EXPECT_THROW(json_integer<std::uint64_t>(json::parse(text)), json::type_error) << text;
  }
  EXPECT_THROW(json_integer<std::uint64_t>(json::parse("-1")), json::type_error);
  EXPECT_THROW(json_integer<std::size_t>(json::parse("-1")), json::type_error);
  EXPECT_THROW(json_integer<int>(json::parse("2147483648")), json::type_error);
  EXPECT_THROW(json_integer<int>(json::parse("-2147483649")), json::type_error);
  EXPECT_THROW(json_integer<std::int64_t>(json::parse("9223372036854775808")), json::type_error);
  try {
    json_integer<int>(json::parse("1e3"));
    ADD_FAILURE() << "1e3 accepted";
  } catch (const json::type_error& e) {
    EXPECT_NE(std::string(e.what()).find("expected an integer in [-2147483648, 2147483647], got 1000.0"), std::string::npos)
        << e.what();
  }
}

TEST(JsonInteger, WorksOnOrderedJson) {
  EXPECT_EQ(json_integer<long>(nlohmann::ordered_json::parse("{\"n\": 5}").at("n")), 5);
  EXPECT_THROW(json_integer<long>(nlohmann::ordered_json::parse("{\"n\": 5.5}").at("n")), nlohmann::ordered_json::type_error);
}

}  // namespace
}  // namespace dvr::core
