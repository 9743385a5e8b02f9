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
