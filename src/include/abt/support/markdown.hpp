#pragma once
/// Markdown tables (GitHub's pipe tables), as abt::sar's evaluation writes its
/// tables.md: a Table (abt/support/format.hpp) as a header row, a rule that
/// sets each column's alignment, and one row per line. Cells are not padded:
/// the file is read rendered, and a diff of two runs then shows the figures
/// that changed, not the spaces around them.

#include <string>
#include <string_view>

#include "abt/support/format.hpp"

namespace abt::support {

/// `text` safe inside one cell: a '|' would end the cell, so it is escaped
/// ("\|"), and a line break would end the row, so it becomes a space.
[[nodiscard]] std::string markdown_cell(std::string_view text);

/// "| a | b |\n| --- | ---: |\n" and then one "| ... |\n" line per row, every
/// header and cell escaped with markdown_cell: the rule's "---" aligns a
/// column left, "---:" right. The header row is always there (Markdown
/// needs one), empty headers included.
[[nodiscard]] std::string render_markdown(const Table& table);

}  // namespace abt::support
