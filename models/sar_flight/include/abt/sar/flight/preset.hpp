#pragma once
/// Planner presets: the paper's configuration, and this project's revision of
/// it where the paper's falls short in the mission simulator (docs/SAR.md,
/// "Presets", has the measurements behind each change).
///
/// - `paper`: the planner's settings exactly as the scenario gives them (the
///   shipped field trial gives Sandino et al.'s Tab. initial_conds and
///   reward_vars), so that the paper's tables can be reproduced;
/// - `revised` (the default): the same, with eleven changes:
///   - the confirmation threshold zeta is the detector's own
///     (`DetectorProfile::confirmation_threshold`): the share of a step's
///     frames that its payload delivers over a victim in view in the
///     trials' strongest wind, where the paper's 0.85 is out of reach;
///   - the confirmation bonus r_conf is raised to at least 2 r_dtc / (1 -
///     gamma), the most that hovering over a detected victim can ever earn
///     under Algorithm 1, so that confirming is never worth less than
///     hovering short of the threshold (with the paper's 50, hovering low is
///     worth about ten times more);
///   - in offboard mode the planner may also fly the survey on (the `sweep`
///     action, `sweep_step` = the survey's speed times time_step metres of
///     its lawnmower a step), and values a victim ahead on it by the steps
///     the sweep takes to see it: the paper's seven moves alone, valued by a
///     straight flight to each possible victim, draw the UAV to the middle
///     of the belief and leave the area's edges unsearched;
///   - a step's measured confidence is the share of the frames that had the
///     detected victim in view (`confidence_in_view`; of at least a quarter
///     of the step's frames), so that a victim passed at survey speed,
///     under the camera for part of a step, is not lost below zeta_min
///     among frames that never looked at it;
///   - the planner's model misses a victim under the camera with the
///     detector's own chance (`DetectorProfile::miss_probability`), so that
///     one step without a detection does not rule out every place the
///     camera saw;
///   - the planner's model predicts the confidence its payload gives over
///     a victim, by height (`DetectorProfile::planner_confidence`, measured
///     by `sar-mission evaluate`), in place of Eq. zeta, which gives
///     zeta_min at 16 m where the RGB detector gives 0.31, and reaches the
///     RGB threshold at 10 m only exactly above the victim (any offset
///     needs a step lower), where the detector gives 0.65;
///   - offboard mode hands a detection to an inspection as hybrid mode does
///     (`offboard_inspections`) and searches on after a discarded one;
///   - an inspection flies over its detection during the boot hold
///     (`inspect_from_above`): the first frame to see a victim sees it at
///     the footprint's leading edge, and from there the planner's first
///     move was to centre over it;
///   - an inspection's prior is normal about the detection, 1 m sd per
///     axis (`inspection_spread`), where the paper's spreads the victim
///     over the whole footprint (7 x 5 m at 16 m) and the planner spent
///     steps looking for a victim the detection had already placed;
///   - the planner's model keeps at least 1 m of clearance from obstacles
///     beyond the UAV's radius (`SearchSettings::clearance`), for the GNSS
///     error between where the UAV reports itself and where it is;
///   - the solver pairs its root episodes (`PlannerBudget::paired_root`,
///     set by preset_budget below): every action's k-th episode starts from
///     the same particle with the same random draws, so that a detour off
///     the sweep is not chosen for the particles it happened to draw; with
///     the pairing the sweep is the default the planner keeps unless a
///     move beats it by `PlannerBudget::default_margin` standard errors
///     (the paper's preset, unpaired, takes the highest mean).

#include <cstdint>
#include <string_view>

#include "abt/sar/flight/detection.hpp"
#include "abt/sar/flight/flight.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::sar {

enum class PlannerPreset : std::uint8_t { paper, revised };

[[nodiscard]] std::string_view to_string(PlannerPreset preset);

/// "paper" or "revised"; throws abt::InvalidArgument naming `where` (when
/// not empty) and the value otherwise.
[[nodiscard]] PlannerPreset parse_planner_preset(std::string_view text, std::string_view where);

/// The planner's settings under `preset` for the payload of `detector`,
/// from the scenario's planner settings and survey speed (see above).
/// Throws abt::InvalidArgument
/// when the revised preset meets a detector whose confirmation threshold is
/// not above the planner's zeta_min.
[[nodiscard]] SearchSettings preset_settings(const Scenario& scenario,
                                             const DetectorProfile& detector, PlannerPreset preset);

/// `budget` with the solver's side of `preset`: paired root episodes under
/// the revised preset, none under the paper's (whose solver drew every
/// episode's particle afresh).
[[nodiscard]] PlannerBudget preset_budget(PlannerBudget budget, PlannerPreset preset);

}  // namespace abt::sar
