#include "abt/sar/flight/preset.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

namespace {

// The revised preset's inspection prior (m, sd per axis). The first frame's
// detection lay 0.60 m (east) and 0.68 m (north) from the victim, sd over
// 199 inspections of hybrid runs at the L-field's sites (2026-12-24,
// docs/SAR.md); a metre covers that with room for a worse GNSS.
constexpr double kInspectionSpread = 1.0;

// The revised preset's least clearance from obstacles (m) beyond the UAV's
// radius: the shipped scenarios' GNSS error is 0.6 m sd per axis, so a
// reported position lies within 1 m of the truth towards an obstacle in 95 %
// of the steps; the autopilot's lag adds to it.
constexpr double kClearance = 1.0;

}  // namespace

std::string_view to_string(PlannerPreset preset) {
  return preset == PlannerPreset::paper ? "paper" : "revised";
}

PlannerPreset parse_planner_preset(std::string_view text, std::string_view where) {
  if (text == "paper") return PlannerPreset::paper;
  if (text == "revised") return PlannerPreset::revised;
  const std::string prefix = where.empty() ? "" : std::string(where) + ": ";
  detail::raise<InvalidArgument>(prefix + "unknown planner preset '" + std::string(text) +
                                 "' (known: revised, paper)");
}

SearchSettings preset_settings(const Scenario& scenario, const DetectorProfile& detector,
                               PlannerPreset preset) {
  const SearchSettings& settings = scenario.settings;
  SearchSettings out = settings;
  if (preset == PlannerPreset::paper) return out;
  if (!(detector.confirmation_threshold > settings.zeta_min)) {
    detail::raise<InvalidArgument>(
        "detector " + detector.name + ": confirmation_threshold (" +
        detail::format_number(detector.confirmation_threshold) +
        ") must be above the planner's zeta_min (" + detail::format_number(settings.zeta_min) +
        "), the least share of frames that is a detection at all");
  }
  out.threshold = detector.confirmation_threshold;
  // Algorithm 1 pays at most 2 r_dtc a step over a detected victim (r_dtc
  // and its lowness term); hovering until t_max is worth at most that times
  // the discounted number of steps, 1 / (1 - gamma) for any horizon.
  RewardConstants& k = out.reward;
  const double steps = std::ceil(out.max_time / out.time_step);
  const double horizon = out.discount < 1.0 ? 1.0 / (1.0 - out.discount) : steps;
  k.confirmation = std::max(k.confirmation, 2.0 * std::abs(k.detection) * horizon);
  out.sweep_step = scenario.survey.speed * out.time_step;
  out.confidence_in_view = true;
  out.offboard_inspections = true;
  out.inspect_from_above = true;
  out.inspection_spread = kInspectionSpread;
  out.clearance = std::max(out.clearance, kClearance);
  out.miss_probability = detector.miss_probability;
  out.confidence_by_height = detector.planner_confidence;
  return out;
}

PlannerBudget preset_budget(PlannerBudget budget, PlannerPreset preset) {
  budget.paired_root = preset == PlannerPreset::revised;
  return budget;
}

}  // namespace abt::sar
