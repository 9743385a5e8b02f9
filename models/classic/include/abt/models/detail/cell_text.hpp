#pragma once
/// "(row, col)" for the classic grid models' error messages.

#include <string>

namespace abt::detail {

inline std::string cell_text(int row, int col) {
  // Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) on
  // "(" + std::string.
  std::string text = "(";
  text += std::to_string(row);
  text += ", ";
  text += std::to_string(col);
  text += ")";
  return text;
}

}  // namespace abt::detail
