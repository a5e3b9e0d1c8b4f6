#include "core/error.h"

#include <gtest/gtest.h>

namespace dvr::core {
namespace {

TEST(Demand, ThrowsInternalErrorWithFileLineAndMessage) {
  try {
    int n = -1;
    DVR_DEMAND(n > 0, "n = " << n);
    FAIL() << "no throw";
  } catch (const InternalError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("error_test.cc:"), std::string::npos) << what;
    EXPECT_NE(what.find("check failed: n > 0 (n = -1)"), std::string::npos) << what;
  }
}

TEST(Demand, PassingCheckDoesNothing) { EXPECT_NO_THROW(DVR_DEMAND(1 + 1 == 2, "arithmetic")); }

TEST(InputError, FormatsOneLineWithLocation) {
  InputError e({"scene.yaml", 4, 7, "objects[0].size"}, "expected 3 values,\ngot 2");
  EXPECT_STREQ(e.what(), "scene.yaml:4:7: objects[0].size: expected 3 values, got 2");
  EXPECT_EQ(e.location().line, 4);
}

TEST(NotAvailableError, SaysNotAvailableInThisBuild) {
  NotAvailableError e("ipopt");
  EXPECT_STREQ(e.what(), "ipopt: not available in this build");
}

}  // namespace
}  // namespace dvr::core

namespace dvr::core {
namespace {

TEST(CurrentExceptionMessage, ReportsWhatOrUnknown) {
  try {
    throw InputError({"a.yaml", 2, 0, "k"}, "bad");
  } catch (...) {
    EXPECT_EQ(current_exception_message(), "a.yaml:2: k: bad");
  }
  try {
    throw 42;
  } catch (...) {
    EXPECT_EQ(current_exception_message(), "unknown exception");
  }
}

}  // namespace
}  // namespace dvr::core
