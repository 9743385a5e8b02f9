#include "abt/sar/flight/lawnmower.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"
#include "plan_json.hpp"

namespace abt::sar {

namespace {

using nlohmann::json;

// ---- the lawnmower ----

constexpr std::string_view kLawnmower = "abt::sar::lawnmower";

/// More legs than this means a polygon in the wrong unit or a spacing far too
/// small, not a survey anyone would fly.
constexpr double kMaxLegs = 100000.0;

[[noreturn]] void reject(const std::string& what) {
  detail::raise<InvalidArgument>(std::string(kLawnmower) + ": " + what);
}

/// Twice the signed area (shoelace), to tell a polygon from a line.
double twice_area(std::span<const Eigen::Vector2d> polygon) {
  double sum = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    sum += a.x() * b.y() - b.x() * a.y();
  }
  return sum;
}

/// What is wrong with a polygon of fewer than 3 corners or a non-finite one;
/// empty when nothing is.
std::string polygon_fault(std::span<const Eigen::Vector2d> polygon) {
  if (polygon.size() < 3) {
    return "the polygon has " + std::to_string(polygon.size()) + " corners; it needs at least 3";
  }
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (!polygon[i].allFinite()) {
      return "polygon corner " + std::to_string(i) + " must be finite, got " +
             detail::format_point(polygon[i]);
    }
  }
  return {};
}

void check_input(std::span<const Eigen::Vector2d> polygon, const Camera& camera,
                 const LawnmowerSettings& settings, const Eigen::Vector2d& start) {
  if (const std::string fault = polygon_fault(polygon); !fault.empty()) reject(fault);
  double size = 0.0;
  for (const Eigen::Vector2d& corner : polygon) size = std::max(size, (corner - polygon[0]).norm());
  if (!(std::abs(twice_area(polygon)) > 1e-12 * size * size)) {
    reject("the polygon has no area: its corners lie on one line");
  }
  camera.validate(std::string(kLawnmower) + ": camera");
  if (!std::isfinite(settings.altitude) || !(settings.altitude > 0.0)) {
    reject("settings.altitude must be positive and finite, got " +
           detail::format_number(settings.altitude));
  }
  if (!(settings.overlap >= 0.0 && settings.overlap < 1.0)) {
    reject("settings.overlap must be in [0, 1), got " + detail::format_number(settings.overlap));
  }
  if (std::isinf(settings.leg_angle)) {
    reject("settings.leg_angle must be finite, or NaN for the longest edge, got " +
           detail::format_number(settings.leg_angle));
  }
  if (!std::isfinite(settings.yaw)) {
    reject("settings.yaw must be finite, got " + detail::format_number(settings.yaw));
  }
  if (!start.allFinite()) reject("start must be finite, got " + detail::format_point(start));
}

/// The direction (rad, counter-clockwise from east) of the longest edge; the
/// first of equals.
double longest_edge_angle(std::span<const Eigen::Vector2d> polygon) {
  Eigen::Vector2d longest = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - polygon[i];
    if (edge.norm() > longest.norm()) longest = edge;
  }
  return std::atan2(longest.y(), longest.x());
}

struct Leg {
  Eigen::Vector2d from;
  Eigen::Vector2d to;
};

/// The leg on the line {p : across . p = offset}: from its first to its last
/// crossing of the polygon's boundary along `along` (as QGroundControl's
/// Survey takes the two crossings furthest apart). A corner on the line
/// counts as below it, so that it is one crossing, not two. Only called for
/// offsets strictly inside the polygon's extent, where the boundary crosses
/// the line at least twice.
Leg leg_on(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& along,
           const Eigen::Vector2d& across, double offset) {
  double first = std::numeric_limits<double>::infinity();
  double last = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const double da = across.dot(a) - offset;
    const double db = across.dot(b) - offset;
    if ((da > 0.0) == (db > 0.0)) continue;
    const double s = along.dot(a + (b - a) * (da / (da - db)));
    first = std::min(first, s);
    last = std::max(last, s);
  }
  return {along * first + across * offset, along * last + across * offset};
}

// ---- .plan files ----

/// MAVLink commands and frames of the items written and read.
constexpr int kNavWaypoint = 16;
constexpr int kNavReturnToLaunch = 20;
constexpr int kNavTakeoff = 22;
constexpr int kDoChangeSpeed = 178;
constexpr int kFrameMission = 2;
constexpr int kFrameGlobalRelativeAlt = 3;
constexpr int kFirmwarePx4 = 12;
constexpr int kVehicleQuadrotor = 2;
constexpr int kSpeedTypeGround = 1;

/// Reads the waypoints of one plan file, keeping the JSON path of each value
/// for messages.
class WaypointReader {
 public:
  WaypointReader(const std::filesystem::path& path, const LocalFrame& frame)
      : file_("abt::sar::read_mission_waypoints", path), frame_(frame) {}

  std::vector<Eigen::Vector3d> read() {
    read_items(file_.mission_items(), "mission.items");
    if (waypoints_.empty()) {
      file_.fail("has no waypoint: no item of mission.items is a NAV_WAYPOINT (command 16)");
    }
    return std::move(waypoints_);
  }

 private:
  void read_items(const json& items, const std::string& where) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      read_item(items[i], where + "[" + std::to_string(i) + "]");
    }
  }

  void read_item(const json& item, const std::string& where) {
    if (!item.is_object()) {
      file_.fail(where + " is " + plan_json::shown(item) + ", expected an object");
    }
    const json& type = member(item, "type", where);
    if (type == "SimpleItem") {
      read_simple_item(item, where);
    } else if (type == "ComplexItem") {
      read_complex_item(item, where);
    } else {
      file_.fail(where + ".type is " + plan_json::shown(type) +
                 ", expected \"SimpleItem\" or \"ComplexItem\"");
    }
  }

  void read_simple_item(const json& item, const std::string& where) {
    if (integer(member(item, "command", where), where + ".command") != kNavWaypoint) return;
    const std::int64_t frame = integer(member(item, "frame", where), where + ".frame");
    if (frame != kFrameGlobalRelativeAlt) {
      file_.fail(where + ".frame is " + std::to_string(frame) +
                 ", expected 3 (MAV_FRAME_GLOBAL_RELATIVE_ALT): only altitudes relative to "
                 "home are read");
    }
    const json& params = member(item, "params", where);
    if (!params.is_array() || params.size() != 7) {
      file_.fail(where + ".params is " + plan_json::shown(params) +
                 ", expected an array of 7 values");
    }
    const std::string at = where + ".params";
    const double latitude = file_.coordinate(params[4], at + "[4]", "latitude", 90.0);
    const double longitude = file_.coordinate(params[5], at + "[5]", "longitude", 180.0);
    if (!params[6].is_number()) {
      file_.fail(at + "[6] (altitude) is " + plan_json::shown(params[6]) + ", expected a number");
    }
    const double altitude = params[6].get<double>();
    // Relative to home, which stands on the frame's ground: the local z.
    const Eigen::Vector3d local =
        frame_.to_local({latitude, longitude, frame_.origin().altitude_m + altitude});
    waypoints_.emplace_back(local.x(), local.y(), altitude);
  }

  /// A survey (or corridor) stores the items it generated; a complex item
  /// without them cannot be read, and is an error rather than a silent gap.
  void read_complex_item(const json& item, const std::string& where) {
    const json& transects = member(item, "TransectStyleComplexItem", where);
    const std::string at = where + ".TransectStyleComplexItem";
    if (!transects.is_object()) {
      file_.fail(at + " is " + plan_json::shown(transects) + ", expected an object");
    }
    const json& items = member(transects, "Items", at);
    if (!items.is_array()) {
      file_.fail(at + ".Items is " + plan_json::shown(items) + ", expected an array");
    }
    read_items(items, at + ".Items");
  }

  const json& member(const json& object, const char* key, const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) file_.fail(where + " has no " + key);
    return *it;
  }

  std::int64_t integer(const json& value, const std::string& where) const {
    if (!value.is_number_integer()) {
      file_.fail(where + " is " + plan_json::shown(value) + ", expected an integer");
    }
    return value.get<std::int64_t>();
  }

  plan_json::PlanFile file_;
  const LocalFrame& frame_;
  std::vector<Eigen::Vector3d> waypoints_;
};

}  // namespace

std::vector<Eigen::Vector3d> lawnmower(std::span<const Eigen::Vector2d> polygon,
                                       const Camera& camera, const LawnmowerSettings& settings,
                                       const Eigen::Vector2d& start) {
  check_input(polygon, camera, settings, start);

  const double angle =
      std::isnan(settings.leg_angle) ? longest_edge_angle(polygon) : settings.leg_angle;
  const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d across(-along.y(), along.x());

  // The footprint's reach across the legs, as the UAV flies them at its yaw.
  const Footprint footprint =
      project_footprint(camera, Eigen::Vector3d(0.0, 0.0, settings.altitude), settings.yaw);
  double reach_low = std::numeric_limits<double>::infinity();
  double reach_high = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& corner : footprint.corners) {
    reach_low = std::min(reach_low, across.dot(corner));
    reach_high = std::max(reach_high, across.dot(corner));
  }
  const double spacing = (reach_high - reach_low) * (1.0 - settings.overlap);

  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& corner : polygon) {
    low = std::min(low, across.dot(corner));
    high = std::max(high, across.dot(corner));
  }
  const double extent = high - low;
  // The fewest legs whose spacing spans the extent; the relative slack keeps
  // an extent of exactly k spacings, rounded up by a bit, at k legs.
  const double needed = std::max(1.0, std::ceil(extent / spacing * (1.0 - 1e-12)));
  if (needed > kMaxLegs) {
    reject("the polygon is " + detail::format_number(extent) + " m across the legs, " +
           detail::format_number(needed) + " legs of " + detail::format_number(spacing) +
           " m spacing; more than " + detail::format_number(kMaxLegs) + " is not a survey");
  }
  const auto count = static_cast<std::size_t>(needed);
  const double margin = 0.5 * (extent - static_cast<double>(count - 1) * spacing);

  std::vector<Leg> legs;
  legs.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    legs.push_back(leg_on(polygon, along, across, low + margin + static_cast<double>(k) * spacing));
  }

  // Enter at the outer leg's end nearest the corner nearest `start`.
  const auto corner = std::min_element(
      polygon.begin(), polygon.end(), [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return (a - start).squaredNorm() < (b - start).squaredNorm();
      });
  const std::array<Eigen::Vector2d, 4> entries{legs.front().from, legs.front().to, legs.back().from,
                                               legs.back().to};
  const auto entry = static_cast<std::size_t>(
      std::min_element(entries.begin(), entries.end(),
                       [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
                         return (a - *corner).squaredNorm() < (b - *corner).squaredNorm();
                       }) -
      entries.begin());
  if (entry >= 2) std::reverse(legs.begin(), legs.end());
  bool forward = entry % 2 == 0;

  std::vector<Eigen::Vector3d> waypoints;
  waypoints.reserve(2 * count);
  for (const Leg& leg : legs) {
    const Eigen::Vector2d& first = forward ? leg.from : leg.to;
    const Eigen::Vector2d& second = forward ? leg.to : leg.from;
    waypoints.emplace_back(first.x(), first.y(), settings.altitude);
    waypoints.emplace_back(second.x(), second.y(), settings.altitude);
    forward = !forward;
  }
  return waypoints;
}

double path_length(std::span<const Eigen::Vector3d> points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

void write_mission_plan(const std::filesystem::path& path,
                        std::span<const Eigen::Vector3d> waypoints, const LocalFrame& frame,
                        std::span<const Eigen::Vector2d> polygon, const GeoPoint& home,
                        double speed) {
  const std::string where = "abt::sar::write_mission_plan: " + path.string() + ": ";
  const auto fail = [&](const std::string& what) { detail::raise<InvalidArgument>(where + what); };
  if (waypoints.empty()) fail("no waypoints to write");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!waypoints[i].allFinite()) {
      fail("waypoint " + std::to_string(i) + " must be finite, got " +
           detail::format_point(waypoints[i]));
    }
  }
  if (const std::string fault = polygon_fault(polygon); !fault.empty()) fail(fault);
  if (!(home.latitude_deg >= -90.0 && home.latitude_deg <= 90.0) ||
      !(home.longitude_deg >= -180.0 && home.longitude_deg <= 180.0) ||
      !std::isfinite(home.altitude_m)) {
    fail("home (" + detail::format_number(home.latitude_deg) + " deg, " +
         detail::format_number(home.longitude_deg) + " deg, " +
         detail::format_number(home.altitude_m) +
         " m) must have a latitude in [-90, 90], a longitude in [-180, 180] and a finite "
         "altitude");
  }
  if (!std::isfinite(speed) || !(speed > 0.0)) {
    fail("speed must be positive and finite, got " + detail::format_number(speed));
  }

  json items = json::array();
  int jump = 1;
  const auto simple_item = [&](int command, int item_frame, json params) {
    items.push_back({{"type", "SimpleItem"},
                     {"command", command},
                     {"frame", item_frame},
                     {"params", std::move(params)},
                     {"doJumpId", jump++},
                     {"autoContinue", true}});
  };
  // NAV_TAKEOFF where the vehicle stands, up to the survey's altitude, as
  // QGroundControl plans a multirotor's (launch and takeoff at one place):
  // no pitch (a fixed wing's), yaw unchanged (NaN: null).
  simple_item(kNavTakeoff, kFrameGlobalRelativeAlt,
              json::array({0, 0, 0, nullptr, home.latitude_deg, home.longitude_deg,
                           waypoints.front().z()}));
  // DO_CHANGE_SPEED: ground speed, no throttle change.
  simple_item(kDoChangeSpeed, kFrameMission,
              json::array({kSpeedTypeGround, speed, -1, 0, 0, 0, 0}));
  for (const Eigen::Vector3d& waypoint : waypoints) {
    const GeoPoint g = frame.to_geodetic(waypoint);
    // Hold 0 s, default acceptance and pass radius, yaw unchanged (NaN: null).
    simple_item(kNavWaypoint, kFrameGlobalRelativeAlt,
                json::array({0, 0, 0, nullptr, g.latitude_deg, g.longitude_deg, waypoint.z()}));
  }
  // NAV_RETURN_TO_LAUNCH: back home at the autopilot's return altitude, and
  // land; it has no parameters.
  simple_item(kNavReturnToLaunch, kFrameMission, json::array({0, 0, 0, 0, 0, 0, 0}));

  json fence = json::array();
  for (const Eigen::Vector2d& corner : polygon) {
    const GeoPoint g = frame.to_geodetic(Eigen::Vector3d(corner.x(), corner.y(), 0.0));
    fence.push_back(json::array({g.latitude_deg, g.longitude_deg}));
  }

  const json plan = {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "abt"},
      {"mission",
       {{"version", 2},
        {"firmwareType", kFirmwarePx4},
        {"vehicleType", kVehicleQuadrotor},
        {"cruiseSpeed", speed},
        {"hoverSpeed", speed},
        {"plannedHomePosition",
         json::array({home.latitude_deg, home.longitude_deg, home.altitude_m})},
        {"items", std::move(items)}}},
      {"geoFence",
       {{"version", 2},
        {"circles", json::array()},
        {"polygons",
         json::array({{{"inclusion", true}, {"version", 1}, {"polygon", std::move(fence)}}})}}},
      {"rallyPoints", {{"version", 2}, {"points", json::array()}}}};

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail("cannot be opened for writing");
  out << plan.dump(4) << '\n';
  out.close();
  if (!out) fail("could not be written");
}

std::vector<Eigen::Vector3d> read_mission_waypoints(const std::filesystem::path& path,
                                                    const LocalFrame& frame) {
  return WaypointReader(path, frame).read();
}

}  // namespace abt::sar
