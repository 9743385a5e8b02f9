#pragma once
/// Detection confidence: what the detector measures (the paper's Eq.
/// det-conf) and what the planner's model predicts (Eq. zeta).
///
/// Eq. zeta as printed, o = (1 - zeta_min)(d - z_min + zeta_min)/(z_max - z_min),
/// grows with the UAV-victim distance d, while the paper's text, its data
/// (RGB: 19.51 % at 16 m rising to 90.0 % at 10 m; thermal: 31.75 % to
/// 83.33 %) and its reward (which pays for descending to confirm) all say that
/// confidence grows as the UAV gets closer. Both readings are here; the
/// default is the decreasing one,
///     o = zeta_min + (1 - zeta_min)(z_max - d)/(z_max - z_min),
/// clamped to [zeta_min, 1]: zeta_min at z_max, 1 at z_min. See docs/SAR.md.
///
/// This project's third form replaces Eq. zeta with a curve by height: what
/// the detector in use gives over a victim in view (a detector profile's
/// `planner_confidence`, which the `revised` preset hands to the model).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

enum class ConfidenceReading {
  decreasing,  ///< falls with distance (the default; matches the text and data)
  literal,     ///< Eq. zeta exactly as printed (grows with distance)
};

/// Parses "decreasing" or "literal"; throws abt::InvalidArgument naming
/// `where` and the value otherwise.
[[nodiscard]] inline ConfidenceReading parse_confidence_reading(std::string_view text,
                                                                std::string_view where) {
  if (text == "decreasing") return ConfidenceReading::decreasing;
  if (text == "literal") return ConfidenceReading::literal;
  detail::raise<InvalidArgument>(std::string(where) + ": unknown confidence reading '" +
                                 std::string(text) + "' (known: decreasing, literal)");
}

[[nodiscard]] constexpr std::string_view to_string(ConfidenceReading reading) {
  return reading == ConfidenceReading::literal ? "literal" : "decreasing";
}

/// A piecewise-linear function of the height: (height m, value) points in
/// increasing height, clamped at both ends. An empty curve is 0.
struct HeightCurve {
  std::vector<std::pair<double, double>> points;

  [[nodiscard]] double operator()(double height) const {
    if (points.empty()) return 0.0;
    if (!(height > points.front().first)) return points.front().second;
    if (!(height < points.back().first)) return points.back().second;
    const auto upper = std::upper_bound(
        points.begin(), points.end(), height,
        [](double h, const std::pair<double, double>& point) { return h < point.first; });
    const auto& [h1, v1] = *upper;
    const auto& [h0, v0] = *(upper - 1);
    return v0 + (v1 - v0) * (height - h0) / (h1 - h0);
  }
};

/// The modelled confidence: Eq. zeta, or a curve by height.
struct ConfidenceModel {
  double zeta_min = 0.10;  ///< minimum accepted detection confidence
  double z_min = 5.25;     ///< minimum flying altitude (m)
  double z_max = 16.0;     ///< maximum flying altitude (m)
  ConfidenceReading reading = ConfidenceReading::decreasing;
  /// With points, the confidence predicted over a victim in view at the
  /// UAV's height above it, in place of Eq. zeta (whose reading is then
  /// unused): the horizontal offset matters only through whether the victim
  /// is in view, which a detection needs anyway. Empty: Eq. zeta.
  HeightCurve by_height;

  /// The predicted confidence of a victim `horizontal` metres (Manhattan)
  /// from below the UAV, `height` metres beneath it: Eq. zeta of the
  /// Manhattan distance `horizontal + height`, or the curve at `height`.
  [[nodiscard]] double predict(double horizontal, double height) const {
    return by_height.points.empty() ? (*this)(horizontal + height) : by_height(height);
  }

  /// The predicted confidence at UAV-victim Manhattan distance `distance`
  /// (m), in [0, 1]. The literal reading is clamped to [0, 1] too (it exceeds
  /// 1 beyond about 17 m).
  [[nodiscard]] double operator()(double distance) const {
    const double span = z_max - z_min;
    if (reading == ConfidenceReading::literal) {
      return std::clamp((1.0 - zeta_min) * (distance - z_min + zeta_min) / span, 0.0, 1.0);
    }
    return std::clamp(zeta_min + (1.0 - zeta_min) * (z_max - distance) / span, zeta_min, 1.0);
  }

  /// Throws abt::InvalidArgument naming the field (after `where`) unless
  /// zeta_min is in [0, 1) and 0 <= z_min < z_max, all finite, and the
  /// curve's heights are finite, non-negative and increasing, its values in
  /// [0, 1].
  void validate(std::string_view where = "confidence") const {
    const std::string at(where);
    for (std::size_t i = 0; i < by_height.points.size(); ++i) {
      const auto [height, value] = by_height.points[i];
      const std::string point = at + ".by_height[" + std::to_string(i) + "]: ";
      if (!(std::isfinite(height) && height >= 0.0) ||
          (i > 0 && !(height > by_height.points[i - 1].first))) {
        detail::raise<InvalidArgument>(point + "heights must be finite, non-negative and "
                                               "increasing, got " +
                                       detail::format_number(height));
      }
      if (!(value >= 0.0 && value <= 1.0)) {
        detail::raise<InvalidArgument>(point + "the confidence must be in [0, 1], got " +
                                       detail::format_number(value));
      }
    }
    if (!(std::isfinite(zeta_min) && zeta_min >= 0.0 && zeta_min < 1.0)) {
      detail::raise<InvalidArgument>(at + ".zeta_min: must be in [0, 1), got " +
                                     detail::format_number(zeta_min));
    }
    if (!(std::isfinite(z_min) && std::isfinite(z_max) && z_min >= 0.0 && z_min < z_max)) {
      detail::raise<InvalidArgument>(at + ": needs 0 <= z_min < z_max, got z_min " +
                                     detail::format_number(z_min) + ", z_max " +
                                     detail::format_number(z_max));
    }
  }
};

/// Eq. det-conf: the share of the `frames` processed between two observation
/// calls that held a positive detection. Throws abt::InvalidArgument when
/// `frames` is 0 or `positives` > `frames`.
[[nodiscard]] inline double measured_confidence(std::size_t positives, std::size_t frames) {
  if (frames == 0) {
    detail::raise<InvalidArgument>("measured_confidence: no frames were processed");
  }
  if (positives > frames) {
    detail::raise<InvalidArgument>("measured_confidence: " + std::to_string(positives) +
                                   " positive frames out of " + std::to_string(frames));
  }
  return static_cast<double>(positives) / static_cast<double>(frames);
}

}  // namespace abt::sar
