// Shared helpers of the libFuzzer harnesses (fuzz/README in docs/fuzzing.md).
//
// A harness calls one dvr parser on the fuzzer's bytes. The parser's documented errors
// (core::InputError for bad input, core::NotAvailableError for a part compiled out of the fuzz
// build) are the expected outcome and are swallowed by run_parser(); every other exception is a
// finding: run_parser() prints its type and message and aborts, so libFuzzer saves the input.
// Crashes, hangs (-timeout), oversized allocations (-malloc_limit_mb) and sanitizer reports are
// findings through libFuzzer itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"

namespace dvr::fuzz {

// The bytes as a string (embedded NULs kept).
inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Writes the bytes to this process's input file and returns its path. The file is
// <tmp>/dvr-fuzz-<pid>/scenes/input/<name> (created on first use, removed at exit) next to links
// to every file of domains/assets: a shipped world's `urdf: panda.urdf` and a shipped scene's
// `world: ../../assets/dual_panda_world.yaml` resolve as they do in the repository.
const std::string& write_input(const std::uint8_t* data, std::size_t size, const std::string& name);

// Aborts with the exception's type and message (the exception being handled).
[[noreturn]] void report_unexpected_exception();

template <typename F>
void run_parser(F&& parse) {
  try {
    parse();
  } catch (const core::InputError&) {
  } catch (const core::NotAvailableError&) {
  } catch (...) {
    report_unexpected_exception();
  }
}

}  // namespace dvr::fuzz
