#pragma once
/// The planner's reward: the paper's Algorithm 1 (reward_fx) with the values
/// of its Tab. reward_vars as defaults. Safety first (crash, leaving the
/// flying limits), then detection (reward for being low over a detected
/// victim, a bonus for confirming it), else exploration (costs for being low,
/// far from the victim, and over ground already seen).

#include <cmath>
#include <string>
#include <string_view>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

/// Tab. reward_vars. Every value may be changed; `validate` only asks that
/// they are finite.
struct RewardConstants {
  double crash = -50.0;          ///< r_crash
  double out_of_region = -25.0;  ///< r_out
  double detection = 25.0;       ///< r_dtc
  double confirmation = 50.0;    ///< r_conf
  double action = -2.5;          ///< r_action
  double overlap = -5.0;         ///< r_fov

  /// Throws abt::InvalidArgument naming the field (after `where`) for a
  /// non-finite value.
  void validate(std::string_view where = "reward") const {
    const auto check = [&](double value, const char* field) {
      if (!std::isfinite(value)) {
        detail::raise<InvalidArgument>(std::string(where) + "." + field + ": must be finite, got " +
                                       detail::format_number(value));
      }
    };
    check(crash, "crash");
    check(out_of_region, "out_of_region");
    check(detection, "detection");
    check(confirmation, "confirmation");
    check(action, "action");
    check(overlap, "overlap");
  }
};

/// What Algorithm 1 reads of the state after an action.
struct RewardInputs {
  bool crashed = false;        ///< f_crash
  bool out_of_region = false;  ///< f_roi
  bool detected = false;       ///< f_dct
  double altitude = 0.0;       ///< z_u
  double z_min = 0.0;
  double z_max = 1.0;
  double confidence = 0.0;  ///< c_v
  double threshold = 1.0;   ///< zeta
  bool action_is_down = false;
  double victim_distance = 0.0;  ///< d_v: Manhattan (x, y) from the UAV to the victim
  double survey_span = 1.0;      ///< d_w: Manhattan distance between the area's max and min corners
  double overlap = 0.0;          ///< eps in [0, 1]
};

/// Algorithm 1, line by line (the line numbers are the paper's).
[[nodiscard]] inline double reward(const RewardConstants& k, const RewardInputs& in) {
  // 1 - (z_u - z_min)/(z_max - z_min): 1 at the lowest allowed altitude, 0 at the highest.
  const double lowness = 1.0 - (in.altitude - in.z_min) / (in.z_max - in.z_min);
  if (in.crashed) return k.crash;                // 3
  if (in.out_of_region) return k.out_of_region;  // 5
  if (in.detected) {
    double r = k.detection;                                                       // 7
    r += k.detection * lowness;                                                   // 8
    if (in.confidence >= in.threshold && in.action_is_down) r += k.confirmation;  // 9-10
    return r;
  }
  double r = k.action;                                                                  // 12
  r -= k.detection * lowness;                                                           // 13
  r -= k.detection * (1.0 - std::pow(0.5, 4.0 * in.victim_distance / in.survey_span));  // 14
  r += k.overlap * in.overlap;                                                          // 15
  return r;
}

}  // namespace abt::sar
