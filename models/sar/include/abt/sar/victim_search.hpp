#pragma once
/// The paper's planner model as an abt model: a UAV searches a survey area for
/// one static victim with a downward camera, and is rewarded for finding it,
/// descending over it until the modelled detection confidence reaches the
/// threshold, and confirming it (Sandino et al. 2022, Sec. Planner Design).
///
/// The hidden part of the state is the victim: where it is, and (for
/// inspections of a detection that may be false) whether it is there at all.
/// The belief over it is the solver's particle set; an observation without a
/// detection removes the particles under the footprint, so the belief itself
/// records where the camera has looked, and the distance term of the reward
/// draws the UAV towards where the victim may still be.
///
/// What the paper leaves open and how it is read here (docs/SAR.md has the
/// full list):
/// - the reward is Algorithm 1 evaluated on the state after the action;
/// - a horizontal move whose setpoint leaves the survey polygon, or a climb at
///   an altitude limit, is refused by the geofence: the UAV holds its position
///   and the step is flagged out of region (r_out); a climb that would cross a
///   limit stops at it (so that z_min = 5.25 m is reachable in 2 m steps);
/// - a crash (an obstacle within the UAV's radius of the path flown) ends the
///   episode; so does c_v >= zeta, t >= t_max, or a seen map that already
///   covers the whole area (when the model misses nothing:
///   SearchSettings::coverage_ends_search);
/// - eps is measured on the footprint map the model is given (what the real
///   camera has seen before planning); the mission layer keeps that map;
/// - the obstacle flag says whether repeating the action would hit an
///   obstacle: the obstacle "ahead" in the direction of travel;
/// - with a survey path (SearchProblem::sweep, this project's addition), the
///   `sweep` action flies it on, the heuristic values a victim ahead on it by
///   the sweeps it takes to see it, and Algorithm 1's distance cost (line
///   14) is not paid: averaged over a belief spread across the area it draws
///   the UAV off the path to the belief's middle;
/// - the model changes (abt/change.hpp) as the mission learns: an obstacle
///   found (`ObstacleFound`), ground the camera has seen (`GroundSeen`); see
///   docs/SAR.md, "Model changes", for what each flags and why.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "abt/change.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"
#include "abt/sar/camera.hpp"
#include "abt/sar/confidence.hpp"
#include "abt/sar/footprint_map.hpp"
#include "abt/sar/occupancy.hpp"
#include "abt/sar/reward.hpp"

namespace abt::sar {

/// The seven position commands of Sec. Actions, and a macro-action of this
/// project's. Forward is the UAV's body +y (north at yaw 0), right is body +x.
/// `sweep` flies the next `sweep_step` metres of the problem's survey path at
/// z_max (SearchProblem::sweep); a model has it only when it has a path.
enum class Move : std::uint8_t { forward, backward, left, right, up, down, hover, sweep };

/// The paper's seven actions.
inline constexpr std::array<Move, 7> kMoves = {
    Move::forward, Move::backward, Move::left, Move::right, Move::up, Move::down, Move::hover};

/// The seven and the sweep, for a model with a survey path.
inline constexpr std::array<Move, 8> kMovesWithSweep = {
    Move::forward, Move::backward, Move::left,  Move::right,
    Move::up,      Move::down,     Move::hover, Move::sweep};

[[nodiscard]] constexpr std::string_view to_string(Move move) {
  constexpr std::array<std::string_view, 8> names = {"forward", "backward", "left",  "right",
                                                     "up",      "down",     "hover", "sweep"};
  return names[static_cast<std::size_t>(move)];
}

/// s = (p_u, f_crash, f_roi, f_dct, p_v, c_v) plus the elapsed time and
/// whether the victim is there at all.
struct SearchState {
  double x = 0.0;  ///< p_u, local frame (m); z is the height above ground
  double y = 0.0;
  double z = 0.0;
  double victim_x = 0.0;  ///< p_v (m); meaningful when victim_present
  double victim_y = 0.0;
  double confidence = 0.0;     ///< c_v: modelled confidence of the current detection, 0 without one
  std::int32_t steps = 0;      ///< planner steps since the mission started (t = steps * time_step)
  double sweep_at = 0.0;       ///< metres of the survey path flown by sweep actions
  bool crashed = false;        ///< f_crash
  bool out_of_region = false;  ///< f_roi: the last move was refused by the geofence
  bool detected = false;       ///< f_dct: the victim is inside the footprint
  bool victim_present = true;  ///< false: the detection being inspected was false

  friend bool operator==(const SearchState&, const SearchState&) = default;
};

/// o = (o_pu, o_dtc, o_pv, o_zeta, o_obs).
struct SearchObservation {
  double x = 0.0;  ///< o_pu: the autopilot's position estimate (m)
  double y = 0.0;
  double z = 0.0;
  bool detected = false;  ///< o_dtc
  double victim_x = 0.0;  ///< o_pv: the victim's estimated position; 0 without a detection
  double victim_y = 0.0;
  double confidence = 0.0;      ///< o_zeta in [0, 1]; 0 without a detection
  bool obstacle_ahead = false;  ///< o_obs

  friend bool operator==(const SearchObservation&, const SearchObservation&) = default;
};

/// The observation with its continuous parts bucketed: two observations with
/// equal keys share a belief node.
struct SearchObservationKey {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
  std::int32_t victim_x = 0;
  std::int32_t victim_y = 0;
  std::int32_t confidence = 0;
  bool detected = false;
  bool obstacle_ahead = false;

  friend bool operator==(const SearchObservationKey&, const SearchObservationKey&) = default;
};

/// The planner's constants (Tab. initial_conds) and this model's own knobs.
struct SearchSettings {
  double z_min = 5.25;          ///< minimum altitude (m)
  double z_max = 16.0;          ///< maximum altitude (m)
  double climb_step = 2.0;      ///< delta_z (m)
  double overlap = 0.4;         ///< lambda: frame overlap of a horizontal step, in [0, 1)
  double threshold = 0.85;      ///< zeta: confirmation confidence
  double discount = 0.95;       ///< gamma
  double time_step = 4.0;       ///< Delta t (s)
  double max_time = 600.0;      ///< t_max (s)
  double yaw = 0.0;             ///< UAV yaw (rad, counter-clockwise; constant: no heading actions)
  double uav_radius = 0.35;     ///< collision radius (m): half the X500's 0.41 m frame plus margin
  /// The margin (m) the planner's model keeps from obstacles beyond
  /// uav_radius: a move that brings an obstacle within uav_radius +
  /// clearance is a crash in the model, unless it starts that close already
  /// (then uav_radius alone, so that the way out is not a crash too). The
  /// simulated vehicle crashes at uav_radius. 0 (the paper's): none.
  double clearance = 0.0;
  double position_noise = 0.1;  ///< sd of the executed move, per axis (m)
  double victim_position_noise = 0.5;  ///< sd of the victim position estimate, per axis (m)
  double confidence_noise = 0.1;       ///< sd of o_zeta in observation_likelihood
  double position_bucket = 2.0;        ///< observation key: UAV position cell (m)
  double victim_bucket = 2.0;          ///< observation key: victim position cell (m)
  double confidence_bucket = 0.1;      ///< observation key: confidence bin
  /// Metres of the survey path one sweep action flies (needed, > 0, when the
  /// problem has a path; the revised preset: the survey speed times
  /// time_step).
  double sweep_step = 0.0;
  /// The chance that a step with the victim under the camera reports no
  /// detection, in [0, 1). 0 (the paper's model): one step without a
  /// detection rules out every place the camera saw, and a seen map that
  /// covers the area ends the search; above 0 the victim may still be where
  /// the camera looked, and the search goes on.
  double miss_probability = 0.0;
  ConfidenceReading confidence_reading = ConfidenceReading::decreasing;
  /// The modelled confidence by height (ConfidenceModel::by_height), in
  /// place of Eq. zeta when it has points; empty (the paper's): Eq. zeta.
  HeightCurve confidence_by_height;
  double zeta_min = 0.10;  ///< minimum detection confidence
  /// What the measured confidence of a step is a share of: false (the
  /// paper's Eq. det-conf), all the step's frames; true, the frames that had
  /// the detected victim in view (the positive ones and those whose
  /// footprint held the estimate), and of at least a quarter of the step's
  /// frames (ObservationServer::kLeastInView). The two agree while the UAV
  /// holds still;
  /// on a move, a victim under the camera for a third of the step is
  /// measured by those frames, not diluted by the two thirds that never
  /// looked at it.
  bool confidence_in_view = false;
  /// Offboard mode (the mission layer's, not the model's): a detection is
  /// inspected as hybrid mode inspects one (a planner started on the
  /// footprint around it, which may discard it), and the search resumes
  /// after a discarded one; a later detection near it is no news. false (the
  /// paper's): the offboard planner alone follows every detection up.
  bool offboard_inspections = false;
  /// An inspection (the mission layer's, not the model's): during the boot
  /// hold the UAV flies over the detection at its altitude, where the
  /// detection found the victim at the footprint's edge, and the planner
  /// starts from there. false (the paper's): it holds where it was.
  bool inspect_from_above = false;
  /// An inspection's prior (the mission layer's, not the model's): 0 (the
  /// paper's), the victim uniform over the camera's footprint about the
  /// detection; above 0, normal about the detection with this sd per axis
  /// (m; VictimPrior::Kind::detection). A detection places the victim far
  /// better than a footprint does: over the whole footprint the planner
  /// spends steps looking for a victim the detection already placed.
  double inspection_spread = 0.0;
  RewardConstants reward;

  /// Throws abt::InvalidArgument naming the field after `where` for any
  /// non-finite or out-of-range value (z_min >= z_max, overlap outside
  /// [0, 1), a discount outside (0, 1], a non-positive step, bucket or time).
  void validate(std::string_view where = "settings") const;

  /// Whether a seen map that covers the whole area ends the search (every
  /// state terminal): only when the camera misses nothing.
  [[nodiscard]] bool coverage_ends_search() const { return miss_probability == 0.0; }

  [[nodiscard]] ConfidenceModel confidence_model() const {
    return {zeta_min, z_min, z_max, confidence_reading, confidence_by_height};
  }
};

/// The initial belief over the victim.
struct VictimPrior {
  enum class Kind : std::uint8_t {
    area,       ///< uniform over the survey polygon where the camera has not looked
                ///< (offboard mode); ground the seen map marks counts with the
                ///< miss probability (not at all under the paper's model)
    footprint,  ///< uniform over one camera footprint (hybrid mode's inspection)
    detection,  ///< normal about a detection's ground point (an inspection under
                ///< the revised preset: SearchSettings::inspection_spread)
  };
  Kind kind = Kind::area;
  /// For `footprint`: the UAV position whose footprint bounds the victim.
  Eigen::Vector3d footprint_at = Eigen::Vector3d::Zero();
  /// For `detection`: the detection's ground point, and the victim's sd
  /// about it per axis (m, positive).
  Eigen::Vector2d detection = Eigen::Vector2d::Zero();
  double detection_sd = 1.0;
  /// The prior probability that there is no victim at all (a false detection).
  double absent_probability = 0.0;
};

/// Everything the model is built from.
struct SearchProblem {
  std::vector<Eigen::Vector2d> area;  ///< the survey polygon, local frame (m)
  Camera camera = Camera::rgb();
  SearchSettings settings;
  OccupancyMap occupancy;
  /// Where the camera has looked before planning; null: nothing seen yet.
  std::shared_ptr<const FootprintMap> seen;
  VictimPrior prior;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< the UAV when planning starts
  std::int32_t start_steps = 0;                     ///< planner steps already flown
  /// The survey path of the sweep action (local, m), flown at z_max from its
  /// first point; empty: no sweep action (the paper's seven moves). At least
  /// two points, each inside the survey polygon.
  std::vector<Eigen::Vector2d> sweep;
};

/// A model change: an obstacle the UAV has found. Every voxel the box reaches
/// into becomes occupied (`OccupancyMap::box_voxels`, at the map's
/// resolution); the box must come within the UAV's radius of the survey
/// area's bounding box (horizontally; any height).
struct ObstacleFound {
  Box box;
};

/// A model change: ground the camera has seen. The cells of `footprint` are
/// marked on the seen map (`FootprintMap::mark_seen`), which changes eps in
/// the reward and, once the map covers the whole area, ends every episode
/// (when the model misses nothing).
/// `VictimSearchModel::footprint_at` or `project_footprint` make one; it must
/// cover at least one cell of the area.
struct GroundSeen {
  Footprint footprint;
};

/// `VictimSearchModel::Change`.
using SearchChange = std::variant<ObstacleFound, GroundSeen>;

class VictimSearchModel {
 public:
  using State = SearchState;
  using Action = Move;
  using Observation = SearchObservation;
  using Change = SearchChange;

  /// Validates the problem (camera, settings, prior, start inside the area
  /// and the altitude limits) and throws abt::InvalidArgument naming the bad
  /// value. A null `seen` map becomes an empty one at 0.5 m cells. The model
  /// reads the seen map it is given and never writes it (a change marks a
  /// copy), but whoever holds it writable may: what the model then reads
  /// moves under it, and area_explored() stays as it was.
  explicit VictimSearchModel(SearchProblem problem);

  // ---- the core concept ----
  [[nodiscard]] double discount() const { return problem_.settings.discount; }
  [[nodiscard]] State sample_initial_state(Rng& rng) const;
  [[nodiscard]] bool is_terminal(const State& s) const;
  /// kMoves, or kMovesWithSweep when the problem has a survey path.
  [[nodiscard]] std::span<const Move> actions(const State&) const {
    if (sweep_length_.empty()) return kMoves;
    return kMovesWithSweep;
  }
  /// The survey's next stretch, while the problem has a survey path that s
  /// has not flown to its end and nothing is detected: the planner leaves
  /// the survey only where its search shows a detour to be better
  /// (SolverOptions::default_margin; docs/SAR.md, "The survey as the
  /// default"). Nothing otherwise.
  [[nodiscard]] std::optional<Move> default_action(const State& s) const {
    if (sweep_length_.empty() || s.detected || s.sweep_at >= sweep_length_.back()) {
      return std::nullopt;
    }
    return Move::sweep;
  }
  /// {next_state, observe, reward}, draw for draw.
  [[nodiscard]] Step<State, Observation> step(const State& s, Move a, Rng& rng) const;

  // ---- the split dynamics (abt/change.hpp): step is their composition ----
  /// The setpoint of `a` (held by the geofence; for a sweep, the survey
  /// path's point sweep_step further on, at z_max), Gaussian position noise
  /// (three draws when position_noise > 0), the crash test along the path
  /// flown, the detection test at the new position (for a sweep, anywhere
  /// along the way: the footprints the camera passed over).
  [[nodiscard]] State next_state(const State& s, Move a, Rng& rng) const;
  /// The position, the detection (two draws for the victim estimate when
  /// `next` has one) and the obstacle flag.
  [[nodiscard]] Observation observe(const State& next, Move a, Rng& rng) const;
  /// Algorithm 1 on `next`; eps is the seen share of next's footprint.
  [[nodiscard]] double reward(const State& s, Move a, const State& next) const;

  // ---- model changes (abt/change.hpp; docs/SAR.md, "Model changes") ----
  /// Adds the obstacle to the occupancy map, or marks the ground as seen (and
  /// updates area_explored()). Maps shared with copies of the model are never
  /// written: the model swaps in a changed copy. Throws abt::InvalidArgument
  /// naming the value (a non-finite corner, min > max, a box outside the map's
  /// range or away from the area, a footprint that misses the area) and then
  /// leaves the model as it was.
  void apply_change(const Change& change);
  /// What an applied change does to `s`, by conservative box-distance tests
  /// (no allocation; a few dozen flops):
  /// - an obstacle: `deleted` if s is not crashed and its UAV is within
  ///   uav_radius of the new voxels; `observation` if s is not crashed and
  ///   some action's full displacement from it comes within uav_radius +
  ///   clearance (the obstacle flag of an arrival in s); `transition |
  ///   reward` if s is not terminal and some action's path from it, widened
  ///   by 8 sd of the position noise, comes within uav_radius + clearance (a
  ///   crash, paid r_crash);
  /// - ground seen: for a state not terminal by its own flags and time,
  ///   `transition | heuristic` if the seen map now covers the area (the state
  ///   is terminal now), else `reward` if some action's next footprint (one
  ///   move, 8 sd of noise, a climb step) can cover a cell centre within a
  ///   cell of the change's footprint (eps may differ).
  /// A box that box_voxels() refuses throws as apply_change() does.
  [[nodiscard]] Affected affected(const Change& change, const State& s) const;
  /// Where a state inside an obstacle goes: the nearest position clear of
  /// every obstacle (by uav_radius), searched straight up and down within the
  /// altitude limits and then sideways at its altitude inside the area, on
  /// the occupancy map's resolution; the victim and time are kept and the
  /// detection is recomputed. A state already clear is returned as it is; a
  /// state with nowhere clear to go is returned crashed. Draws nothing.
  [[nodiscard]] State relocate(const State& s, Rng& rng) const;

  // ---- optional capabilities ----
  /// An optimistic value that knows where the victim is: fly straight at the
  /// top altitude until it is under the camera, paying the action and
  /// distance costs, then the best of descending k climb steps and hovering
  /// there (collecting r_dtc) or descending until confirmation; with no
  /// victim, the action cost until t_max. With a survey path, a victim that
  /// lies ahead on it is reached by sweeping on instead (the steps until the
  /// footprint at z_max over the path holds it). Obstacles and overlap are
  /// ignored. See docs/SAR.md.
  [[nodiscard]] double heuristic_value(const State& s) const;
  [[nodiscard]] SearchObservationKey observation_key(const Observation& o) const;
  [[nodiscard]] RewardRange reward_range() const;
  /// p(o | a, s'): Gaussian in the position estimate, the victim estimate and
  /// the confidence; 0 when the detection or obstacle flags disagree.
  [[nodiscard]] double observation_likelihood(const State& next, Move a,
                                              const Observation& o) const;
  /// States that agree with `o`: the UAV at the reported position, and the
  /// victim at the reported estimate (a detection); without a detection, a
  /// victim where the camera did not look on the way (where it did, kept
  /// with the miss probability), or absent: under the area prior drawn
  /// afresh from what the seen map leaves of it, under the others taken
  /// from a state of `previous` (from the prior when `previous` is empty).
  [[nodiscard]] std::vector<State> generate_particles(std::span<const State> previous, Move a,
                                                      const Observation& o, std::size_t count,
                                                      Rng& rng) const;

  // ---- the model's geometry, for the mission layer, tests and pictures ----
  [[nodiscard]] const SearchProblem& problem() const { return problem_; }
  [[nodiscard]] const SearchSettings& settings() const { return problem_.settings; }
  /// The setpoint change of `a` at altitude z: delta = l_FOV (1 - lambda)
  /// along the footprint's extent in the direction of motion (Eq. delta-pos),
  /// climb_step vertically, rotated by the yaw into the local frame.
  [[nodiscard]] Eigen::Vector3d displacement(Move a, double z) const;
  /// Where `a` sends a UAV at `uav`: a climb that would cross an altitude
  /// limit stops at the limit; a climb at the limit, or a horizontal move
  /// whose setpoint leaves the survey polygon, is refused by the geofence and
  /// gives NaN (the step then holds the UAV and flags it out of region).
  /// A sweep's setpoint depends on how far the path has been flown: NaN here,
  /// see sweep_move().
  [[nodiscard]] Eigen::Vector3d setpoint(const Eigen::Vector3d& uav, Move a) const;
  /// Where a sweep goes from `uav` after `sweep_at` metres of the path.
  struct SweepMove {
    Eigen::Vector3d setpoint;  ///< at z_max
    double sweep_at = 0.0;     ///< the path flown after it
  };
  /// A UAV within half a sweep_step of the path's point at `sweep_at` flies
  /// on to the point sweep_step further along (its end at most); one farther
  /// away (after a detour) flies back towards it, at most sweep_step, and
  /// the path flown stays. Throws abt::LogicError without a survey path.
  [[nodiscard]] SweepMove sweep_move(const Eigen::Vector3d& uav, double sweep_at) const;
  /// The survey path's length (m); 0 without one.
  [[nodiscard]] double sweep_length() const {
    return sweep_length_.empty() ? 0.0 : sweep_length_.back();
  }
  [[nodiscard]] Footprint footprint_at(const Eigen::Vector3d& uav) const;
  /// o_obs: whether flying `a` from `uav` (the move's full displacement,
  /// geofence aside; a sweep's segment to sweep_move(uav, sweep_at)) would
  /// bring an obstacle within the UAV's radius and the clearance
  /// (keep_off(uav)).
  [[nodiscard]] bool obstacle_ahead(const Eigen::Vector3d& uav, Move a,
                                    double sweep_at = 0.0) const;
  [[nodiscard]] bool inside_area(const Eigen::Vector2d& point) const;
  /// d_w: the Manhattan distance between the area's max and min corners.
  [[nodiscard]] double survey_span() const { return survey_span_; }
  /// The modelled confidence of a victim seen from `uav` (Eq. zeta with the
  /// Manhattan distance |dx| + |dy| + z).
  [[nodiscard]] double modelled_confidence(const State& s) const;
  /// Whether the seen map already covers the whole area and that ends the
  /// search (SearchSettings::coverage_ends_search).
  [[nodiscard]] bool area_explored() const { return explored_; }

 private:
  [[nodiscard]] Eigen::Vector2d sample_victim(Rng& rng) const;
  [[nodiscard]] State with_detection(State s) const;
  /// with_detection for a state reached from `from` by `a`: a sweep also
  /// detects a victim it passed over on the way.
  [[nodiscard]] State arrive(State s, const Eigen::Vector3d& from, Move a) const;
  /// Whether the camera sees `victim` on the way from `from` to `to` by `a`:
  /// under the footprint at `to`, or for a sweep under any footprint along
  /// the segment (sampled at a quarter of the footprint's shorter side).
  [[nodiscard]] bool sees(const Eigen::Vector3d& from, const Eigen::Vector3d& to, Move a,
                          const Eigen::Vector2d& victim) const;
  /// The point of the survey path `at` metres along it (clamped), at z_max.
  [[nodiscard]] Eigen::Vector3d sweep_point(double at) const;
  /// The first arc length >= `from` at which the footprint at z_max over the
  /// survey path holds `victim`, or a negative number if none does.
  [[nodiscard]] double sweep_reaches(const Eigen::Vector2d& victim, double from) const;
  /// is_terminal without the seen map's part: a crash, confirmation, t_max.
  [[nodiscard]] bool ends(const State& s) const;
  void add_obstacle(const ObstacleFound& change);
  void add_seen(const GroundSeen& change);
  [[nodiscard]] Affected obstacle_affects(const ObstacleFound& change, const State& s) const;
  [[nodiscard]] Affected seen_affects(const GroundSeen& change, const State& s) const;
  /// How far a move from `from` keeps off obstacles: uav_radius +
  /// clearance, or uav_radius alone where `from` is that close already.
  [[nodiscard]] double keep_off(const Eigen::Vector3d& from) const;
  /// Whether the UAV at `p` is clear of every obstacle, with the margin of
  /// the change tests.
  [[nodiscard]] bool clear_at(const Eigen::Vector3d& p) const;

  SearchProblem problem_;
  ConfidenceModel confidence_;
  FootprintExtent extent_at_top_;
  Footprint unit_footprint_;  ///< the footprint at 1 m height, about the UAV, in the world frame
  Eigen::Vector2d unit_low_;  ///< its bounding box, relative to the point below the UAV
  Eigen::Vector2d unit_high_;
  Eigen::Vector2d unit_span_;  ///< its extent along the body axes, per metre of height
  double yaw_cos_ = 1.0;       ///< cos and sin of the yaw, for displacement()
  double yaw_sin_ = 0.0;
  Eigen::Vector2d area_min_;
  Eigen::Vector2d area_max_;
  double survey_span_ = 1.0;
  bool explored_ = false;
  std::vector<double> sweep_length_;  ///< arc length at each point of the survey path
};

}  // namespace abt::sar

template <>
struct std::hash<abt::sar::SearchState> {
  std::size_t operator()(const abt::sar::SearchState& s) const noexcept;
};

template <>
struct std::hash<abt::sar::SearchObservation> {
  std::size_t operator()(const abt::sar::SearchObservation& o) const noexcept;
};

template <>
struct std::hash<abt::sar::SearchObservationKey> {
  std::size_t operator()(const abt::sar::SearchObservationKey& k) const noexcept;
};

static_assert(abt::check_model<abt::sar::VictimSearchModel>());
static_assert(abt::check_changeable_model<abt::sar::VictimSearchModel>());
