#include "abt/support/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <limits>
#include <system_error>

#include "abt/errors.hpp"

namespace abt::support {

namespace {

/// The text std::to_chars writes for `value` in `format` with `precision`.
std::string chars_of(double value, std::chars_format format, int precision) {
  // Enough for the largest double in fixed notation and its digits after the point.
  char buffer[std::numeric_limits<double>::max_exponent10 + 64];
  const auto [end, error] =
      std::to_chars(std::begin(buffer), std::end(buffer), value, format, precision);
  if (error != std::errc{}) {
    detail::raise<InvalidArgument>("abt::support: " + std::to_string(precision) +
                                   " digits do not fit a number's text");
  }
  return std::string(std::begin(buffer), end);
}

}  // namespace

std::string format_fixed(double value, int decimals) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::string text = chars_of(value, std::chars_format::fixed, decimals);
  // A negative value that rounds to zero keeps its sign in to_chars; a table
  // should not show it.
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

std::string format_finite(double value, int decimals, std::string_view missing) {
  return std::isfinite(value) ? format_fixed(value, decimals) : std::string(missing);
}

std::string format_number(double value) {
  if (std::isnan(value)) return "n/a";
  // Six significant digits, as printf's %g writes them.
  return chars_of(value, std::chars_format::general, 6);
}

std::string format_count(std::uint64_t value) {
  std::string digits = std::to_string(value);
  std::string out;
  out.reserve(digits.size() + digits.size() / 3);
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

std::string format_rate(double value) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  const double magnitude = std::fabs(value);
  if (magnitude >= 999.5) {
    const std::string digits = format_count(static_cast<std::uint64_t>(std::llround(magnitude)));
    return value < 0 ? "-" + digits : digits;
  }
  const int decimals = magnitude >= 99.95 ? 0 : magnitude >= 9.995 ? 1 : 2;
  return format_fixed(value, decimals);
}

std::string format_bytes(std::uint64_t bytes) {
  if (bytes < 1024) return std::to_string(bytes) + " B";
  static constexpr const char* kUnits[] = {"KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes) / 1024.0;
  std::size_t unit = 0;
  while (value >= 1024.0 && unit + 1 < std::size(kUnits)) {
    value /= 1024.0;
    ++unit;
  }
  const int decimals = value >= 99.95 ? 0 : value >= 9.995 ? 1 : 2;
  return format_fixed(value, decimals) + " " + kUnits[unit];
}

std::string format_mean_se(double mean, double standard_error, int decimals) {
  return format_fixed(mean, decimals) + " ± " + format_fixed(standard_error, decimals);
}

std::size_t display_width(std::string_view text) {
  return static_cast<std::size_t>(std::ranges::count_if(
      text, [](char c) { return (static_cast<unsigned char>(c) & 0xC0U) != 0x80U; }));
}

Table::Table(std::vector<Column> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) detail::raise<InvalidArgument>("abt::support::Table: no columns");
}

void Table::add_row(std::vector<std::string> cells) {
  if (cells.size() != columns_.size()) {
    detail::raise<InvalidArgument>("abt::support::Table::add_row: " + std::to_string(cells.size()) +
                                   " cells for " + std::to_string(columns_.size()) + " columns");
  }
  rows_.push_back(std::move(cells));
}

std::string Table::render() const {
  const bool has_header = std::ranges::any_of(columns_, [](const Column& c) { return !c.header.empty(); });
  std::vector<std::size_t> widths(columns_.size(), 0);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (has_header) widths[c] = display_width(columns_[c].header);
    for (const auto& row : rows_) widths[c] = std::max(widths[c], display_width(row[c]));
  }

  std::string out;
  auto emit = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::size_t pad = widths[c] - display_width(cells[c]);
      if (c > 0) line += "  ";
      if (columns_[c].align == Align::right) line.append(pad, ' ');
      line += cells[c];
      if (columns_[c].align == Align::left) line.append(pad, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line;
    out += '\n';
  };

  if (has_header) {
    std::vector<std::string> headers;
    std::vector<std::string> rules;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      headers.push_back(columns_[c].header);
      rules.emplace_back(widths[c], '-');
    }
    emit(headers);
    emit(rules);
  }
  for (const auto& row : rows_) emit(row);
  return out;
}

}  // namespace abt::support
