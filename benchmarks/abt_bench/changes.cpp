#include "abt_bench/changes.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

namespace abt::bench {

namespace {

using nlohmann::json;

/// `value` as it would appear in the file, for messages: compact JSON, and
/// names for what JSON cannot print (an overflowed number).
std::string shown(const json& value) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    return "a number too large for a double";
  }
  std::string text = value.dump();
  constexpr std::size_t kLongest = 80;
  if (text.size() > kLongest) text = text.substr(0, kLongest - 3) + "...";
  return text;
}

std::string_view type_name(const json& value) {
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_null()) return "null";
  if (value.is_array()) return "an array";
  return "an object";
}

/// A whole number that JSON may spell as an integer or as a number without a
/// fraction (5, 5.0, 5e0); nullopt otherwise. Integers beyond int64 parse as
/// unsigned or as floats, and are out of every range asked here.
std::optional<long double> whole(const json& value) {
  if (value.is_number_unsigned()) return static_cast<long double>(value.get<std::uint64_t>());
  if (value.is_number_integer()) return static_cast<long double>(value.get<std::int64_t>());
  if (value.is_number_float()) {
    const double d = value.get<double>();
    if (std::isfinite(d) && std::floor(d) == d) return static_cast<long double>(d);
  }
  return std::nullopt;
}

std::optional<int> to_int(const json& value) {
  const auto w = whole(value);
  if (!w || *w < static_cast<long double>(INT_MIN) || *w > static_cast<long double>(INT_MAX)) {
    return std::nullopt;
  }
  return static_cast<int>(*w);
}

bool is_number_array(const json& value) {
  return value.is_array() &&
         std::ranges::all_of(value, [](const json& item) { return item.is_number(); });
}

/// Parses with comments, and rejects an object that has a key twice (JSON
/// allows it; nlohmann keeps the last, which would hide a mistake).
json parse_json(std::string_view text, std::string_view name) {
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const json::parser_callback_t check_keys = [&](int /*depth*/, json::parse_event_t event,
                                                 json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
            duplicate.empty()) {
          duplicate = parsed.get<std::string>();
        }
        break;
      default:
        break;
    }
    return true;
  };
  json document;
  try {
    document = json::parse(text.begin(), text.end(), check_keys, /*allow_exceptions=*/true,
                           /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 5: ...",
    // or out_of_range.406 for a number beyond a double's range: the
    // bracketed id says nothing to the user.
    std::string message = e.what();
    if (const auto end = message.find("] "); message.starts_with("[json.") && end != message.npos) {
      message.erase(0, end + 2);
    }
    // nlohmann quotes the last token read, which may hold a line break: the
    // error must stay one line.
    std::ranges::replace_if(
        message, [](char c) { return c == '\n' || c == '\r' || c == '\t'; }, ' ');
    throw UsageError(std::string(name) + ": not valid JSON: " + message);
  }
  if (!duplicate.empty()) {
    throw UsageError(std::string(name) + ": the key \"" + duplicate +
                     "\" appears twice in one object; give each key once");
  }
  return document;
}

std::size_t parse_step(const json& value, const std::string& where) {
  const auto w = whole(value);
  if (!w || *w < 0 || *w > static_cast<long double>(std::numeric_limits<std::uint32_t>::max())) {
    throw UsageError(where + ".step: expected a whole number >= 0 (the step at whose start the " +
                     "changes happen), got " + shown(value));
  }
  return static_cast<std::size_t>(*w);
}

ChangeEntry parse_entry(const json& item, std::size_t index, std::string_view name) {
  const std::string at = std::string(name) + ": changes[" + std::to_string(index) + "]";
  if (!item.is_object()) {
    throw UsageError(at + ": expected an object such as {\"step\": 5, \"<kind>\": {...}}, got " +
                     std::string(type_name(item)));
  }
  ChangeEntry entry;
  const auto step = item.find("step");
  if (step == item.end())
    throw UsageError(at + ": no \"step\" (the step at whose start it happens)");
  entry.step = parse_step(*step, at);

  std::vector<std::string> kinds;
  for (const auto& [key, value] : item.items()) {
    if (key != "step") kinds.push_back(key);
  }
  if (kinds.empty()) {
    throw UsageError(at + ": no change next to \"step\"; give one kind of change, such as " +
                     "\"add_obstacles\": {...}");
  }
  if (kinds.size() > 1) {
    std::string listed;
    for (const auto& k : kinds) listed += (listed.empty() ? "" : ", ") + k;
    throw UsageError(at + ": " + std::to_string(kinds.size()) + " kinds of change (" + listed +
                     "); give one per entry (entries may share a step)");
  }
  entry.kind = kinds.front();
  entry.where = at + "." + entry.kind;
  const json& fields = item.at(entry.kind);
  if (!fields.is_object()) {
    throw UsageError(entry.where + ": expected an object of fields, such as {\"from\": [3, 6]}, " +
                     "got " + std::string(type_name(fields)) + " " + shown(fields));
  }
  for (const auto& [key, value] : fields.items()) {
    if (!value.is_number() && !is_number_array(value)) {
      throw UsageError(entry.where + "." + key +
                       ": expected a number or an array of numbers, got " +
                       std::string(type_name(value)) + " " + shown(value));
    }
    entry.fields.emplace(key, value);
  }
  return entry;
}

Size parse_size_key(const json& value, std::string_view name) {
  const std::string message =
      std::string(name) + ": \"size\" must be [n, k], two whole numbers >= 1 (as --size n,k), got ";
  if (!value.is_array() || value.size() != 2) throw UsageError(message + shown(value));
  const auto n = to_int(value[0]);
  const auto k = to_int(value[1]);
  if (!n || !k || *n < 1 || *k < 1) throw UsageError(message + shown(value));
  return Size{static_cast<std::size_t>(*n), static_cast<std::size_t>(*k)};
}

}  // namespace

// ---- ChangeEntry --------------------------------------------------------------

void ChangeEntry::fail(std::string_view name, const std::string& message) const {
  throw UsageError(where + "." + std::string(name) + ": " + message);
}

void ChangeEntry::expect_fields(std::initializer_list<std::string_view> names) const {
  std::string expected;
  for (const std::string_view n : names)
    expected += (expected.empty() ? "" : ", ") + std::string(n);
  if (names.size() == 0) expected = "none";
  for (const auto& [key, value] : fields) {
    if (std::ranges::find(names, key) == names.end()) {
      throw UsageError(where + ": unknown field \"" + key + "\" (" + kind + " has: " + expected +
                       ")");
    }
  }
  for (const std::string_view n : names) {
    if (!fields.contains(std::string(n))) {
      throw UsageError(where + ": the field \"" + std::string(n) + "\" is missing (" + kind +
                       " has: " + expected + ")");
    }
  }
}

const nlohmann::json& ChangeEntry::field(std::string_view name) const {
  const auto it = fields.find(std::string(name));
  if (it == fields.end()) {
    throw UsageError(where + ": the field \"" + std::string(name) + "\" is missing");
  }
  return it->second;
}

int ChangeEntry::integer(std::string_view name) const {
  const json& value = field(name);
  const auto i = to_int(value);
  if (!i) fail(name, "expected a whole number, got " + shown(value));
  return *i;
}

double ChangeEntry::number(std::string_view name) const {
  const json& value = field(name);
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    fail(name, "expected a finite number, got " + shown(value));
  }
  return value.get<double>();
}

std::array<int, 2> ChangeEntry::cell(std::string_view name) const {
  const json& value = field(name);
  const std::string expected = "expected a cell [row, col], two whole numbers, got ";
  if (!value.is_array() || value.size() != 2) fail(name, expected + shown(value));
  const auto row = to_int(value[0]);
  const auto col = to_int(value[1]);
  if (!row || !col) fail(name, expected + shown(value));
  return {*row, *col};
}

std::array<double, 3> ChangeEntry::vector3(std::string_view name) const {
  const json& value = field(name);
  const std::string expected = "expected a point [x, y, z], three finite numbers, got ";
  if (!value.is_array() || value.size() != 3) fail(name, expected + shown(value));
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>())) {
      fail(name, expected + shown(value));
    }
    out[i] = value[i].get<double>();
  }
  return out;
}

// ---- the file -------------------------------------------------------------------

ChangeFile parse_change_file(std::string_view text, std::string_view name) {
  const json document = parse_json(text, name);
  const std::string file(name);
  if (!document.is_object()) {
    throw UsageError(file + ": expected an object {\"changes\": [...]} at the top, got " +
                     std::string(type_name(document)));
  }
  for (const auto& [key, value] : document.items()) {
    if (key != "problem" && key != "size" && key != "changes") {
      throw UsageError(file + ": unknown key \"" + key +
                       "\" at the top (expected problem, size, changes)");
    }
  }
  ChangeFile out;
  out.name = file;
  if (const auto problem = document.find("problem"); problem != document.end()) {
    if (!problem->is_string() || problem->get<std::string>().empty()) {
      throw UsageError(file + ": \"problem\" must be a problem's name, such as \"tag\", got " +
                       shown(*problem));
    }
    out.problem = problem->get<std::string>();
  }
  if (const auto size = document.find("size"); size != document.end()) {
    out.size = parse_size_key(*size, name);
  }
  const auto changes = document.find("changes");
  if (changes == document.end()) {
    throw UsageError(file + ": no \"changes\": expected an array of changes at the top");
  }
  if (!changes->is_array()) {
    throw UsageError(file + ": \"changes\" must be an array, got " +
                     std::string(type_name(*changes)));
  }
  if (changes->empty()) throw UsageError(file + ": \"changes\" is empty: give at least one change");
  for (std::size_t i = 0; i < changes->size(); ++i) {
    out.entries.push_back(parse_entry((*changes)[i], i, name));
  }
  return out;
}

ChangeFile read_change_file(const std::string& path) {
  const std::string option = "--changes '" + path + "'";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw UsageError(option + " is a directory, not a change file");
  }
  errno = 0;
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) {
    const int error = errno;
    throw UsageError(option + " cannot be read" +
                     (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw UsageError(option + " cannot be read: the read failed");
  ChangeFile file = parse_change_file(text.str(), std::filesystem::path(path).filename().string());
  file.path = path;
  return file;
}

void check_change_file_matches(const ChangeFile& file, const BenchConfig& config) {
  if (file.problem && *file.problem != config.problem) {
    throw UsageError(file.name + " is for the problem '" + *file.problem +
                     "' (its \"problem\" key), not '" + config.problem + "' (--problem)");
  }
  if (file.size) {
    if (!config.size) {
      throw UsageError(file.name + " gives the size " + to_string(*file.size) + ", but " +
                       config.problem + " has no size");
    }
    if (*file.size != *config.size) {
      throw UsageError(file.name + " is for the size " + to_string(*file.size) +
                       " (its \"size\" key), not " + to_string(*config.size) + " (--size)");
    }
  }
}

std::vector<ChangeStep> change_steps(const std::vector<ChangeEntry>& entries) {
  std::map<std::size_t, std::size_t> counts;
  for (const ChangeEntry& e : entries) ++counts[e.step];
  std::vector<ChangeStep> out;
  for (const auto& [step, count] : counts) out.push_back(ChangeStep{step, count});
  return out;
}

}  // namespace abt::bench
