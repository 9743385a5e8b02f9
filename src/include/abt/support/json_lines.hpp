#pragma once
/// JSON lines: one JSON text per line, the record format of abt-bench --json
/// and of sar-mission's runs.jsonl.
///
/// The writer takes text, or any value with a dump() member (nlohmann's json
/// and ordered_json), so that abt::support needs no JSON library of its own:
/// each program keeps the one it builds its records with.

#include <concepts>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string_view>

namespace abt::support {

/// A file that cannot be opened, or a stream that failed while written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Opens `path` for appending, creating it when missing; throws OutputError
/// "'<path>' cannot be opened for appending: <reason>".
[[nodiscard]] std::ofstream open_for_append(const std::filesystem::path& path);

/// Appends JSON texts to a stream, one a line.
class JsonLines {
 public:
  /// Lines go to `out`, which must outlive the writer.
  explicit JsonLines(std::ostream& out) : out_(out) {}

  /// Writes `text` as one line, then flushes, so that every line written
  /// survives a program that is stopped later (a long benchmark, interrupted).
  /// Line breaks in `text` are dropped: a JSON text has none inside its
  /// strings, which escape them, so what is left is the same JSON, and a
  /// pretty-printed text keeps its indentation as spaces. The text is not
  /// parsed. Throws OutputError when the stream fails.
  void write_text(std::string_view text);

  /// Writes `record.dump()`: the compact text of a JSON value.
  template <class Json>
    requires requires(const Json& json) {
      { json.dump() } -> std::convertible_to<std::string_view>;
    }
  void write(const Json& record) {
    write_text(record.dump());
  }

  /// The lines this writer has written.
  [[nodiscard]] std::size_t lines() const { return lines_; }

 private:
  std::ostream& out_;
  std::size_t lines_ = 0;
};

}  // namespace abt::support
