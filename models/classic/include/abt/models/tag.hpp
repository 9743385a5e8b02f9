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
/// On the standard map the Manhattan distance between free cells equals the
/// shortest path, so nothing is lost by ignoring the walls. It is kept so that
/// our figures compare with TAPIR's: the same leaf values, the same search.
///
/// Changes (`abt/change.hpp`; TAPIR's "Add Obstacles" / "Remove Obstacles"):
/// `TagChange` turns an inclusive rectangle of cells into walls or into free
/// cells. The walls are data of the model (a 50-bit mask and the row-major
/// list of free cells); `is_free`, `moved`, `free_cells`, `step` and
/// `sample_initial_state` follow the current map. The heuristic still uses the
/// Manhattan distance, which after a change is no longer the shortest path (it
/// is TAPIR's choice too), so a wall change never changes a heuristic value.
/// What a change affects (`affected`), for a state (robot, opponent, tagged):
/// - adding walls: a state whose robot or opponent stands in the rectangle is
///   `deleted` (tagged states too: they can only be reached on that cell);
/// - otherwise, an untagged state gets `transition` when its robot is
///   4-adjacent to a cell of the rectangle, or when one of the opponent's four
///   candidate moves (they depend on where the robot is) leads into it: a
///   move may be blocked or unblocked. Nothing else can differ: rewards depend only on the action
///   and whether the two share a cell, the observation is a function of the
///   next state, terminal (tagged) states have no dynamics.
/// `relocate` moves a robot or opponent that stands in a wall to a uniformly
/// chosen free cell among the nearest ones (a free 4-neighbour when there is
/// one; breadth-first over the whole map otherwise, which on the rectangular
/// map is the Manhattan distance).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "abt/change.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/models/detail/cell_text.hpp"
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

/// One change of the Tag map: the cells of the inclusive rectangle from `from`
/// to `to` (row, col) become walls or free cells. TAPIR's change file line
/// `Add Obstacles: (3, 6) (4, 6)` is `TagChange::add_obstacles({3, 6}, {4, 6})`:
/// rows 3-4 of column 6. Adding a wall where there is one, or removing one
/// where there is none, leaves that cell as it is.
struct TagChange {
  enum class Kind : std::uint8_t { add_obstacles, remove_obstacles };
  Kind kind = Kind::add_obstacles;
  TagCell from;
  TagCell to;

  static constexpr TagChange add_obstacles(TagCell first, TagCell last) {
    return {Kind::add_obstacles, first, last};
  }
  static constexpr TagChange remove_obstacles(TagCell first, TagCell last) {
    return {Kind::remove_obstacles, first, last};
  }
  friend constexpr bool operator==(const TagChange&, const TagChange&) = default;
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

class Tag {
 public:
  using State = TagState;
  using Action = TagAction;
  using Observation = TagObservation;
  using Change = TagChange;

  static constexpr int kRows = 5;
  static constexpr int kCols = 10;
  static constexpr int kCells = kRows * kCols;
  static constexpr int kMaxSteps = 90;
  static constexpr double kMoveReward = -1.0;
  static constexpr double kTagReward = 10.0;
  static constexpr double kFailedTagReward = -10.0;
  static constexpr double kOpponentStayProbability = 0.2;
  static constexpr double kDiscount = 0.95;

  static constexpr std::array<TagAction, 5> kActions = {
      TagAction::kNorth, TagAction::kEast, TagAction::kSouth, TagAction::kWest, TagAction::kTag};

  /// The standard map: rows 0-2 are walls except columns 5-7; rows 3-4 are
  /// open (29 free cells).
  static constexpr bool is_free_in_standard_map(int row, int col) {
    if (row < 0 || row >= kRows || col < 0 || col >= kCols) return false;
    return row >= 3 || (col >= 5 && col <= 7);
  }

  Tag() {
    for (int row = 0; row < kRows; ++row) {
      for (int col = 0; col < kCols; ++col) {
        if (is_free_in_standard_map(row, col)) free_mask_ |= bit(row, col);
      }
    }
    rebuild_free_cells();
    for (std::size_t d = 0; d < chase_value_.size(); ++d) {
      const double n = static_cast<double>(d) / kOpponentStayProbability;
      const double final_discount = std::pow(kDiscount, n);
      chase_value_[d] =
          kMoveReward * (1.0 - final_discount) / (1.0 - kDiscount) + kTagReward * final_discount;
    }
  }

  /// Whether (row, col) is on the map and not a wall, in the current map.
  constexpr bool is_free(int row, int col) const {
    if (row < 0 || row >= kRows || col < 0 || col >= kCols) return false;
    return (free_mask_ & bit(row, col)) != 0;
  }

  /// The free cells of the current map in row-major order (29 on the standard
  /// map). Valid until the next `apply_change`.
  std::span<const TagCell> free_cells() const {
    return std::span<const TagCell>(free_cells_).first(free_count_);
  }
  int free_cell_count() const { return static_cast<int>(free_count_); }

  /// The cell one move away, or `cell` itself when that move is blocked (TAG
  /// does not move).
  constexpr TagCell moved(TagCell cell, TagAction action) const {
    const TagCell to = neighbour(cell, action);
    return is_free(to.row, to.col) ? to : cell;
  }

  /// The cell one move away, walls or not (off the map too); TAG stays.
  static constexpr TagCell neighbour(TagCell cell, TagAction action) {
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
    return TagCell{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col)};
  }

  double discount() const { return kDiscount; }

  State sample_initial_state(Rng& rng) const {
    const TagCell robot = free_cells_[uniform_index(rng, free_count_)];
    const TagCell opponent = free_cells_[uniform_index(rng, free_count_)];
    return State{robot, opponent, false};
  }

  bool is_terminal(const State& state) const { return state.tagged; }

  std::span<const Action> actions(const State&) const { return kActions; }

  /// The split dynamics below in one pass (written out: composing them costs
  /// about 5% on this hot path); the conformance battery checks that the two
  /// agree draw for draw.
  Step<State, Observation> step(const State& state, const Action& action, Rng& rng) const {
    if (state.tagged) return {state, Observation{state.robot, true}, 0.0, true};
    if (action == TagAction::kTag && state.robot == state.opponent) {
      // Checked before the opponent moves: it is caught where it stands.
      return {State{state.robot, state.opponent, true}, Observation{state.robot, true}, kTagReward,
              true};
    }
    const double reward = action == TagAction::kTag ? kFailedTagReward : kMoveReward;
    // The opponent reacts to where the robot was before this move.
    const TagCell opponent = move_opponent(state.robot, state.opponent, rng);
    const TagCell robot = moved(state.robot, action);
    return {State{robot, opponent, false}, Observation{robot, robot == opponent}, reward, false};
  }

  /// The next state: tagged if TAG finds the opponent on the robot's cell
  /// (caught before it moves); otherwise the opponent moves first (two draws at
  /// most, see `move_opponent`), reacting to where the robot was, then the
  /// robot. A tagged state stays as it is.
  State next_state(const State& state, const Action& action, Rng& rng) const {
    if (state.tagged) return state;
    if (action == TagAction::kTag && state.robot == state.opponent) {
      return State{state.robot, state.opponent, true};
    }
    // The opponent reacts to where the robot was before this move.
    const TagCell opponent = move_opponent(state.robot, state.opponent, rng);
    const TagCell robot = moved(state.robot, action);
    return State{robot, opponent, false};
  }

  /// P(next | state, action) (abt/change.hpp: it lets the solver keep the
  /// repaired steps whose outcome a change left alone): the robot's move is
  /// certain; the opponent stays with probability 0.2 and takes each of its
  /// four candidate moves with 0.2, a blocked one leaving it in place.
  double transition_probability(const State& state, const Action& action, const State& next) const {
    if (state.tagged) return next == state ? 1.0 : 0.0;
    if (action == TagAction::kTag && state.robot == state.opponent) {
      return next == State{state.robot, state.opponent, true} ? 1.0 : 0.0;
    }
    if (next.tagged || !(next.robot == moved(state.robot, action))) return 0.0;
    double p = next.opponent == state.opponent ? kOpponentStayProbability : 0.0;
    const double each = (1.0 - kOpponentStayProbability) / 4.0;
    for (std::uint64_t pick = 0; pick < 4; ++pick) {
      if (moved(state.opponent, opponent_move(state.robot, state.opponent, pick)) ==
          next.opponent) {
        p += each;
      }
    }
    return p;
  }

  /// The robot's cell and whether the opponent is in it (always, once
  /// tagged); no draw.
  Observation observe(const State& next, const Action&, Rng&) const {
    return Observation{next.robot, next.tagged || next.robot == next.opponent};
  }

  /// -1 per move (into a wall too), +10 for a TAG on the opponent's cell, -10
  /// for any other TAG, 0 once tagged. It depends neither on `next` nor on
  /// the walls.
  double reward(const State& state, const Action& action, const State&) const {
    if (state.tagged) return 0.0;
    if (action == TagAction::kTag) {
      return state.robot == state.opponent ? kTagReward : kFailedTagReward;
    }
    return kMoveReward;
  }

  /// TAPIR's chase estimate (header comment); 0 once tagged.
  double heuristic_value(const State& state) const {
    if (state.tagged) return 0.0;
    const int distance = std::abs(state.robot.row - state.opponent.row) +
                         std::abs(state.robot.col - state.opponent.col);
    return chase_value_[static_cast<std::size_t>(distance)];
  }

  RewardRange reward_range() const { return {kFailedTagReward, kTagReward}; }

  /// Adds or removes walls (`TagChange`). Throws `abt::InvalidArgument`, and
  /// changes nothing, for a corner outside the 5 x 10 map, a `from` after `to`
  /// in either coordinate, or walls that would leave no free cell.
  void apply_change(const Change& change) {
    validate(change);
    std::uint64_t mask = free_mask_;
    const std::uint64_t rectangle = rectangle_mask(change);
    if (change.kind == Change::Kind::add_obstacles) {
      mask &= ~rectangle;
    } else {
      mask |= rectangle;
    }
    free_mask_ = mask;
    rebuild_free_cells();
  }

  /// What `change` (already applied) does to `state`: see the header comment.
  Affected affected(const Change& change, const State& state) const {
    const auto in = [&](int row, int col) {
      return row >= change.from.row && row <= change.to.row && col >= change.from.col &&
             col <= change.to.col;
    };
    const auto in_cell = [&](TagCell c) { return in(c.row, c.col); };
    const auto touches = [&](TagCell c) {
      return in(c.row - 1, c.col) || in(c.row + 1, c.col) || in(c.row, c.col - 1) ||
             in(c.row, c.col + 1);
    };
    if (change.kind == Change::Kind::add_obstacles &&
        (in_cell(state.robot) || in_cell(state.opponent))) {
      return Affected::deleted;
    }
    if (state.tagged) return Affected::none;
    if (touches(state.robot)) return Affected::transition;
    // The opponent's moves change only where one of its candidate moves
    // (which depend on where the robot is) leads into the rectangle.
    for (std::uint64_t pick = 0; pick < 4; ++pick) {
      const TagAction move = opponent_move(state.robot, state.opponent, pick);
      const TagCell to = neighbour(state.opponent, move);
      if (in(to.row, to.col)) return Affected::transition;
    }
    return Affected::none;
  }

  /// `state` with a robot or opponent that stands in a wall moved to a
  /// uniformly chosen nearest free cell (header comment); the robot draws
  /// first. A tagged state keeps the two on one cell. Cells already free are
  /// kept, and a state with nothing in a wall is returned as it is, without a
  /// draw.
  State relocate(const State& state, Rng& rng) const {
    State out = state;
    out.robot = relocate_cell(state.robot, rng);
    if (state.tagged && state.opponent == state.robot) {
      out.opponent = out.robot;
    } else {
      out.opponent = relocate_cell(state.opponent, rng);
    }
    return out;
  }

 private:
  static constexpr std::uint64_t bit(int row, int col) {
    return std::uint64_t{1} << static_cast<unsigned>(row * kCols + col);
  }

  static std::string cell_text(TagCell cell) { return detail::cell_text(cell.row, cell.col); }

  static std::uint64_t rectangle_mask(const Change& change) {
    std::uint64_t mask = 0;
    for (int row = change.from.row; row <= change.to.row; ++row) {
      for (int col = change.from.col; col <= change.to.col; ++col) mask |= bit(row, col);
    }
    return mask;
  }

  void validate(const Change& change) const {
    const std::string prefix = "abt::models::Tag: ";
    if (change.kind != Change::Kind::add_obstacles &&
        change.kind != Change::Kind::remove_obstacles) {
      abt::detail::raise<InvalidArgument>(
          prefix + "unknown change kind " +
          std::to_string(static_cast<int>(static_cast<std::uint8_t>(change.kind))));
    }
    for (const TagCell corner : {change.from, change.to}) {
      if (corner.row < 0 || corner.row >= kRows || corner.col < 0 || corner.col >= kCols) {
        abt::detail::raise<InvalidArgument>(prefix + "cell " + cell_text(corner) +
                                            " is outside the 5 x 10 map");
      }
    }
    if (change.from.row > change.to.row || change.from.col > change.to.col) {
      abt::detail::raise<InvalidArgument>(prefix + "the rectangle from " + cell_text(change.from) +
                                          " to " + cell_text(change.to) +
                                          " is empty: from must not pass to in row or column");
    }
    if (change.kind == Change::Kind::add_obstacles && (free_mask_ & ~rectangle_mask(change)) == 0) {
      abt::detail::raise<InvalidArgument>(prefix + "adding obstacles from " +
                                          cell_text(change.from) + " to " + cell_text(change.to) +
                                          " would leave no free cell");
    }
  }

  void rebuild_free_cells() {
    free_count_ = 0;
    for (int row = 0; row < kRows; ++row) {
      for (int col = 0; col < kCols; ++col) {
        if (is_free(row, col)) {
          free_cells_[free_count_++] =
              TagCell{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col)};
        }
      }
    }
  }

  /// `cell` if free; else one of the free cells nearest to it (Manhattan),
  /// uniformly.
  TagCell relocate_cell(TagCell cell, Rng& rng) const {
    if (is_free(cell.row, cell.col)) return cell;
    const auto distance = [&](TagCell c) {
      return std::abs(c.row - cell.row) + std::abs(c.col - cell.col);
    };
    int best = kRows + kCols;
    std::size_t ties = 0;
    for (const TagCell c : free_cells()) {
      const int d = distance(c);
      if (d < best) {
        best = d;
        ties = 1;
      } else if (d == best) {
        ++ties;
      }
    }
    auto pick = uniform_index(rng, ties);
    for (const TagCell c : free_cells()) {
      if (distance(c) == best && pick-- == 0) return c;
    }
    return cell;  // not reached: the map always has a free cell
  }

  /// Stay with probability 0.2; otherwise one of four moves, uniformly: for
  /// rows [N, N] if the robot is south, [S, S] if north, [N, S] if level; for
  /// columns [W, W] if the robot is east, [E, E] if west, [E, W] if level.
  TagCell move_opponent(TagCell robot, TagCell opponent, Rng& rng) const {
    if (bernoulli(rng, kOpponentStayProbability)) return opponent;
    return moved(opponent, opponent_move(robot, opponent, uniform_index(rng, 4)));
  }

  /// The opponent's move number `pick` (0 to 3) of the four it chooses from.
  static TagAction opponent_move(TagCell robot, TagCell opponent, std::uint64_t pick) {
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
    return action;
  }

  std::uint64_t free_mask_ = 0;               ///< bit row * kCols + col: the cell is free
  std::array<TagCell, kCells> free_cells_{};  ///< the first free_count_: row-major
  std::size_t free_count_ = 0;
  /// Indexed by Manhattan distance; (kRows - 1) + (kCols - 1) is the largest.
  std::array<double, kRows + kCols - 1> chase_value_{};
};

}  // namespace abt::models

template <>
struct std::hash<abt::models::TagState> {
  std::size_t operator()(const abt::models::TagState& s) const noexcept {
    std::size_t seed = 0;
    abt::hash_combine(
        seed, static_cast<std::size_t>(s.robot.row * abt::models::Tag::kCols + s.robot.col));
    abt::hash_combine(
        seed, static_cast<std::size_t>(s.opponent.row * abt::models::Tag::kCols + s.opponent.col));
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
    abt::hash_combine(
        seed, static_cast<std::size_t>(o.robot.row * abt::models::Tag::kCols + o.robot.col));
    abt::hash_combine(seed, static_cast<std::size_t>(o.seen));
    return seed;
  }
};

static_assert(abt::check_model<abt::models::Tag>());
static_assert(abt::HasHeuristic<abt::models::Tag>);
static_assert(abt::HasRewardRange<abt::models::Tag>);
static_assert(std::is_trivially_copyable_v<abt::models::TagState>);
static_assert(abt::check_changeable_model<abt::models::Tag>());
static_assert(abt::HasRelocation<abt::models::Tag>);
static_assert(abt::HasTransitionProbability<abt::models::Tag>);
