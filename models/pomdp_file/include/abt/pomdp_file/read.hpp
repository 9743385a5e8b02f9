#pragma once
/// Reading problem files into a `TabularModel`: Cassandra's `.pomdp` text
/// format (docs/POMDP_FILES.md gives the grammar this reader takes) and APPL's
/// `.pomdpx` XML format, plain or gzipped.
///
/// Nothing here prints: what a careful user should know about a file that was
/// accepted (a start belief renormalised, say) comes back as `Warning`s, and a
/// file that is not accepted throws `ParseError`, whose message starts with
/// "file:line:column: " and says what was found and what was expected.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "abt/errors.hpp"
#include "abt/pomdp_file/tabular_model.hpp"

namespace abt::pomdp_file {

/// A file that cannot be read or is not a legal problem file. `line()` and
/// `column()` count from 1; both are 0 when the problem is the whole file
/// (it cannot be opened, say).
class ParseError : public InvalidArgument {
 public:
  ParseError(std::string file, std::size_t line, std::size_t column, std::string message);

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  /// The message without the location.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::size_t column_;
  std::string message_;
};

/// Something accepted that the user should know about.
struct Warning {
  std::string file;
  std::size_t line = 0;  ///< 0: about the whole file
  std::size_t column = 0;
  std::string message;
  /// "file:line:column: message" (or "file: message").
  std::string to_string() const;
};

/// Bounds that keep a hostile or mistaken file from exhausting memory; each
/// is checked before the memory is taken, and exceeding one is a ParseError
/// naming the bound.
struct ReadLimits {
  std::size_t max_bytes = std::size_t{1} << 30;    ///< file size after gunzip
  std::size_t max_states = std::size_t{1} << 24;   ///< |S| and |O| (after flattening, for .pomdpx)
  std::size_t max_rows = std::size_t{1} << 24;     ///< |A| x |S|: T rows, and O rows
  std::size_t max_entries = std::size_t{1} << 28;  ///< nonzero T and O entries held at once
  /// Outcomes (s, a, s', o) with T(s'|s,a) O(o|s',a) > 0: the model asks the
  /// reward of each once, and keeps one value each where it depends on them.
  std::size_t max_outcomes = std::size_t{1} << 28;
};

struct ReadOptions {
  TabularOptions model;
  ReadLimits limits;
};

/// A model and what was noticed while reading it.
struct LoadedModel {
  TabularModel model;
  std::vector<Warning> warnings;
};

/// Parses `.pomdp` text; `source` names it in messages.
LoadedModel parse_pomdp(std::string_view text, std::string_view source,
                        const ReadOptions& options = {});

/// Parses POMDPX text; `source` names it in messages.
LoadedModel parse_pomdpx(std::string_view text, std::string_view source,
                         const ReadOptions& options = {});

/// Reads a `.pomdp` or `.pomdpx` file, gzipped or not (told by its first
/// bytes). A file whose first non-blank character is '<' is read as POMDPX,
/// anything else as `.pomdp`.
LoadedModel read_model_file(const std::filesystem::path& path, const ReadOptions& options = {});

/// The bytes of a file, gunzipped when it starts with the gzip magic number;
/// throws ParseError (line 0) when it cannot be read or exceeds `max_bytes`.
std::string read_file_text(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace abt::pomdp_file
