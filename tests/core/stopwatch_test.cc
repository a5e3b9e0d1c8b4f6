// core::Deadline on its two time bases: a sleeping thread spends wall time but no CPU time, a
// busy one spends both.
#include "core/stopwatch.h"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <thread>

namespace dvr::core {
namespace {

TEST(Deadline, ThreadCpuBudgetIgnoresTimeSpentWaiting) {
  const Deadline wall(0.05), cpu(0.05, TimeBase::kThreadCpu);
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  EXPECT_TRUE(wall.expired());
  EXPECT_FALSE(cpu.expired());
  EXPECT_LT(cpu.elapsed(), 0.05);
  // Busy until the thread has used 20 ms of CPU: the CPU deadline of 10 ms has expired.
  const Deadline busy(0.01, TimeBase::kThreadCpu);
  const double start = thread_cpu_seconds();
  volatile double sink = 0.0;
  while (thread_cpu_seconds() - start < 0.02) sink = sink + 1.0;
  EXPECT_TRUE(busy.expired());
  EXPECT_GE(busy.elapsed(), 0.02);
}

TEST(Deadline, NonPositiveOrInfiniteBudgetNeverExpires) {
  for (const TimeBase base : {TimeBase::kWall, TimeBase::kThreadCpu}) {
    EXPECT_FALSE(Deadline(0.0, base).expired());
    EXPECT_FALSE(Deadline(-1.0, base).expired());
    EXPECT_FALSE(Deadline(std::numeric_limits<double>::infinity(), base).expired());
  }
}

}  // namespace
}  // namespace dvr::core
