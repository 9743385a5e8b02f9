#pragma once
/// The change files of `abt-bench --changes FILE`: model changes scheduled by
/// step, read generically here and turned into a model's `Change` values by
/// the problem table (problems.cpp).
///
/// A change file is JSON with comments (`//` and `/* */`), so that each file
/// can say where its changes come from and what they test:
///
///     // Tag, mid-wall: ...
///     {
///       "problem": "tag",   // optional: must match --problem
///       "size": [7, 8],     // optional: must match --size (problems with sizes)
///       "changes": [
///         {"step": 5, "add_obstacles": {"from": [3, 6], "to": [4, 6]}},
///         {"step": 10, "remove_obstacles": {"from": [0, 0], "to": [2, 0]}}
///       ]
///     }
///
/// Each entry has `step` (a whole number >= 0: the changes of step t happen at
/// the start of step t, before planning) and exactly one other key, the kind
/// of change, whose value is an object of fields, each a number or an array
/// of numbers. Entries may come in any order; the entries of one step are
/// applied in the file's order. Every mistake throws UsageError with a message
/// that names the file, the entry and the field.

#include <array>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "abt_bench/options.hpp"

namespace abt::bench {

/// One entry of a change file.
struct ChangeEntry {
  std::size_t step = 0;
  std::string kind;                              ///< e.g. "add_obstacles"
  std::map<std::string, nlohmann::json> fields;  ///< e.g. "from" -> [3, 6]
  std::string where;  ///< e.g. "tag-mid-wall.json: changes[1].remove_obstacles"

  /// Throws UsageError unless the fields are exactly `names`: naming an
  /// unknown field (and the expected ones) or the first missing one.
  void expect_fields(std::initializer_list<std::string_view> names) const;

  /// A whole number (a JSON integer, or a number with no fraction) that fits
  /// in an int.
  [[nodiscard]] int integer(std::string_view name) const;
  /// A finite number.
  [[nodiscard]] double number(std::string_view name) const;
  /// A cell: [row, col], two whole numbers.
  [[nodiscard]] std::array<int, 2> cell(std::string_view name) const;
  /// A point: [x, y, z], three finite numbers.
  [[nodiscard]] std::array<double, 3> vector3(std::string_view name) const;

  /// UsageError("<where>.<name>: <message>").
  [[noreturn]] void fail(std::string_view name, const std::string& message) const;

 private:
  [[nodiscard]] const nlohmann::json& field(std::string_view name) const;
};

/// A change file, read and checked for shape (not yet against a model).
struct ChangeFile {
  std::string path;                    ///< as given to --changes
  std::string name;                    ///< the file name without its folders, used in `where`
  std::optional<std::string> problem;  ///< the "problem" key
  std::optional<Size> size;            ///< the "size" key
  std::vector<ChangeEntry> entries;    ///< in the file's order
};

/// Parses the text of a change file; `name` names it in messages. Throws
/// UsageError.
[[nodiscard]] ChangeFile parse_change_file(std::string_view text, std::string_view name);

/// Reads and parses the change file at `path` (UsageError when it cannot be
/// read, naming the path and the reason).
[[nodiscard]] ChangeFile read_change_file(const std::string& path);

/// Checks the file's "problem" and "size" keys against the benchmark's
/// (UsageError naming the file and both values).
void check_change_file_matches(const ChangeFile& file, const BenchConfig& config);

/// The distinct steps of the entries in increasing order, with how many
/// entries each has.
struct ChangeStep {
  std::size_t step = 0;
  std::size_t changes = 0;
  bool operator==(const ChangeStep&) const = default;
};
[[nodiscard]] std::vector<ChangeStep> change_steps(const std::vector<ChangeEntry>& entries);

}  // namespace abt::bench
