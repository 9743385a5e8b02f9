#include "abt/sar/flight/qgc_plan.hpp"

#include <cstddef>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "abt/errors.hpp"
#include "plan_json.hpp"

namespace abt::sar {

namespace plan_json {

using nlohmann::json;

namespace {

/// Long enough to show a wrong value, short enough that a whole mission
/// pasted into the wrong key does not flood the message.
constexpr std::size_t max_shown_chars = 60;

}  // namespace

std::string shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > max_shown_chars) text = text.substr(0, max_shown_chars) + "...";
  return text + " (" + value.type_name() + ")";
}

PlanFile::PlanFile(std::string_view reader, const std::filesystem::path& path)
    : prefix_(std::string(reader) + ": " + path.string() + ": "), root_(load(path)) {
  if (!root_.is_object()) {
    fail("not a QGroundControl plan: the top level is " + shown(root_) + ", expected an object");
  }
  check_file_type();
}

void PlanFile::fail(const std::string& what) const {
  detail::raise<InvalidArgument>(prefix_ + what);
}

json PlanFile::load(const std::filesystem::path& path) const {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) fail("no such file");
  if (error) fail("cannot be inspected: " + error.message());
  if (std::filesystem::is_directory(status)) fail("is a directory, not a plan file");

  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot be opened for reading");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) fail("could not be read");

  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // nlohmann's message carries the line and column of the fault.
    fail(std::string("is not valid JSON: ") + e.what());
  }
}

void PlanFile::check_file_type() const {
  const auto it = root_.find("fileType");
  if (it == root_.end()) fail("not a QGroundControl plan: it has no fileType");
  if (!it->is_string() || it->get_ref<const std::string&>() != "Plan") {
    fail("not a QGroundControl plan: fileType is " + shown(*it) + ", expected \"Plan\"");
  }
}

const json& PlanFile::mission_items() const {
  const auto mission = root_.find("mission");
  if (mission == root_.end()) fail("not a QGroundControl plan: it has no mission");
  if (!mission->is_object()) fail("mission is " + shown(*mission) + ", expected an object");
  const auto items = mission->find("items");
  if (items == mission->end()) fail("mission has no items");
  if (!items->is_array()) fail("mission.items is " + shown(*items) + ", expected an array");
  return *items;
}

double PlanFile::coordinate(const json& value, const std::string& where, std::string_view name,
                            double limit) const {
  if (!value.is_number()) {
    fail(where + " (" + std::string(name) + ") is " + shown(value) + ", expected a number");
  }
  const double degrees = value.get<double>();
  if (!(degrees >= -limit && degrees <= limit)) {
    fail(where + " (" + std::string(name) + ") is " + value.dump() + ", outside [" +
         json(-limit).dump() + ", " + json(limit).dump() + "]");
  }
  return degrees;
}

}  // namespace plan_json

namespace {

using nlohmann::json;
using plan_json::shown;

/// Reads the survey polygon of one plan file.
class PlanReader {
 public:
  explicit PlanReader(const std::filesystem::path& path)
      : file_("abt::sar::read_plan_polygon", path) {}

  std::vector<GeoPoint> read() const {
    if (auto survey = find_survey_polygon()) return *survey;
    if (auto fence = find_inclusion_fence()) return *fence;
    file_.fail(
        "has no polygon: no item of mission.items has complexItemType \"survey\" and "
        "geoFence.polygons has no inclusion polygon");
  }

 private:
  /// The documented format requires a mission with an items array, so a file
  /// without one is malformed even when a geofence could supply the polygon.
  std::optional<std::vector<GeoPoint>> find_survey_polygon() const {
    const json& items = file_.mission_items();
    for (std::size_t i = 0; i < items.size(); ++i) {
      const json& item = items[i];
      const std::string where = "mission.items[" + std::to_string(i) + "]";
      if (!item.is_object()) file_.fail(where + " is " + shown(item) + ", expected an object");
      const auto type = item.find("complexItemType");
      if (type == item.end() || !type->is_string() ||
          type->get_ref<const std::string&>() != "survey") {
        continue;
      }
      const auto polygon = item.find("polygon");
      if (polygon == item.end()) file_.fail(where + " is a survey without a polygon");
      return corners(*polygon, where + ".polygon");
    }
    return std::nullopt;
  }

  /// geoFence is optional in the format; when present it must be well formed,
  /// since a typo there would otherwise hide the fence the user meant.
  std::optional<std::vector<GeoPoint>> find_inclusion_fence() const {
    const json& root = file_.root();
    const auto fence = root.find("geoFence");
    if (fence == root.end()) return std::nullopt;
    if (!fence->is_object()) file_.fail("geoFence is " + shown(*fence) + ", expected an object");
    const auto polygons = fence->find("polygons");
    if (polygons == fence->end()) return std::nullopt;
    if (!polygons->is_array()) {
      file_.fail("geoFence.polygons is " + shown(*polygons) + ", expected an array");
    }

    for (std::size_t i = 0; i < polygons->size(); ++i) {
      const json& entry = (*polygons)[i];
      const std::string where = "geoFence.polygons[" + std::to_string(i) + "]";
      if (!entry.is_object()) file_.fail(where + " is " + shown(entry) + ", expected an object");
      const auto inclusion = entry.find("inclusion");
      if (inclusion == entry.end()) file_.fail(where + " has no inclusion");
      if (!inclusion->is_boolean()) {
        file_.fail(where + ".inclusion is " + shown(*inclusion) + ", expected true or false");
      }
      if (!inclusion->get<bool>()) continue;
      const auto polygon = entry.find("polygon");
      if (polygon == entry.end()) file_.fail(where + " has no polygon");
      return corners(*polygon, where + ".polygon");
    }
    return std::nullopt;
  }

  /// QGroundControl writes polygon vertices as [latitude, longitude] with no
  /// altitude and rejects any other length; so do we, rather than guess what
  /// a third value would mean.
  std::vector<GeoPoint> corners(const json& polygon, const std::string& where) const {
    if (!polygon.is_array()) file_.fail(where + " is " + shown(polygon) + ", expected an array");
    if (polygon.size() < 3) {
      file_.fail(where + " has " + std::to_string(polygon.size()) +
                 " corners; a polygon needs at least 3");
    }
    std::vector<GeoPoint> result;
    result.reserve(polygon.size());
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const json& corner = polygon[i];
      const std::string corner_where = where + "[" + std::to_string(i) + "]";
      if (!corner.is_array() || corner.size() != 2) {
        file_.fail(corner_where + " is " + shown(corner) + ", expected [latitude, longitude]");
      }
      GeoPoint point;
      point.latitude_deg = file_.coordinate(corner[0], corner_where + "[0]", "latitude", 90.0);
      point.longitude_deg = file_.coordinate(corner[1], corner_where + "[1]", "longitude", 180.0);
      result.push_back(point);
    }
    return result;
  }

  plan_json::PlanFile file_;
};

}  // namespace

std::vector<GeoPoint> read_plan_polygon(const std::filesystem::path& path) {
  return PlanReader(path).read();
}

}  // namespace abt::sar
