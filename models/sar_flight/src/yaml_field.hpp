#pragma once
// Private to abt::sar's sources: YAML read with the place of every value, so
// that the scenario and detector-profile readers report a bad value as
//     file:line:column: key.path: what is wrong
// Not installed; yaml-cpp stays out of the public headers.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::detail {

/// A YAML node with where it came from: the file, its line and column, and
/// the key path from the document's root ("planner.z_min").
class Field {
 public:
  Field(YAML::Node node, std::string source, std::string path)
      : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& source() const { return source_; }

  /// "file:line:col: path" for messages about this node.
  [[nodiscard]] std::string where() const {
    std::string at = source_;
    const YAML::Mark mark = node_.Mark();
    if (!node_.IsNull() && mark.line >= 0) {
      at += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    }
    return path_.empty() ? at : at + ": " + path_;
  }

  [[noreturn]] void fail(const std::string& message) const {
    detail::raise<InvalidArgument>(where() + ": " + message);
  }

  void expect_map() const {
    if (!node_.IsMap()) fail("must be a mapping of keys to values");
  }

  /// Rejects keys outside `known` (a misspelt key would otherwise be ignored).
  void only_keys(std::initializer_list<std::string_view> known) const {
    expect_map();
    for (const auto& item : node_) {
      const std::string key = item.first.as<std::string>();
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        Field(item.first, source_, child_path(key)).fail("unknown key (known here: " + list + ")");
      }
    }
  }

  [[nodiscard]] std::optional<Field> get(std::string_view key) const {
    const YAML::Node child = node_[std::string(key)];
    if (!child.IsDefined() || child.IsNull()) return std::nullopt;
    return Field(child, source_, child_path(key));
  }

  [[nodiscard]] Field at(std::string_view key) const {
    std::optional<Field> child = get(key);
    if (!child) fail("missing key '" + std::string(key) + "'");
    return *child;
  }

  [[nodiscard]] Field item(std::size_t i) const {
    return Field(node_[i], source_, path_ + "[" + std::to_string(i) + "]");
  }

  [[nodiscard]] double as_number() const {
    if (!node_.IsScalar()) fail("must be a number");
    double value = 0.0;
    if (!YAML::convert<double>::decode(node_, value)) {
      fail("must be a number, got '" + node_.Scalar() + "'");
    }
    if (!std::isfinite(value)) fail("must be finite, got " + node_.Scalar());
    return value;
  }

  [[nodiscard]] int as_int() const {
    const double value = as_number();
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      fail("must be a whole number, got " + node_.Scalar());
    }
    return static_cast<int>(value);
  }

  [[nodiscard]] std::string as_string() const {
    if (!node_.IsScalar()) fail("must be a text value");
    return node_.Scalar();
  }

  [[nodiscard]] bool as_bool() const {
    bool value = false;
    if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) {
      fail("must be true or false, got '" + node_.Scalar() + "'");
    }
    return value;
  }

  [[nodiscard]] std::size_t size() const {
    if (!node_.IsSequence()) fail("must be a list");
    return node_.size();
  }

  /// A list of exactly `n` numbers.
  template <int N>
  [[nodiscard]] Eigen::Matrix<double, N, 1> as_vector() const {
    if (size() != static_cast<std::size_t>(N)) {
      fail("must be a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = item(static_cast<std::size_t>(i)).as_number();
    return v;
  }

  /// Reads an optional number into `out`, checking it with `ok`.
  template <class Check>
  void number_into(std::string_view key, double& out, Check ok, const char* rule) const {
    if (std::optional<Field> child = get(key)) {
      const double value = child->as_number();
      if (!ok(value)) child->fail(std::string(rule) + ", got " + detail::format_number(value));
      out = value;
    }
  }

 private:
  [[nodiscard]] std::string child_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  YAML::Node node_;
  std::string source_;
  std::string path_;
};

/// Parses `yaml` (its first document); a syntax error is reported as
/// "source:line:column: not valid YAML: ...", and a mapping with the same key
/// twice, which yaml-cpp would accept and then read only the first of, as
/// "source:line:column: key.path: the key is given twice in one mapping
/// (first on line N)" at the second (abt::InvalidArgument).
[[nodiscard]] YAML::Node load_yaml(std::string_view yaml, const std::string& source);

/// The whole of a file; `what` names it in the error when it cannot be read
/// ("path: cannot open the scenario file").
[[nodiscard]] std::string read_text_file(const std::filesystem::path& path, std::string_view what);

}  // namespace abt::detail
