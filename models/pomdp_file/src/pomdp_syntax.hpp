#pragma once
// What the .pomdp reader and writer must agree on: the reserved words, what
// a name is, and how a number is written so that it reads back exactly.

#include <algorithm>
#include <charconv>
#include <iterator>
#include <string>
#include <string_view>

namespace abt::pomdp_file::syntax {

inline constexpr std::string_view kReserved[] = {
    "discount", "values",   "states", "actions", "observations", "T",       "O",       "R",
    "uniform",  "identity", "reward", "cost",    "start",        "include", "exclude", "reset"};

inline bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
/// A character after a name's first letter.
inline bool is_name_char(char c) { return is_letter(c) || is_digit(c) || c == '_' || c == '-'; }

inline bool is_reserved(std::string_view word) {
  return std::find(std::begin(kReserved), std::end(kReserved), word) != std::end(kReserved);
}

/// Whether `name` can be written as a name: a letter, then letters, digits,
/// '_' or '-', and not a reserved word.
inline bool is_identifier(std::string_view name) {
  return !name.empty() && is_letter(name.front()) &&
         std::all_of(name.begin(), name.end(), is_name_char) && !is_reserved(name);
}

/// The shortest text that reads back as exactly `x`.
inline std::string shortest(double x) {
  char buffer[32];  // enough for any double's shortest form
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return error == std::errc() ? std::string(buffer, end) : std::to_string(x);
}

}  // namespace abt::pomdp_file::syntax
