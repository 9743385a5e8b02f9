#include "abt/support/markdown.hpp"

#include <cstddef>
#include <vector>

namespace abt::support {

namespace {

/// One line of the table, "| a | b |\n", each cell escaped.
void append_row(std::string& out, const std::vector<std::string>& cells) {
  out += '|';
  for (const std::string& cell : cells) {
    out += ' ';
    out += markdown_cell(cell);
    out += " |";
  }
  out += '\n';
}

}  // namespace

std::string markdown_cell(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '\n' || c == '\r') {
      out += ' ';
      continue;
    }
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string render_markdown(const Table& table) {
  std::vector<std::string> headers;
  std::vector<std::string> rule;
  for (const Table::Column& column : table.columns()) {
    headers.push_back(column.header);
    rule.emplace_back(column.align == Align::right ? "---:" : "---");
  }
  std::string out;
  append_row(out, headers);
  append_row(out, rule);
  for (std::size_t i = 0; i < table.rows(); ++i) append_row(out, table.row(i));
  return out;
}

}  // namespace abt::support
