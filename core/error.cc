#include "core/error.h"

namespace dvr::core {
namespace {

std::string format_location(const InputLocation& loc, const std::string& message) {
  std::ostringstream out;
  if (!loc.file.empty()) {
    out << loc.file;
    if (loc.line > 0) {
      out << ':' << loc.line;
      if (loc.column > 0) out << ':' << loc.column;
    }
    out << ": ";
  }
  if (!loc.key.empty()) out << loc.key << ": ";
  out << message;
  std::string text = out.str();
  // Keep the message on one line whatever the caller passed.
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace

InputError::InputError(InputLocation location, const std::string& message)
    : Error(format_location(location, message)), location_(std::move(location)), message_(message) {}

void throw_demand_failure(const char* condition, const char* file, int line, const std::string& message) {
  std::ostringstream out;
  out << file << ':' << line << ": check failed: " << condition;
  if (!message.empty()) out << " (" << message << ')';
  throw InternalError(out.str());
}

std::string current_exception_message() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

std::string expected_got(const std::string& expected, const std::string& got) {
  return "expected " + expected + ", got " + got;
}

}  // namespace dvr::core
