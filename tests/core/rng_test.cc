#include "core/rng.h"

#include <gtest/gtest.h>

namespace dvr::core {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    double x = a.uniform(), y = b.uniform(), z = c.uniform();
    EXPECT_EQ(x, y);
    differs |= (x != z);
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, ForkDependsOnStreamNotOnDrawCount) {
  Rng a(7), b(7);
  for (int i = 0; i < 10; ++i) b.uniform();
  Rng fa = a.fork(3), fb = b.fork(3), other = a.fork(4);
  EXPECT_EQ(fa.uniform(), fb.uniform());
  EXPECT_NE(a.fork(3).uniform(), other.uniform());
}

TEST(Rng, IntegerStaysInClosedRange) {
  Rng r(1);
  bool saw_lo = false, saw_hi = false;
  for (int i = 0; i < 1000; ++i) {
    long v = r.integer(2, 4);
    ASSERT_GE(v, 2);
    ASSERT_LE(v, 4);
    saw_lo |= v == 2;
    saw_hi |= v == 4;
  }
  EXPECT_TRUE(saw_lo && saw_hi);
}

}  // namespace
}  // namespace dvr::core
