// Cooperative interruption: the CLI installs a SIGINT/SIGTERM handler that sets a flag; long
// loops poll it, finish the item in hand, save what is done and return, so that a later run can
// resume without losing finished work.
#pragma once

namespace dvr::core {

void install_interrupt_handler();
bool interrupt_requested();
void request_interrupt();  // for tests and for programmatic cancellation
void clear_interrupt();

}  // namespace dvr::core
