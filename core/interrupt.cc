#include "core/interrupt.h"

#include <atomic>
#include <csignal>

namespace dvr::core {
namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void dvr_on_signal(int) { g_interrupted.store(true); }
}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, dvr_on_signal);
  std::signal(SIGTERM, dvr_on_signal);
}
bool interrupt_requested() { return g_interrupted.load(std::memory_order_relaxed); }
void request_interrupt() { g_interrupted.store(true); }
void clear_interrupt() { g_interrupted.store(false); }

}  // namespace dvr::core
