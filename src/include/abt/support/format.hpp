#pragma once
/// Plain-text output: number formatting and an aligned table, shared by
/// abt-bench, sar-mission and abt::sar's reports.
///
/// Everything here returns strings, so that a report can be tested without a
/// terminal. Numbers are written with std::to_chars, not printf, so that they
/// read the same whatever locale the program using abt has set. Widths count
/// UTF-8 code points, not bytes, so that "±" lines up.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace abt::support {

/// `value` with `decimals` digits after the point, correctly rounded; "n/a"
/// for NaN, "inf"/"-inf". A value that rounds to zero is "0.00", never
/// "-0.00".
[[nodiscard]] std::string format_fixed(double value, int decimals);

/// `value` as format_fixed writes it, or `missing` when it is not finite: a
/// table's or a file's own mark for "no figure" ("-", or "" in a CSV field).
[[nodiscard]] std::string format_finite(double value, int decimals, std::string_view missing = "-");

/// A setting as the user would type it: up to six significant digits, no
/// trailing zeros ("10", "0.5", "1e-06"); "n/a" for NaN.
[[nodiscard]] std::string format_number(double value);

/// An integer with thousands separators: 1234567 -> "1,234,567".
[[nodiscard]] std::string format_count(std::uint64_t value);

/// A rate or other positive magnitude: integers with separators from 1000 up,
/// three significant digits below ("n/a" for NaN, e.g. a rate over zero time).
[[nodiscard]] std::string format_rate(double value);

/// Bytes in binary units: "812 B", "12.3 KiB", "101.5 MiB", "1.25 GiB".
[[nodiscard]] std::string format_bytes(std::uint64_t bytes);

/// "mean ± standard error", both with `decimals` digits ("± n/a" without one).
[[nodiscard]] std::string format_mean_se(double mean, double standard_error, int decimals);

/// The number of terminal columns `text` takes: its UTF-8 code points.
[[nodiscard]] std::size_t display_width(std::string_view text);

enum class Align { left, right };

/// A table of strings rendered with aligned columns, two spaces apart, and a
/// dashed rule under the header (omitted when every header is empty); the
/// same table renders as Markdown too (abt/support/markdown.hpp).
class Table {
 public:
  struct Column {
    std::string header;
    Align align = Align::left;
  };

  explicit Table(std::vector<Column> columns);

  /// Adds a row; it must have one cell per column (abt::InvalidArgument otherwise).
  void add_row(std::vector<std::string> cells);

  [[nodiscard]] std::size_t rows() const { return rows_.size(); }
  [[nodiscard]] const std::vector<Column>& columns() const { return columns_; }
  /// The cells of row `i` (< rows()), one per column.
  [[nodiscard]] const std::vector<std::string>& row(std::size_t i) const { return rows_.at(i); }

  /// The table, one line per row, each ending in '\n', no trailing spaces.
  [[nodiscard]] std::string render() const;

 private:
  std::vector<Column> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace abt::support
