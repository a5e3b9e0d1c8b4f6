// Error types of dvr and the always-on DVR_DEMAND check.
// InputError: bad user input (file, line, key path, what was expected, what was found).
// NotAvailableError: a feature compiled out of this build. InternalError: a broken invariant.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace dvr::core {

// Base of every exception dvr throws on purpose.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Where in a user's input a problem sits. Any part may be empty / zero (unknown).
struct InputLocation {
  std::string file;   // path as given by the user
  int line = 0;       // 1-based; 0 = unknown
  int column = 0;     // 1-based; 0 = unknown
  std::string key;    // key path such as "solver.options.max_iter"
};

// Bad user input. what() is one line: "file:line:column: key: message".
class InputError : public Error {
 public:
  InputError(InputLocation location, const std::string& message);
  const InputLocation& location() const { return location_; }
  const std::string& message() const { return message_; }

 private:
  InputLocation location_;
  std::string message_;
};

// A component that this build does not contain (its library was not found at configure time).
class NotAvailableError : public Error {
 public:
  explicit NotAvailableError(const std::string& what) : Error(what + ": not available in this build") {}
};

// A violated precondition or invariant: a programming error, never a user's.
class InternalError : public Error {
 public:
  explicit InternalError(const std::string& message) : Error(message) {}
};

[[noreturn]] void throw_demand_failure(const char* condition, const char* file, int line,
                                       const std::string& message);

// The message of the exception being handled (call inside a catch block): what() of a
// std::exception, "unknown exception" otherwise. For callbacks that must not let exceptions
// cross C code (solver backends) and store them for later.
std::string current_exception_message();

// Formats "expected X, got Y" consistently.
std::string expected_got(const std::string& expected, const std::string& got);

}  // namespace dvr::core

// Always-on check (never compiled away). The message is a stream expression, evaluated only on
// failure. Usage: DVR_DEMAND(n > 0, "n = " << n);   DVR_DEMAND(ok, "");
#define DVR_DEMAND(condition, message)                                               \
  do {                                                                               \
    if (!(condition)) {                                                              \
      std::ostringstream dvr_demand_stream_;                                         \
      dvr_demand_stream_ << message;                                                \
      ::dvr::core::throw_demand_failure(#condition, __FILE__, __LINE__,              \
                                        dvr_demand_stream_.str());                   \
    }                                                                                \
  } while (false)
