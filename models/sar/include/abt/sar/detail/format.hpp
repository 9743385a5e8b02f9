#pragma once
/// Numbers in abt::sar's error messages (in abt::detail, beside the core's raise).

#include <charconv>
#include <string>

namespace abt::detail {

/// The shortest text that reads back as the same double, so that a message
/// shows the value as the caller wrote it ("-1", "0.1", "nan"), not rounded.
[[nodiscard]] inline std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace abt::detail
