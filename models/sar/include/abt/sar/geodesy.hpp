#pragma once
/// WGS84 latitude, longitude and altitude to a local East-North-Up frame and
/// back. The survey's local frame is anchored at its bottom-left corner, so
/// that the planner works in metres with the area in the positive quadrant.
/// The conversion is GeographicLib's `LocalCartesian` (exact on the
/// ellipsoid), kept out of this header.

#include <memory>

#include <Eigen/Core>

namespace abt::sar {

/// A WGS84 position: degrees, and metres above the ellipsoid.
struct GeoPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;

  friend bool operator==(const GeoPoint&, const GeoPoint&) = default;
};

/// A local ENU frame: x east, y north, z up, in metres from `origin`.
/// Copies share one immutable converter; a frame is cheap to copy.
class LocalFrame {
 public:
  /// Throws abt::InvalidArgument for a non-finite value, a latitude outside
  /// [-90, 90] or a longitude outside [-180, 180].
  explicit LocalFrame(const GeoPoint& origin);

  [[nodiscard]] const GeoPoint& origin() const { return origin_; }

  /// The local position of `point`. Throws abt::InvalidArgument as the
  /// constructor does.
  [[nodiscard]] Eigen::Vector3d to_local(const GeoPoint& point) const;

  /// The WGS84 position of a local point. Throws abt::InvalidArgument for a
  /// non-finite coordinate.
  [[nodiscard]] GeoPoint to_geodetic(const Eigen::Vector3d& local) const;

 private:
  struct Impl;
  GeoPoint origin_;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace abt::sar
