#pragma once
/// Tag (Pineau, Gordon & Thrun 2003), exactly as TAPIR runs it
/// (`rdl-algorithm/tapir`, `src/problems/tag`; see
/// `docs/BENCHMARKS.md`). A robot chases an opponent on a 5 x 10
/// map whose rows 0-2 are walls except columns 5-7 (29 free cells). Both start
/// uniformly and independently on the free cells; the robot does not know its
/// own cell at first. N, E, S, W cost 1 (also into a wall, where the robot
/// stays); TAG pays +10 and ends the episode when the two share a cell, else
/// costs 10 and the robot stays. Every step that does not end the episode the
/// opponent moves away from where the robot was before the move: it stays
/// with probability 0.2, else takes one of four moves uniformly, two chosen by
/// the rows and two by the columns (see `step`); a blocked move leaves it in
/// place. The robot observes, without noise, its own cell after the move and
/// whether the opponent is in it. Discount 0.95. Episodes are capped at 90
/// steps by the runner (`kMaxSteps`): the state does not count steps.
///
/// Heuristic: TAPIR's. The opponent gets caught after about one step in five
/// of chasing, so with n = (Manhattan distance) / 0.2 the value is the cost of
/// n moves followed by the tag reward: -(1 - 0.95^n) / (1 - 0.95) + 10 * 0.95^n.
/// On this map the Manhattan distance between free cells equals the shortest
/// path, so nothing is lost by ignoring the walls. It is kept so that our
/// figures compare with TAPIR's: the same leaf values, the same search.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <span>
#include <string_view>
#include <type_traits>

#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt::models {

struct TagCell {
  std::int8_t row = 0;
  std::int8_t col = 0;
  friend constexpr bool operator==(const TagCell&, const TagCell&) = default;
};

struct TagState {
  TagCell robot;
  TagCell opponent;
  bool tagged = false;  ///< set by a successful TAG; the state is then terminal
  friend constexpr bool operator==(const TagState&, const TagState&) = default;
};

enum class TagAction : std::uint8_t { kNorth, kEast, kSouth, kWest, kTag };

struct TagObservation {
  TagCell robot;      ///< the robot's cell after the move
  bool seen = false;  ///< whether the opponent is in that cell
  friend constexpr bool operator==(const TagObservation&, const TagObservation&) = default;
};

constexpr std::string_view to_string(TagAction action) {
  switch (action) {
    case TagAction::kNorth:
      return "north";
    case TagAction::kEast:
      return "east";
    case TagAction::kSouth:
      return "south";
    case TagAction::kWest:
      return "west";
    case TagAction::kTag:
      return "tag";
  }
  return "invalid";
}

}  // namespace abt::models

namespace abt::detail {

/// The map, outside the class so that the free-cell table can be built at
/// compile time (a class's own constexpr functions are not usable in its
/// member initializers).
inline constexpr int kTagRows = 5;
inline constexpr int kTagCols = 10;

constexpr bool tag_is_free(int row, int col) {
  if (row < 0 || row >= kTagRows || col < 0 || col >= kTagCols) return false;
  return row >= 3 || (col >= 5 && col <= 7);
}

constexpr std::size_t tag_free_count() {
  std::size_t n = 0;
  for (int row = 0; row < kTagRows; ++row) {
    for (int col = 0; col < kTagCols; ++col) n += tag_is_free(row, col) ? 1 : 0;
  }
  return n;
}

inline constexpr std::array<models::TagCell, tag_free_count()> kTagFreeCells = [] {
  std::array<models::TagCell, tag_free_count()> cells{};
  std::size_t n = 0;
  for (int row = 0; row < kTagRows; ++row) {
    for (int col = 0; col < kTagCols; ++col) {
      if (tag_is_free(row, col)) {
        cells[n++] =
            models::TagCell{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col)};
      }
    }
  }
  return cells;
}();

}  // namespace abt::detail

namespace abt::models {

class Tag {
 public:
  using State = TagState;
  using Action = TagAction;
  using Observation = TagObservation;

  static constexpr int kRows = detail::kTagRows;
  static constexpr int kCols = detail::kTagCols;
  static constexpr int kFreeCellCount = static_cast<int>(detail::kTagFreeCells.size());
  static_assert(kFreeCellCount == 29);
  static constexpr int kMaxSteps = 90;
  static constexpr double kMoveReward = -1.0;
  static constexpr double kTagReward = 10.0;
  static constexpr double kFailedTagReward = -10.0;
  static constexpr double kOpponentStayProbability = 0.2;
  static constexpr double kDiscount = 0.95;

  static constexpr std::array<TagAction, 5> kActions = {
      TagAction::kNorth, TagAction::kEast, TagAction::kSouth, TagAction::kWest, TagAction::kTag};

  Tag() {
    for (std::size_t d = 0; d < chase_value_.size(); ++d) {
      const double n = static_cast<double>(d) / kOpponentStayProbability;
      const double final_discount = std::pow(kDiscount, n);
      chase_value_[d] =
          kMoveReward * (1.0 - final_discount) / (1.0 - kDiscount) + kTagReward * final_discount;
    }
  }

  /// Rows 0-2 are walls except columns 5-7; rows 3-4 are open.
  static constexpr bool is_free(int row, int col) { return detail::tag_is_free(row, col); }

  /// The free cells in row-major order.
  static constexpr std::span<const TagCell> free_cells() { return detail::kTagFreeCells; }

  /// The cell one move away, or `cell` itself when that move is blocked (TAG
  /// does not move).
  static constexpr TagCell moved(TagCell cell, TagAction action) {
    int row = cell.row;
    int col = cell.col;
    switch (action) {
      case TagAction::kNorth:
        --row;
        break;
      case TagAction::kEast:
        ++col;
        break;
      case TagAction::kSouth:
        ++row;
        break;
      case TagAction::kWest:
        --col;
        break;
      case TagAction::kTag:
        break;
    }
    if (!is_free(row, col)) return cell;
    return TagCell{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col)};
  }

  double discount() const { return kDiscount; }

  State sample_initial_state(Rng& rng) const {
    const TagCell robot = detail::kTagFreeCells[uniform_index(rng, kFreeCellCount)];
    const TagCell opponent = detail::kTagFreeCells[uniform_index(rng, kFreeCellCount)];
    return State{robot, opponent, false};
  }

  bool is_terminal(const State& state) const { return state.tagged; }

  std::span<const Action> actions(const State&) const { return kActions; }

  Step<State, Observation> step(const State& state, const Action& action, Rng& rng) const {
    if (state.tagged) return {state, Observation{state.robot, true}, 0.0, true};
    if (action == TagAction::kTag && state.robot == state.opponent) {
      // Checked before the opponent moves: it is caught where it stands.
      return {State{state.robot, state.opponent, true}, Observation{state.robot, true},
              kTagReward, true};
    }
    const double reward = action == TagAction::kTag ? kFailedTagReward : kMoveReward;
    // The opponent reacts to where the robot was before this move.
    const TagCell opponent = move_opponent(state.robot, state.opponent, rng);
    const TagCell robot = moved(state.robot, action);
    return {State{robot, opponent, false}, Observation{robot, robot == opponent}, reward, false};
  }

  /// TAPIR's chase estimate (header comment); 0 once tagged.
  double heuristic_value(const State& state) const {
    if (state.tagged) return 0.0;
    const int distance = std::abs(state.robot.row - state.opponent.row) +
                         std::abs(state.robot.col - state.opponent.col);
    return chase_value_[static_cast<std::size_t>(distance)];
  }

  RewardRange reward_range() const { return {kFailedTagReward, kTagReward}; }

 private:
  /// Stay with probability 0.2; otherwise one of four moves, uniformly: for
  /// rows [N, N] if the robot is south, [S, S] if north, [N, S] if level; for
  /// columns [W, W] if the robot is east, [E, E] if west, [E, W] if level.
  static TagCell move_opponent(TagCell robot, TagCell opponent, Rng& rng) {
    if (bernoulli(rng, kOpponentStayProbability)) return opponent;
    const std::uint64_t pick = uniform_index(rng, 4);
    TagAction action;
    if (pick < 2) {
      if (robot.row > opponent.row) {
        action = TagAction::kNorth;
      } else if (robot.row < opponent.row) {
        action = TagAction::kSouth;
      } else {
        action = pick == 0 ? TagAction::kNorth : TagAction::kSouth;
      }
    } else {
      if (robot.col > opponent.col) {
        action = TagAction::kWest;
      } else if (robot.col < opponent.col) {
        action = TagAction::kEast;
      } else {
        action = pick == 2 ? TagAction::kEast : TagAction::kWest;
      }
    }
    return moved(opponent, action);
  }

  /// Indexed by Manhattan distance; (kRows - 1) + (kCols - 1) is the largest.
  std::array<double, kRows + kCols - 1> chase_value_{};
};

}  // namespace abt::models

template <>
struct std::hash<abt::models::TagState> {
  std::size_t operator()(const abt::models::TagState& s) const noexcept {
    std::size_t seed = 0;
    abt::hash_combine(seed, static_cast<std::size_t>(s.robot.row * abt::models::Tag::kCols +
                                                     s.robot.col));
    abt::hash_combine(seed, static_cast<std::size_t>(s.opponent.row * abt::models::Tag::kCols +
                                                     s.opponent.col));
    abt::hash_combine(seed, static_cast<std::size_t>(s.tagged));
    return seed;
  }
};

template <>
struct std::hash<abt::models::TagAction> {
  std::size_t operator()(abt::models::TagAction a) const noexcept {
    return static_cast<std::size_t>(a);
  }
};

template <>
struct std::hash<abt::models::TagObservation> {
  std::size_t operator()(const abt::models::TagObservation& o) const noexcept {
    std::size_t seed = 0;
    abt::hash_combine(seed, static_cast<std::size_t>(o.robot.row * abt::models::Tag::kCols +
                                                     o.robot.col));
    abt::hash_combine(seed, static_cast<std::size_t>(o.seen));
    return seed;
  }
};

static_assert(abt::check_model<abt::models::Tag>());
static_assert(abt::HasHeuristic<abt::models::Tag>);
static_assert(abt::HasRewardRange<abt::models::Tag>);
static_assert(std::is_trivially_copyable_v<abt::models::TagState>);
