#pragma once
/// Numbers in the library's messages. `std::to_string(double)` prints six
/// decimals ("0.100000", "0.000000" for 1e-9): a message would show a value
/// other than the one the caller passed. Here a double is written as the
/// shortest text that reads back as the same double, and the core and the
/// model components share this one formatter.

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

/// "(x, y)" or "(x, y, z)" of any fixed-size vector (Eigen's included).
/// Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) on
/// "(" + std::string.
template <class Vector>
[[nodiscard]] std::string format_point(const Vector& p) {
  std::string text = "(";
  for (decltype(p.size()) i = 0; i < p.size(); ++i) {
    if (i > 0) text += ", ";
    text += format_number(static_cast<double>(p[i]));
  }
  text += ')';
  return text;
}

}  // namespace abt::detail
