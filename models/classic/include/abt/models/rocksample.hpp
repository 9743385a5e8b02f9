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
/// paths) and nothing else pays. It is computed once in the constructor by
/// dynamic programming over (rock just sampled, set of good rocks left),
/// k * 2^k values, so that valuing a leaf costs O(k): the solver asks for it at
/// every new leaf.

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

#include "abt/errors.hpp"
#include "abt/model.hpp"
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

class RockSample {
 public:
  using State = RockSampleState;
  using Action = RockSampleAction;
  using Observation = RockSampleObservation;

  static constexpr int kMaxRocks = 16;  ///< the width of RockSampleState::good
  static constexpr int kMaxSize = 100;
  static constexpr int kMaxSteps = 150;
  static constexpr double kGoodRockReward = 10.0;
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
      : size_(size), start_(start), rocks_(std::move(rocks)) {
    validate();
    build_tables();
    solve_fully_observed();
  }

  int size() const { return size_; }
  int exit_column() const { return size_; }
  int rock_count() const { return static_cast<int>(rocks_.size()); }
  RockSampleCell start() const { return start_; }
  std::span<const RockSampleCell> rocks() const { return rocks_; }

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
    return State{static_cast<std::int8_t>(start_.row), static_cast<std::int8_t>(start_.col),
                 static_cast<std::uint16_t>(good)};
  }

  bool is_terminal(const State& state) const { return state.col >= size_; }

  /// The legal actions at the rover's cell: the moves that stay on the grid
  /// (east always, into the exit from the last column), SAMPLE on a rock's
  /// cell, and CHECK for every rock. Empty once terminal. The rover's cell is
  /// known from the history, so this depends only on what the agent knows.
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
        if (state.row == 0) {
          out.reward = kIllegalReward;
        } else {
          --out.next_state.row;
        }
        break;
      case Action::Kind::kSouth:
        if (state.row == size_ - 1) {
          out.reward = kIllegalReward;
        } else {
          ++out.next_state.row;
        }
        break;
      case Action::Kind::kWest:
        if (state.col == 0) {
          out.reward = kIllegalReward;
        } else {
          --out.next_state.col;
        }
        break;
      case Action::Kind::kEast:
        ++out.next_state.col;
        if (out.next_state.col == size_) {
          out.reward = kExitReward;
          out.terminal = true;
        }
        break;
      case Action::Kind::kSample: {
        const int rock = rock_at_[cell_index(state.row, state.col)];
        if (rock < 0) {
          out.reward = kIllegalReward;
        } else {
          out.reward = state.is_good(rock) ? kGoodRockReward : kBadRockReward;
          out.next_state.good = static_cast<std::uint16_t>(state.good & ~(1U << rock));
        }
        break;
      }
      case Action::Kind::kCheck: {
        if (action.rock >= rocks_.size()) {
          out.reward = kIllegalReward;
          break;
        }
        const double accuracy =
            efficiency_[cell_index(state.row, state.col) * rocks_.size() + action.rock];
        const bool truthful = bernoulli(rng, accuracy);
        const bool reads_good = state.is_good(action.rock) == truthful;
        out.observation = reads_good ? Observation::kGood : Observation::kBad;
        break;
      }
    }
    return out;
  }

  /// The fully observed optimal value (header comment): the best of leaving
  /// now and of going to sample each good rock first, each read from the table.
  double heuristic_value(const State& state) const {
    if (is_terminal(state)) return 0.0;
    const std::uint32_t good = state.good & full_mask();
    double best = exit_value_[static_cast<std::size_t>(state.col)];
    for (std::uint32_t left = good; left != 0; left &= left - 1) {
      const int j = std::countr_zero(left);
      const RockSampleCell& rock = rocks_[static_cast<std::size_t>(j)];
      const int distance = std::abs(state.row - rock.row) + std::abs(state.col - rock.col);
      const double value = discount_powers_[static_cast<std::size_t>(distance)] *
                           (kGoodRockReward + kDiscount * after_sampling(j, good & ~(1U << j)));
      best = std::max(best, value);
    }
    return best;
  }

  RewardRange reward_range() const { return {kIllegalReward, kGoodRockReward}; }

 private:
  struct Layout {
    int size;
    RockSampleCell start;
    std::vector<RockSampleCell> rocks;
  };

  explicit RockSample(Layout layout)
      : RockSample(layout.size, layout.start, std::move(layout.rocks)) {}

  static Layout standard_layout(int n, int k) {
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
    abt::detail::raise<InvalidArgument>("RockSample(" + std::to_string(n) + ", " +
                                   std::to_string(k) +
                                   "): no standard layout; the standard ones are (7, 8), "
                                   "(11, 11) and (15, 15), or give the positions explicitly");
  }

  static std::string cell_text(RockSampleCell cell) {
    // Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) on
    // "(" + std::string.
    std::string text = "(";
    text += std::to_string(cell.row);
    text += ", ";
    text += std::to_string(cell.col);
    text += ")";
    return text;
  }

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

  bool in_grid(int row, int col) const {
    return row >= 0 && row < size_ && col >= 0 && col < size_;
  }

  std::size_t cell_index(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(size_) +
           static_cast<std::size_t>(col);
  }

  std::uint32_t full_mask() const { return (std::uint32_t{1} << rocks_.size()) - 1; }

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
  /// is sampled on step d + 1, so its +10 counts gamma^d, and the value after it
  /// gamma^(d + 1); from column c the exit is entered on move size - c, so its
  /// +10 counts gamma^(size - c - 1).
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
                                    (kGoodRockReward +
                                     kDiscount * after_sampling(j, set & ~(1U << j))));
        }
        rock_value_[(just << k) + set] = best;
      }
    }
  }

  int size_;
  RockSampleCell start_;
  std::vector<RockSampleCell> rocks_;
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
