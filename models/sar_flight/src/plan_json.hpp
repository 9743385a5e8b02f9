#pragma once
/// The reading of QGroundControl `.plan` files (JSON) that read_plan_polygon
/// (qgc_plan.cpp) and read_mission_waypoints (lawnmower.cpp) share. Private
/// to the library's sources, so that nlohmann-json stays out of the public
/// headers; defined in qgc_plan.cpp.

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace abt::sar::plan_json {

/// A value as it appears in the file, with its JSON type, for messages;
/// shortened so that a whole mission pasted into the wrong key does not
/// flood the message.
[[nodiscard]] std::string shown(const nlohmann::json& value);

/// One plan file, read and parsed on construction and checked to be a plan
/// (a JSON object with fileType "Plan"). Every message it raises starts with
/// the reading function's name and the file's, then says what is wrong and
/// where (as a JSON path such as "mission.items[3].params[4]").
class PlanFile {
 public:
  /// `reader` names the public function reading the file, for messages.
  /// Throws abt::InvalidArgument when the file is missing, a directory,
  /// unreadable, not JSON or not a plan.
  PlanFile(std::string_view reader, const std::filesystem::path& path);

  [[nodiscard]] const nlohmann::json& root() const { return root_; }

  /// mission.items, which the format requires of every plan (even one whose
  /// polygon comes from the geofence); throws when it is missing or not an
  /// array.
  [[nodiscard]] const nlohmann::json& mission_items() const;

  /// A latitude or longitude (`name`) at JSON path `where`: a number in
  /// [-limit, limit].
  [[nodiscard]] double coordinate(const nlohmann::json& value, const std::string& where,
                                  std::string_view name, double limit) const;

  /// Throws abt::InvalidArgument: "<reader>: <file>: <what>".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  [[nodiscard]] nlohmann::json load(const std::filesystem::path& path) const;
  void check_file_type() const;

  std::string prefix_;  ///< "<reader>: <file>: ", set before anything can fail
  nlohmann::json root_;
};

}  // namespace abt::sar::plan_json
