#include "abt/sar/geodesy.hpp"

#include <cmath>
#include <string>
#include <string_view>

#include <GeographicLib/LocalCartesian.hpp>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

/// GeographicLib's converter lives here, so that users of the header need not
/// see GeographicLib. It is never mutated after construction, which is what
/// lets copies of a LocalFrame share one instance across threads.
struct LocalFrame::Impl {
  explicit Impl(const GeoPoint& origin)
      : projection(origin.latitude_deg, origin.longitude_deg, origin.altitude_m) {}

  GeographicLib::LocalCartesian projection;
};

namespace {

void check_finite(double value, std::string_view where, std::string_view name,
                  std::string_view unit) {
  if (!std::isfinite(value)) {
    detail::raise<InvalidArgument>(std::string(where) + " " + std::string(name) + " " +
                                   detail::format_number(value) + " " + std::string(unit) +
                                   " is not finite");
  }
}

void check_range(double value, double limit, std::string_view where, std::string_view name) {
  check_finite(value, where, name, "deg");
  if (value < -limit || value > limit) {
    detail::raise<InvalidArgument>(std::string(where) + " " + std::string(name) + " " +
                                   detail::format_number(value) + " deg is outside [" +
                                   detail::format_number(-limit) + ", " +
                                   detail::format_number(limit) + "]");
  }
}

void check_geo_point(const GeoPoint& point, std::string_view where) {
  check_range(point.latitude_deg, 90.0, where, "latitude");
  check_range(point.longitude_deg, 180.0, where, "longitude");
  check_finite(point.altitude_m, where, "altitude", "m");
}

/// Validates before the converter is built: GeographicLib would otherwise
/// accept a NaN origin and turn every later conversion into NaN silently.
const GeoPoint& checked_origin(const GeoPoint& origin) {
  check_geo_point(origin, "abt::sar::LocalFrame: origin");
  return origin;
}

}  // namespace

LocalFrame::LocalFrame(const GeoPoint& origin)
    : origin_(checked_origin(origin)), impl_(std::make_shared<const Impl>(origin_)) {}

Eigen::Vector3d LocalFrame::to_local(const GeoPoint& point) const {
  check_geo_point(point, "abt::sar::LocalFrame::to_local: point");
  Eigen::Vector3d local;
  impl_->projection.Forward(point.latitude_deg, point.longitude_deg, point.altitude_m, local.x(),
                            local.y(), local.z());
  return local;
}

GeoPoint LocalFrame::to_geodetic(const Eigen::Vector3d& local) const {
  constexpr std::string_view where = "abt::sar::LocalFrame::to_geodetic: local";
  check_finite(local.x(), where, "x", "m");
  check_finite(local.y(), where, "y", "m");
  check_finite(local.z(), where, "z", "m");
  GeoPoint point;
  impl_->projection.Reverse(local.x(), local.y(), local.z(), point.latitude_deg,
                            point.longitude_deg, point.altitude_m);
  return point;
}

}  // namespace abt::sar
