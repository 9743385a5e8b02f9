#pragma once
/// RockSample(n, k) (Smith & Simmons, UAI 2004), exactly as TAPIR runs it
/// (`rdl-algorithm/tapir`, `src/problems/rocksample`; see
/// `docs/BENCHMARKS.md`). A rover on an n x n grid knows where k
/// rocks are but not which are good (each good with probability 0.5). Moves
/// are deterministic and free; entering the exit column n (east of the grid)
/// pays +10 and ends the episode. SAMPLE on a rock pays +10 if it is good, -10
/// if bad, and leaves it bad. CHECK-i reads rock i as good or bad, correctly
/// with probability (1 + 2^(-d/20)) / 2 at Euclidean distance d; other actions
/// observe nothing. Discount 0.95. `actions(s)` offers only legal actions (no
/// move off the grid, SAMPLE only on a rock's cell), as both TAPIR and DESPOT
/// do; `step` still answers an illegal one with -100 and no change. Episodes
/// are capped at 150 steps by the runner (`kMaxSteps`, TAPIR's; DESPOT stops
/// at 90): the state does not count steps.
///
/// Heuristic: TAPIR's, the exact value of the fully observed problem: the best
/// order in which to visit and sample the good rocks that remain, then walk
/// east to the exit. It is exact because the grid has no obstacles (Manhattan
/// paths) and nothing else pays. It is computed in the constructor (and again
/// when a change moves a rock or revalues one: about 10 ms for 15 rocks) by
/// dynamic programming over (rock just sampled, set of good rocks left),
/// k * 2^k values, so that valuing a leaf costs O(k): the solver asks for it at
/// every new leaf.
///
/// Changes (`abt/change.hpp`), `RockSampleChange`:
/// - `rock_value`: the reward of sampling rock k while it is good becomes a
///   given finite value (10 by default; a bad rock still pays -10). Affects the
///   `reward` of states on rock k's cell with rock k good, and the `heuristic`
///   of every state with rock k good. `reward_range()` widens to cover it.
/// - `move_rock`: rock k moves to another cell of the grid (not onto another
///   rock, not onto a forbidden cell). CHECK-k's accuracy changes everywhere,
///   so every non-terminal state gets `observation`; states with rock k good get
///   `heuristic`; states on a cell that rock k has ever occupied get `reward`
///   (SAMPLE there becomes legal or illegal), and `transition` too with rock k
///   good (SAMPLE spoils it, or no longer does). The legal actions of the old
///   and the new cell change with it: SAMPLE moves with the rock.
/// - `forbid_cells` / `allow_cells`: an inclusive rectangle of cells becomes
///   forbidden (allowed). A move into a forbidden cell is illegal, like a move
///   off the grid: -100 and the rover stays; it is still offered by
///   `actions()`, which changes never alter. A rock on a forbidden cell can no
///   longer be sampled. States with the rover on a newly forbidden cell are
///   `deleted`; states 4-adjacent to the rectangle get `transition` and
///   `reward`; states with a good rock in the rectangle get `heuristic`. The
///   exit column can never be forbidden; forbidding every cell of the grid is an
///   error, cutting the rover off from the exit is not.
/// After changes the heuristic stays the fully observed value computed with
/// the current rock values and positions, ignoring the rocks on forbidden
/// cells, and still with Manhattan paths: with forbidden cells it is no longer
/// exact but optimistic. The rover's cell is known to the agent (nothing
/// observes it), so everything that moves the rover without an action is
/// deterministic: `relocate` moves a rover on a forbidden cell to the first
/// allowed cell of a breadth-first search from it over the whole grid
/// (neighbours in the order N, E, S, W: an allowed 4-neighbour when there is
/// one), and when the start cell is forbidden, `sample_initial_state` starts
/// the rover on the cell `relocate` would give (`initial_cell()`).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "abt/change.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/models/detail/cell_text.hpp"
#include "abt/random.hpp"

namespace abt::models {

/// A cell of the grid, (row, col) with row 0 at the top (north).
struct RockSampleCell {
  int row = 0;
  int col = 0;
  friend constexpr bool operator==(const RockSampleCell&, const RockSampleCell&) = default;
};

struct RockSampleState {
  std::int8_t row = 0;
  std::int8_t col = 0;     ///< == size() once the rover has left through the exit
  std::uint16_t good = 0;  ///< bit i set: rock i is good (sampling makes it bad)
  constexpr bool is_good(int rock) const { return ((good >> rock) & 1U) != 0; }
  friend constexpr bool operator==(const RockSampleState&, const RockSampleState&) = default;
};

struct RockSampleAction {
  enum class Kind : std::uint8_t { kNorth, kEast, kSouth, kWest, kSample, kCheck };
  Kind kind = Kind::kNorth;
  std::uint8_t rock = 0;  ///< the rock a CHECK reads; 0 for every other kind

  static constexpr RockSampleAction north() { return {Kind::kNorth, 0}; }
  static constexpr RockSampleAction east() { return {Kind::kEast, 0}; }
  static constexpr RockSampleAction south() { return {Kind::kSouth, 0}; }
  static constexpr RockSampleAction west() { return {Kind::kWest, 0}; }
  static constexpr RockSampleAction sample() { return {Kind::kSample, 0}; }
  static constexpr RockSampleAction check(int rock) {
    return {Kind::kCheck, static_cast<std::uint8_t>(rock)};
  }
  friend constexpr bool operator==(const RockSampleAction&, const RockSampleAction&) = default;
};

enum class RockSampleObservation : std::uint8_t { kNone, kGood, kBad };

/// "north", ..., "sample", "check-3".
inline std::string to_string(const RockSampleAction& action) {
  switch (action.kind) {
    case RockSampleAction::Kind::kNorth:
      return "north";
    case RockSampleAction::Kind::kEast:
      return "east";
    case RockSampleAction::Kind::kSouth:
      return "south";
    case RockSampleAction::Kind::kWest:
      return "west";
    case RockSampleAction::Kind::kSample:
      return "sample";
    case RockSampleAction::Kind::kCheck:
      return "check-" + std::to_string(action.rock);
  }
  return "invalid";
}

inline std::string to_string(RockSampleObservation observation) {
  switch (observation) {
    case RockSampleObservation::kNone:
      return "none";
    case RockSampleObservation::kGood:
      return "good";
    case RockSampleObservation::kBad:
      return "bad";
  }
  return "invalid";
}

/// One change of a RockSample model (see the header comment). Build one with
/// the named constructors: `RockSampleChange::rock_value(3, 25.0)`,
/// `move_rock(3, {4, 4})`, `forbid_cells({0, 2}, {1, 3})`, `allow_cells(...)`.
struct RockSampleChange {
  enum class Kind : std::uint8_t { rock_value, move_rock, forbid_cells, allow_cells };
  Kind kind = Kind::rock_value;
  int rock = 0;         ///< rock_value, move_rock: the rock
  double value = 0.0;   ///< rock_value: the reward of sampling the rock while good
  RockSampleCell from;  ///< forbid_cells, allow_cells: one corner of the rectangle
  RockSampleCell to;    ///< move_rock: the new cell; forbid/allow: the other corner

  static constexpr RockSampleChange rock_value(int which, double reward) {
    return {Kind::rock_value, which, reward, {}, {}};
  }
  static constexpr RockSampleChange move_rock(int which, RockSampleCell cell) {
    return {Kind::move_rock, which, 0.0, {}, cell};
  }
  static constexpr RockSampleChange forbid_cells(RockSampleCell first, RockSampleCell last) {
    return {Kind::forbid_cells, 0, 0.0, first, last};
  }
  static constexpr RockSampleChange allow_cells(RockSampleCell first, RockSampleCell last) {
    return {Kind::allow_cells, 0, 0.0, first, last};
  }
  friend constexpr bool operator==(const RockSampleChange&, const RockSampleChange&) = default;
};

class RockSample {
 public:
  using State = RockSampleState;
  using Action = RockSampleAction;
  using Observation = RockSampleObservation;
  using Change = RockSampleChange;

  static constexpr int kMaxRocks = 16;  ///< the width of RockSampleState::good
  static constexpr int kMaxSize = 100;
  static constexpr int kMaxSteps = 150;
  static constexpr double kGoodRockReward = 10.0;  ///< the default value of a good rock
  static constexpr double kBadRockReward = -10.0;
  static constexpr double kExitReward = 10.0;
  static constexpr double kIllegalReward = -100.0;
  static constexpr double kHalfEfficiencyDistance = 20.0;
  static constexpr double kDiscount = 0.95;

  /// A standard layout: (7, 8), (11, 11) or (15, 15). Rocks are numbered in
  /// row-major order, as TAPIR numbers them when it reads its map files.
  RockSample(int n, int k) : RockSample(standard_layout(n, k)) {}

  /// Any square layout: `size` x `size` cells (exit column `size`), the
  /// rover's start and the rocks' cells (distinct, at most kMaxRocks).
  RockSample(int size, RockSampleCell start, std::vector<RockSampleCell> rocks)
      : size_(size), start_(start), initial_(start), rocks_(std::move(rocks)) {
    validate();
    const std::size_t cells = static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_);
    rock_reward_.assign(rocks_.size(), kGoodRockReward);
    forbidden_.assign(cells, 0);
    rock_history_.assign(cells, 0);
    for (std::size_t i = 0; i < rocks_.size(); ++i) {
      rock_history_[cell_index(rocks_[i].row, rocks_[i].col)] |=
          static_cast<std::uint16_t>(1U << i);
    }
    sampleable_ = full_mask();
    update_reward_range();
    build_tables();
    solve_fully_observed();
  }

  int size() const { return size_; }
  int exit_column() const { return size_; }
  int rock_count() const { return static_cast<int>(rocks_.size()); }
  /// TAPIR's start cell, as constructed.
  RockSampleCell start() const { return start_; }
  /// Where `sample_initial_state` puts the rover: the start cell, or where
  /// `relocate` would move a rover from it once it is forbidden.
  RockSampleCell initial_cell() const { return initial_; }
  /// The rocks' current cells.
  std::span<const RockSampleCell> rocks() const { return rocks_; }
  /// The reward of sampling `rock` while it is good (10 unless changed).
  double rock_reward(int rock) const {
    check_rock(rock, "RockSample::rock_reward");
    return rock_reward_[static_cast<std::size_t>(rock)];
  }
  /// Whether a grid cell is forbidden (false outside the grid).
  bool is_forbidden(RockSampleCell cell) const {
    return in_grid(cell.row, cell.col) && forbidden(cell.row, cell.col);
  }

  /// The rock on a grid cell, or -1.
  int rock_at(RockSampleCell cell) const {
    if (!in_grid(cell.row, cell.col)) return -1;
    return rock_at_[cell_index(cell.row, cell.col)];
  }

  /// P(CHECK-rock reads the truth) from a grid cell: (1 + 2^(-d/20)) / 2.
  double sensor_accuracy(RockSampleCell from, int rock) const {
    if (!in_grid(from.row, from.col)) {
      abt::detail::raise<InvalidArgument>("RockSample::sensor_accuracy: cell " + cell_text(from) +
                                          " is outside the grid");
    }
    if (rock < 0 || rock >= rock_count()) {
      abt::detail::raise<InvalidArgument>("RockSample::sensor_accuracy: no rock " +
                                          std::to_string(rock));
    }
    return efficiency_[cell_index(from.row, from.col) * rocks_.size() +
                       static_cast<std::size_t>(rock)];
  }

  double discount() const { return kDiscount; }

  State sample_initial_state(Rng& rng) const {
    // One draw gives every rock its own fair bit.
    const auto good = uniform_index(rng, std::uint64_t{1} << rocks_.size());
    return State{static_cast<std::int8_t>(initial_.row), static_cast<std::int8_t>(initial_.col),
                 static_cast<std::uint16_t>(good)};
  }

  bool is_terminal(const State& state) const { return state.col >= size_; }

  /// The legal actions at the rover's cell: the moves that stay on the grid
  /// (east always, into the exit from the last column), SAMPLE on a rock's
  /// cell, and CHECK for every rock. Empty once terminal. The rover's cell is
  /// known from the history, so this depends only on what the agent knows.
  /// Forbidden cells do not change it (a move into one is offered, and
  /// illegal); a moved rock takes its SAMPLE along.
  std::span<const Action> actions(const State& state) const {
    if (is_terminal(state)) return {};
    const std::size_t cell = cell_index(state.row, state.col);
    return std::span<const Action>(action_storage_)
        .subspan(action_begin_[cell], action_begin_[cell + 1] - action_begin_[cell]);
  }

  Step<State, Observation> step(const State& state, const Action& action, Rng& rng) const {
    Step<State, Observation> out{state, Observation::kNone, 0.0, false};
    if (is_terminal(state)) {
      out.terminal = true;
      return out;
    }
    switch (action.kind) {
      case Action::Kind::kNorth:
        if (state.row == 0 || forbidden(state.row - 1, state.col)) {
          out.reward = kIllegalReward;
        } else {
          --out.next_state.row;
        }
        break;
      case Action::Kind::kSouth:
        if (state.row == size_ - 1 || forbidden(state.row + 1, state.col)) {
          out.reward = kIllegalReward;
        } else {
          ++out.next_state.row;
        }
        break;
      case Action::Kind::kWest:
        if (state.col == 0 || forbidden(state.row, state.col - 1)) {
          out.reward = kIllegalReward;
        } else {
          --out.next_state.col;
        }
        break;
      case Action::Kind::kEast:
        if (state.col == size_ - 1) {
          ++out.next_state.col;
          out.reward = kExitReward;
          out.terminal = true;
        } else if (forbidden(state.row, state.col + 1)) {
          out.reward = kIllegalReward;
        } else {
          ++out.next_state.col;
        }
        break;
      case Action::Kind::kSample: {
        const int rock = rock_at_[cell_index(state.row, state.col)];
        if (rock < 0) {
          out.reward = kIllegalReward;
        } else {
          out.reward =
              state.is_good(rock) ? rock_reward_[static_cast<std::size_t>(rock)] : kBadRockReward;
          out.next_state.good = static_cast<std::uint16_t>(state.good & ~(1U << rock));
        }
        break;
      }
      case Action::Kind::kCheck: {
        if (action.rock >= rocks_.size()) {
          out.reward = kIllegalReward;
          break;
        }
        out.observation = read_rock(state, action.rock, rng);
        break;
      }
    }
    return out;
  }

  /// The next state of `step` (no draw: only CHECK draws, in `observe`).
  State next_state(const State& state, const Action& action, Rng&) const {
    return successor(state, action);
  }

  /// P(next | state, action): the transitions are deterministic, so 1 for
  /// `next_state`'s state and 0 for any other (abt/change.hpp: it lets the
  /// solver keep the repaired steps whose outcome a change left alone).
  double transition_probability(const State& state, const Action& action, const State& next) const {
    return successor(state, action) == next ? 1.0 : 0.0;
  }

  /// The observation of `step`: for a CHECK of an existing rock, one draw
  /// against the accuracy at the rover's cell in `next` (CHECK does not move
  /// it); kNone otherwise, without a draw.
  Observation observe(const State& next, const Action& action, Rng& rng) const {
    if (action.kind != Action::Kind::kCheck || is_terminal(next) || action.rock >= rocks_.size()) {
      return Observation::kNone;
    }
    return read_rock(next, action.rock, rng);
  }

 private:
  /// The one state an action leads to.
  State successor(const State& state, const Action& action) const {
    State next = state;
    if (is_terminal(state)) return next;
    switch (action.kind) {
      case Action::Kind::kNorth:
        if (state.row > 0 && !forbidden(state.row - 1, state.col)) --next.row;
        break;
      case Action::Kind::kSouth:
        if (state.row < size_ - 1 && !forbidden(state.row + 1, state.col)) ++next.row;
        break;
      case Action::Kind::kWest:
        if (state.col > 0 && !forbidden(state.row, state.col - 1)) --next.col;
        break;
      case Action::Kind::kEast:
        if (state.col == size_ - 1 || !forbidden(state.row, state.col + 1)) ++next.col;
        break;
      case Action::Kind::kSample: {
        const int rock = rock_at_[cell_index(state.row, state.col)];
        if (rock >= 0) next.good = static_cast<std::uint16_t>(state.good & ~(1U << rock));
        break;
      }
      case Action::Kind::kCheck:
        break;
    }
    return next;
  }

 public:
  /// The reward of `step`; it depends on `state` and `action` alone.
  double reward(const State& state, const Action& action, const State&) const {
    if (is_terminal(state)) return 0.0;
    switch (action.kind) {
      case Action::Kind::kNorth:
        return state.row == 0 || forbidden(state.row - 1, state.col) ? kIllegalReward : 0.0;
      case Action::Kind::kSouth:
        return state.row == size_ - 1 || forbidden(state.row + 1, state.col) ? kIllegalReward : 0.0;
      case Action::Kind::kWest:
        return state.col == 0 || forbidden(state.row, state.col - 1) ? kIllegalReward : 0.0;
      case Action::Kind::kEast:
        if (state.col == size_ - 1) return kExitReward;
        return forbidden(state.row, state.col + 1) ? kIllegalReward : 0.0;
      case Action::Kind::kSample: {
        const int rock = rock_at_[cell_index(state.row, state.col)];
        if (rock < 0) return kIllegalReward;
        return state.is_good(rock) ? rock_reward_[static_cast<std::size_t>(rock)] : kBadRockReward;
      }
      case Action::Kind::kCheck:
        return action.rock >= rocks_.size() ? kIllegalReward : 0.0;
    }
    return 0.0;
  }

  /// The fully observed optimal value (header comment): the best of leaving
  /// now and of going to sample each good rock first, each read from the table.
  double heuristic_value(const State& state) const {
    if (is_terminal(state)) return 0.0;
    const std::uint32_t good = state.good & sampleable_;
    double best = exit_value_[static_cast<std::size_t>(state.col)];
    for (std::uint32_t left = good; left != 0; left &= left - 1) {
      const int j = std::countr_zero(left);
      const RockSampleCell& rock = rocks_[static_cast<std::size_t>(j)];
      const int distance = std::abs(state.row - rock.row) + std::abs(state.col - rock.col);
      const double value = discount_powers_[static_cast<std::size_t>(distance)] *
                           (rock_reward_[static_cast<std::size_t>(j)] +
                            kDiscount * after_sampling(j, good & ~(1U << j)));
      best = std::max(best, value);
    }
    return best;
  }

  /// [-100, 10] unless a rock's value was changed beyond it.
  RewardRange reward_range() const { return range_; }

  /// Applies one change (header comment). Throws `abt::InvalidArgument`, and
  /// changes nothing, for a rock that does not exist, a value that is not
  /// finite, a cell outside the grid, a rock moved onto another rock or onto a
  /// forbidden cell, an empty rectangle (`from` after `to`), or forbidding the
  /// last allowed cells.
  void apply_change(const Change& change) {
    validate(change);
    switch (change.kind) {
      case Change::Kind::rock_value:
        rock_reward_[static_cast<std::size_t>(change.rock)] = change.value;
        update_reward_range();
        solve_fully_observed();
        break;
      case Change::Kind::move_rock:
        rocks_[static_cast<std::size_t>(change.rock)] = change.to;
        rock_history_[cell_index(change.to.row, change.to.col)] |=
            static_cast<std::uint16_t>(1U << change.rock);
        build_tables();
        solve_fully_observed();
        update_sampleable();
        break;
      case Change::Kind::forbid_cells:
      case Change::Kind::allow_cells: {
        const std::uint8_t mark = change.kind == Change::Kind::forbid_cells ? 1 : 0;
        for (int row = change.from.row; row <= change.to.row; ++row) {
          for (int col = change.from.col; col <= change.to.col; ++col) {
            forbidden_[cell_index(row, col)] = mark;
          }
        }
        any_forbidden_ =
            std::find(forbidden_.begin(), forbidden_.end(), std::uint8_t{1}) != forbidden_.end();
        update_sampleable();
        initial_ = nearest_allowed(start_);
        break;
      }
    }
  }

  /// What `change` (already applied) does to `state`: see the header comment.
  Affected affected(const Change& change, const State& state) const {
    if (is_terminal(state)) return Affected::none;
    const bool names_rock =
        change.kind == Change::Kind::rock_value || change.kind == Change::Kind::move_rock;
    if (names_rock && (change.rock < 0 || change.rock >= rock_count())) return Affected::none;
    Affected out = Affected::none;
    const std::uint32_t good = state.good & full_mask();
    const std::size_t cell = cell_index(state.row, state.col);
    switch (change.kind) {
      case Change::Kind::rock_value: {
        const std::uint32_t rock = 1U << change.rock;
        if ((good & rock) != 0) {
          out |= Affected::heuristic;
          if (rock_at_[cell] == change.rock) out |= Affected::reward;
        }
        break;
      }
      case Change::Kind::move_rock: {
        const std::uint32_t rock = 1U << change.rock;
        out |= Affected::observation;
        if ((good & rock) != 0) out |= Affected::heuristic;
        if ((rock_history_[cell] & rock) != 0) {
          out |= Affected::reward;
          if ((good & rock) != 0) out |= Affected::transition;
        }
        break;
      }
      case Change::Kind::forbid_cells:
      case Change::Kind::allow_cells: {
        const auto in = [&](int row, int col) {
          return row >= change.from.row && row <= change.to.row && col >= change.from.col &&
                 col <= change.to.col;
        };
        if (change.kind == Change::Kind::forbid_cells && in(state.row, state.col)) {
          return Affected::deleted;
        }
        if (in(state.row - 1, state.col) || in(state.row + 1, state.col) ||
            in(state.row, state.col - 1) || in(state.row, state.col + 1)) {
          out |= Affected::transition | Affected::reward;
        }
        for (std::uint32_t left = good; left != 0; left &= left - 1) {
          const RockSampleCell& rock = rocks_[static_cast<std::size_t>(std::countr_zero(left))];
          if (in(rock.row, rock.col)) {
            out |= Affected::heuristic;
            break;
          }
        }
        break;
      }
    }
    return out;
  }

  /// `state` with a rover on a forbidden cell moved to the nearest allowed
  /// cell, deterministically (header comment: the rover's cell is known); any
  /// other state as it is. No draw.
  State relocate(const State& state, Rng&) const {
    if (is_terminal(state) || !forbidden(state.row, state.col)) return state;
    const RockSampleCell to = nearest_allowed({state.row, state.col});
    return State{static_cast<std::int8_t>(to.row), static_cast<std::int8_t>(to.col), state.good};
  }

 private:
  struct Layout {
    int size;
    RockSampleCell start;
    std::vector<RockSampleCell> rocks;
  };

  explicit RockSample(Layout layout)
      : RockSample(layout.size, layout.start, std::move(layout.rocks)) {}

  static Layout standard_layout(int n, int k) {
    // clang-format off
    if (n == 7 && k == 8) {
      return {7, {3, 0}, {{0, 1}, {1, 5}, {2, 2}, {2, 3}, {3, 6}, {5, 0}, {5, 3}, {6, 2}}};
    }
    if (n == 11 && k == 11) {
      return {11,
              {5, 0},
              {{1, 9}, {2, 1}, {2, 3}, {2, 5}, {3, 0}, {6, 2}, {7, 0}, {7, 3}, {7, 4}, {7, 9},
               {9, 6}}};
    }
    if (n == 15 && k == 15) {
      // The layout of POMCP-derived code, e.g. `GiuMaz/XPOMCP`,
      // `active_pomcp/src/rocksample.cpp`, `Init_15_15`: start COORD(0, 7),
      // rocks COORD(x, y) (0,4) (0,11) (1,8) (2,4) (2,12) (3,9) (4,3) (5,14)
      // (6,0) (6,8) (9,3) (10,2) (11,7) (12,12) (14,9), with y pointing north.
      // Here row = 14 - y, col = x, in row-major order. TAPIR ships no 15 x 15
      // map, and the same file's 7 x 8 and 11 x 11 layouts are the ones above.
      return {15,
              {7, 0},
              {{0, 5}, {2, 2}, {2, 12}, {3, 0}, {5, 3}, {5, 14}, {6, 1}, {6, 6}, {7, 11},
               {10, 0}, {10, 2}, {11, 4}, {11, 9}, {12, 10}, {14, 6}}};
    }
    // clang-format on
    abt::detail::raise<InvalidArgument>("RockSample(" + std::to_string(n) + ", " +
                                        std::to_string(k) +
                                        "): no standard layout; the standard ones are (7, 8), "
                                        "(11, 11) and (15, 15), or give the positions explicitly");
  }

  static std::string cell_text(RockSampleCell cell) { return detail::cell_text(cell.row, cell.col); }

  void validate() const {
    if (size_ < 1 || size_ > kMaxSize) {
      abt::detail::raise<InvalidArgument>("RockSample: size " + std::to_string(size_) +
                                          " is outside [1, " + std::to_string(kMaxSize) + "]");
    }
    if (!in_grid(start_.row, start_.col)) {
      abt::detail::raise<InvalidArgument>("RockSample: start " + cell_text(start_) +
                                          " is outside the " + std::to_string(size_) + " x " +
                                          std::to_string(size_) + " grid");
    }
    if (rocks_.size() > static_cast<std::size_t>(kMaxRocks)) {
      abt::detail::raise<InvalidArgument>("RockSample: " + std::to_string(rocks_.size()) +
                                          " rocks, at most " + std::to_string(kMaxRocks) +
                                          " are supported");
    }
    for (std::size_t i = 0; i < rocks_.size(); ++i) {
      if (!in_grid(rocks_[i].row, rocks_[i].col)) {
        abt::detail::raise<InvalidArgument>("RockSample: rock " + std::to_string(i) + " at " +
                                            cell_text(rocks_[i]) + " is outside the grid");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (rocks_[j] == rocks_[i]) {
          abt::detail::raise<InvalidArgument>("RockSample: rocks " + std::to_string(j) + " and " +
                                              std::to_string(i) + " share the cell " +
                                              cell_text(rocks_[i]));
        }
      }
    }
  }

  void check_rock(int rock, const std::string& where) const {
    if (rock < 0 || rock >= rock_count()) {
      abt::detail::raise<InvalidArgument>(where + ": rock " + std::to_string(rock) +
                                          " does not exist (" + std::to_string(rock_count()) +
                                          " rocks)");
    }
  }

  void check_cell(RockSampleCell cell, const std::string& where) const {
    if (!in_grid(cell.row, cell.col)) {
      abt::detail::raise<InvalidArgument>(where + ": cell " + cell_text(cell) + " is outside the " +
                                          std::to_string(size_) + " x " + std::to_string(size_) +
                                          " grid");
    }
  }

  void validate(const Change& change) const {
    const std::string where = "abt::models::RockSample";
    switch (change.kind) {
      case Change::Kind::rock_value:
        check_rock(change.rock, where);
        if (!std::isfinite(change.value)) {
          abt::detail::raise<InvalidArgument>(where + ": the value " +
                                              std::to_string(change.value) + " of rock " +
                                              std::to_string(change.rock) + " is not finite");
        }
        return;
      case Change::Kind::move_rock: {
        check_rock(change.rock, where);
        check_cell(change.to, where);
        const int there = rock_at_[cell_index(change.to.row, change.to.col)];
        if (there >= 0 && there != change.rock) {
          abt::detail::raise<InvalidArgument>(where + ": rock " + std::to_string(change.rock) +
                                              " cannot move to " + cell_text(change.to) +
                                              ", which holds rock " + std::to_string(there));
        }
        if (forbidden(change.to.row, change.to.col)) {
          abt::detail::raise<InvalidArgument>(where + ": rock " + std::to_string(change.rock) +
                                              " cannot move to " + cell_text(change.to) +
                                              ", which is forbidden");
        }
        return;
      }
      case Change::Kind::forbid_cells:
      case Change::Kind::allow_cells: {
        check_cell(change.from, where);
        check_cell(change.to, where);
        if (change.from.row > change.to.row || change.from.col > change.to.col) {
          abt::detail::raise<InvalidArgument>(
              where + ": the rectangle from " + cell_text(change.from) + " to " +
              cell_text(change.to) + " is empty: from must not pass to in row or column");
        }
        if (change.kind == Change::Kind::forbid_cells) {
          bool any_left = false;
          for (int row = 0; row < size_ && !any_left; ++row) {
            for (int col = 0; col < size_ && !any_left; ++col) {
              const bool in = row >= change.from.row && row <= change.to.row &&
                              col >= change.from.col && col <= change.to.col;
              any_left = !in && !forbidden(row, col);
            }
          }
          if (!any_left) {
            abt::detail::raise<InvalidArgument>(
                where + ": forbidding the cells from " + cell_text(change.from) + " to " +
                cell_text(change.to) + " would leave no allowed cell");
          }
        }
        return;
      }
    }
    abt::detail::raise<InvalidArgument>(
        where + ": unknown change kind " +
        std::to_string(static_cast<int>(static_cast<std::uint8_t>(change.kind))));
  }

  bool in_grid(int row, int col) const {
    return row >= 0 && row < size_ && col >= 0 && col < size_;
  }

  std::size_t cell_index(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(size_) +
           static_cast<std::size_t>(col);
  }

  /// Whether a grid cell is forbidden; (row, col) must be on the grid.
  bool forbidden(int row, int col) const {
    return any_forbidden_ && forbidden_[cell_index(row, col)] != 0;
  }

  std::uint32_t full_mask() const { return (std::uint32_t{1} << rocks_.size()) - 1; }

  /// CHECK-`rock` from `state`'s cell: one draw.
  Observation read_rock(const State& state, std::size_t rock, Rng& rng) const {
    const double accuracy = efficiency_[cell_index(state.row, state.col) * rocks_.size() + rock];
    const bool truthful = bernoulli(rng, accuracy);
    const bool reads_good = state.is_good(static_cast<int>(rock)) == truthful;
    return reads_good ? Observation::kGood : Observation::kBad;
  }

  /// The first allowed cell of a breadth-first search from `from` over the
  /// whole grid, neighbours in the order N, E, S, W; `from` itself if allowed.
  RockSampleCell nearest_allowed(RockSampleCell from) const {
    if (!forbidden(from.row, from.col)) return from;
    std::vector<std::uint8_t> seen(forbidden_.size(), 0);
    std::vector<RockSampleCell> queue{from};
    seen[cell_index(from.row, from.col)] = 1;
    constexpr int kDr[4] = {-1, 0, 1, 0};
    constexpr int kDc[4] = {0, 1, 0, -1};
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const RockSampleCell at = queue[head];
      if (!forbidden(at.row, at.col)) return at;
      for (int d = 0; d < 4; ++d) {
        const RockSampleCell next{at.row + kDr[d], at.col + kDc[d]};
        if (!in_grid(next.row, next.col) || seen[cell_index(next.row, next.col)] != 0) continue;
        seen[cell_index(next.row, next.col)] = 1;
        queue.push_back(next);
      }
    }
    return from;  // not reached: validation keeps an allowed cell
  }

  void update_sampleable() {
    sampleable_ = 0;
    for (std::size_t i = 0; i < rocks_.size(); ++i) {
      if (!forbidden(rocks_[i].row, rocks_[i].col)) sampleable_ |= 1U << i;
    }
  }

  void update_reward_range() {
    range_ = RewardRange{kIllegalReward, std::max(kExitReward, kGoodRockReward)};
    for (const double value : rock_reward_) {
      range_.min = std::min(range_.min, value);
      range_.max = std::max(range_.max, value);
    }
  }

  /// V(rock `just` was just sampled, `good` good rocks left): the table entry.
  double after_sampling(int just, std::uint32_t good) const {
    return rock_value_[(static_cast<std::size_t>(just) << rocks_.size()) + good];
  }

  void build_tables() {
    const std::size_t cells = static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_);
    const std::size_t k = rocks_.size();
    rock_at_.assign(cells, -1);
    for (std::size_t i = 0; i < k; ++i) {
      rock_at_[cell_index(rocks_[i].row, rocks_[i].col)] = static_cast<std::int8_t>(i);
    }

    efficiency_.resize(cells * k);
    for (int row = 0; row < size_; ++row) {
      for (int col = 0; col < size_; ++col) {
        for (std::size_t i = 0; i < k; ++i) {
          const double distance = std::hypot(row - rocks_[i].row, col - rocks_[i].col);
          efficiency_[cell_index(row, col) * k + i] =
              (1.0 + std::pow(2.0, -distance / kHalfEfficiencyDistance)) * 0.5;
        }
      }
    }

    action_storage_.clear();
    action_begin_.assign(cells + 1, 0);
    for (int row = 0; row < size_; ++row) {
      for (int col = 0; col < size_; ++col) {
        action_begin_[cell_index(row, col)] = static_cast<std::uint32_t>(action_storage_.size());
        if (row > 0) action_storage_.push_back(Action::north());
        action_storage_.push_back(Action::east());
        if (row < size_ - 1) action_storage_.push_back(Action::south());
        if (col > 0) action_storage_.push_back(Action::west());
        if (rock_at_[cell_index(row, col)] >= 0) action_storage_.push_back(Action::sample());
        for (std::size_t i = 0; i < k; ++i) {
          action_storage_.push_back(Action::check(static_cast<int>(i)));
        }
      }
    }
    action_begin_[cells] = static_cast<std::uint32_t>(action_storage_.size());
  }

  /// Reward timing, with the first step undiscounted: a good rock d moves away
  /// is sampled on step d + 1, so its value counts gamma^d, and the value after
  /// it gamma^(d + 1); from column c the exit is entered on move size - c, so
  /// its +10 counts gamma^(size - c - 1).
  void solve_fully_observed() {
    const std::size_t k = rocks_.size();
    discount_powers_.resize(2 * static_cast<std::size_t>(size_) + 1);
    discount_powers_[0] = 1.0;
    for (std::size_t d = 1; d < discount_powers_.size(); ++d) {
      discount_powers_[d] = discount_powers_[d - 1] * kDiscount;
    }
    exit_value_.resize(static_cast<std::size_t>(size_));
    for (int col = 0; col < size_; ++col) {
      exit_value_[static_cast<std::size_t>(col)] =
          kExitReward * discount_powers_[static_cast<std::size_t>(size_ - col - 1)];
    }

    // Sets are visited in increasing order, so S \ {j} (smaller) is ready
    // before S needs it. Entries with `just` in S are never read and stay 0.
    const std::size_t subsets = std::size_t{1} << k;
    rock_value_.assign(k * subsets, 0.0);
    for (std::uint32_t set = 0; set < subsets; ++set) {
      for (std::size_t just = 0; just < k; ++just) {
        if ((set >> just) & 1U) continue;
        const RockSampleCell& from = rocks_[just];
        double best = exit_value_[static_cast<std::size_t>(from.col)];
        for (std::uint32_t left = set; left != 0; left &= left - 1) {
          const int j = std::countr_zero(left);
          const RockSampleCell& to = rocks_[static_cast<std::size_t>(j)];
          const int distance = std::abs(from.row - to.row) + std::abs(from.col - to.col);
          best = std::max(best, discount_powers_[static_cast<std::size_t>(distance)] *
                                    (rock_reward_[static_cast<std::size_t>(j)] +
                                     kDiscount * after_sampling(j, set & ~(1U << j))));
        }
        rock_value_[(just << k) + set] = best;
      }
    }
  }

  int size_;
  RockSampleCell start_;
  RockSampleCell initial_;  ///< start_, or its nearest allowed cell once forbidden
  std::vector<RockSampleCell> rocks_;
  std::vector<double> rock_reward_;          ///< per rock: the reward of sampling it good
  std::vector<std::uint8_t> forbidden_;      ///< per cell: 1 if forbidden
  bool any_forbidden_ = false;               ///< whether any forbidden_ entry is 1
  std::vector<std::uint16_t> rock_history_;  ///< per cell: the rocks that were ever there
  std::uint32_t sampleable_ = 0;             ///< the rocks on allowed cells
  RewardRange range_;
  std::vector<std::int8_t> rock_at_;         ///< per cell: the rock there, or -1
  std::vector<double> efficiency_;           ///< per (cell, rock): CHECK accuracy
  std::vector<Action> action_storage_;       ///< the legal actions of every cell, back to back
  std::vector<std::uint32_t> action_begin_;  ///< per cell, then one past the end
  std::vector<double> discount_powers_;      ///< gamma^d for d in [0, 2 size]
  std::vector<double> exit_value_;           ///< per column: the value of walking out
  std::vector<double> rock_value_;           ///< per (rock just sampled, good set): V
};

}  // namespace abt::models

template <>
struct std::hash<abt::models::RockSampleState> {
  std::size_t operator()(const abt::models::RockSampleState& s) const noexcept {
    std::size_t seed = 0;
    abt::hash_combine(seed, (static_cast<std::size_t>(static_cast<std::uint8_t>(s.row)) << 8) |
                                static_cast<std::uint8_t>(s.col));
    abt::hash_combine(seed, s.good);
    return seed;
  }
};

template <>
struct std::hash<abt::models::RockSampleAction> {
  std::size_t operator()(const abt::models::RockSampleAction& a) const noexcept {
    return (static_cast<std::size_t>(a.kind) << 8) | a.rock;
  }
};

template <>
struct std::hash<abt::models::RockSampleObservation> {
  std::size_t operator()(abt::models::RockSampleObservation o) const noexcept {
    return static_cast<std::size_t>(o);
  }
};

static_assert(abt::check_model<abt::models::RockSample>());
static_assert(abt::HasHeuristic<abt::models::RockSample>);
static_assert(abt::HasRewardRange<abt::models::RockSample>);
static_assert(std::is_trivially_copyable_v<abt::models::RockSampleState>);
static_assert(abt::HasTransitionProbability<abt::models::RockSample>);
static_assert(abt::check_changeable_model<abt::models::RockSample>());
static_assert(abt::HasRelocation<abt::models::RockSample>);
