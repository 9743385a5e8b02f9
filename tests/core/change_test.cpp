// Model changes (Solver::apply_changes): hand-checked repairs on small models,
// and the property test: after random sequences of changes, the repaired tree
// equals the reference (every episode checked without the index, statistics
// recomputed from scratch), its bookkeeping is consistent, every stored reward
// is the changed model's, and no entry holds a deleted state.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "abt/abt.hpp"

namespace abt::detail {

/// The tests' view of a solver's tree.
template <class S>
struct SolverInspector {
  struct NodeStats {
    double total;
    std::uint32_t visits;
  };
  static const auto& tree(const S& solver) { return solver.search_.tree; }
  static std::vector<NodeStats> action_stats(const S& solver) {
    std::vector<NodeStats> out;
    for (std::size_t i = 0; i < tree(solver).action_nodes.size(); ++i) {
      out.push_back({tree(solver).action_nodes[i].total, tree(solver).action_nodes[i].visits});
    }
    return out;
  }
  static std::size_t belief_count(const S& solver) { return tree(solver).beliefs.size(); }
  /// Each live history as its sequence of (state, belief) pairs.
  static std::vector<std::vector<std::pair<typename S::State, std::uint32_t>>> histories(
      const S& solver) {
    const auto& t = tree(solver);
    std::vector<std::vector<std::pair<typename S::State, std::uint32_t>>> out;
    for (std::uint32_t start : t.histories) {
      auto& h = out.emplace_back();
      for (std::uint32_t i = start, last = t.episode_end(start); i <= last; ++i) {
        h.emplace_back(t.pool[t.entries[i].state], t.entries[i].belief);
      }
    }
    return out;
  }
  /// Calls f(state, action, reward, next_state) for every stored step.
  template <class F>
  static void for_each_step(const S& solver, F&& f) {
    const auto& t = tree(solver);
    for (std::uint32_t start : t.histories) {
      for (std::uint32_t i = start, last = t.episode_end(start); i < last; ++i) {
        const auto& e = t.entries[i];
        f(t.pool[e.state], t.actions[e.action_node], e.reward, t.pool[t.entries[i + 1].state]);
      }
    }
  }
  /// Adds `delta` to the return sum of action node `i`, as a bookkeeping slip would.
  static void add_to_total(S& solver, std::size_t i, double delta) {
    solver.search_.tree.action_nodes[i].total += delta;
  }
  template <class F>
  static void for_each_state(const S& solver, F&& f) {
    const auto& t = tree(solver);
    for (std::uint32_t start : t.histories) {
      for (std::uint32_t i = start, last = t.episode_end(start); i <= last; ++i) {
        f(t.pool[t.entries[i].state]);
      }
    }
  }
};

}  // namespace abt::detail

namespace {

using abt::Affected;
using abt::bernoulli;
using abt::InvalidArgument;
using abt::Rng;
using abt::Step;
using abt::uniform_index;

/// A walk on a line of cells: the agent knows where it is and looks for a
/// hidden goal cell. Moves slip (stay) with a per-cell probability; arriving
/// in a cell observes whether the goal is there, flipped with a per-cell
/// noise; leaving a cell pays its reward; `declare` ends the episode (+10 at
/// the goal, -5 elsewhere). Changes touch each part of the dynamics.
struct Walk {
  static constexpr int kCells = 8;
  struct State {
    int pos = 0;
    int goal = 0;
    bool done = false;
    friend bool operator==(const State&, const State&) = default;
  };
  using Action = int;  // 0 left, 1 right, 2 declare
  struct Observation {
    int pos = 0;
    bool at_goal = false;
    friend bool operator==(const Observation&, const Observation&) = default;
  };
  struct Change {
    enum class Kind { block, unblock, reward, slip, noise, heuristic } kind;
    int cell = 0;
    double value = 0.0;
  };

  std::array<bool, kCells> blocked{};
  std::array<double, kCells> step_reward{-1, -1, -1, -1, -1, -1, -1, -1};
  std::array<double, kCells> slip{0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  std::array<double, kCells> noise{0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
  double heuristic_scale = 1.0;

  double discount() const { return 0.95; }
  int free_cell(Rng& rng) const {
    std::array<int, kCells> free{};
    int n = 0;
    for (int c = 0; c < kCells; ++c) {
      if (!blocked[c]) free[n++] = c;
    }
    return free[uniform_index(rng, n)];
  }
  State sample_initial_state(Rng& rng) const {
    const int pos = free_cell(rng);
    return State{pos, free_cell(rng), false};
  }
  bool is_terminal(const State& s) const { return s.done; }
  std::span<const Action> actions(const State&) const {
    static constexpr std::array<Action, 3> kActions{0, 1, 2};
    return kActions;
  }
  State next_state(const State& s, const Action& a, Rng& rng) const {
    if (a == 2) return State{s.pos, s.goal, true};
    if (bernoulli(rng, slip[s.pos])) return s;
    const int to = s.pos + (a == 0 ? -1 : 1);
    if (to < 0 || to >= kCells || blocked[to]) return s;
    return State{to, s.goal, false};
  }
  Observation observe(const State& next, const Action&, Rng& rng) const {
    if (next.done) return Observation{-1, false};
    return Observation{next.pos, (next.goal == next.pos) != bernoulli(rng, noise[next.pos])};
  }
  double reward(const State& s, const Action& a, const State&) const {
    if (a == 2) return s.pos == s.goal ? 10.0 : -5.0;
    return step_reward[s.pos];
  }
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    State next = next_state(s, a, rng);
    Observation o = observe(next, a, rng);
    return {next, o, reward(s, a, next), next.done};
  }
  double heuristic_value(const State& s) const {
    return s.done ? 0.0 : heuristic_scale * (5.0 - std::abs(s.pos - s.goal));
  }

  void apply_change(const Change& c) {
    if (c.kind != Change::Kind::heuristic && (c.cell < 0 || c.cell >= kCells)) {
      throw InvalidArgument("Walk: cell " + std::to_string(c.cell) + " is outside the line");
    }
    switch (c.kind) {
      case Change::Kind::block: {
        int free = 0;
        for (int i = 0; i < kCells; ++i) free += !blocked[i] && i != c.cell;
        if (free < 2) throw InvalidArgument("Walk: blocking would leave one free cell");
        blocked[c.cell] = true;
        break;
      }
      case Change::Kind::unblock:
        blocked[c.cell] = false;
        break;
      case Change::Kind::reward:
        step_reward[c.cell] = c.value;
        break;
      case Change::Kind::slip:
        slip[c.cell] = c.value;
        break;
      case Change::Kind::noise:
        noise[c.cell] = c.value;
        break;
      case Change::Kind::heuristic:
        heuristic_scale = c.value;
        break;
    }
  }
  Affected affected(const Change& c, const State& s) const {
    switch (c.kind) {
      case Change::Kind::block:
        if (s.pos == c.cell || s.goal == c.cell) return Affected::deleted;
        return std::abs(s.pos - c.cell) == 1 ? Affected::transition : Affected::none;
      case Change::Kind::unblock:
        return std::abs(s.pos - c.cell) == 1 ? Affected::transition : Affected::none;
      case Change::Kind::reward:
        return s.pos == c.cell ? Affected::reward : Affected::none;
      case Change::Kind::slip:
        return s.pos == c.cell ? Affected::transition : Affected::none;
      case Change::Kind::noise:
        return s.pos == c.cell ? Affected::observation : Affected::none;
      case Change::Kind::heuristic:
        return Affected::heuristic;
    }
    return Affected::none;
  }
  State relocate(const State& s, Rng&) const {
    auto nearest = [&](int cell) {
      for (int d = 0; d < kCells; ++d) {
        if (cell - d >= 0 && !blocked[cell - d]) return cell - d;
        if (cell + d < kCells && !blocked[cell + d]) return cell + d;
      }
      return cell;
    };
    return State{nearest(s.pos), nearest(s.goal), s.done};
  }
};

/// The same walk without `relocate`, so deleted root particles are replaced
/// by copies of the survivors.
struct WalkWithoutRelocation : Walk {
  State relocate(const State&, Rng&) const = delete;
};

/// The same walk with its transition probabilities, so that a changed step
/// keeps its stored next state when the new model allows it (the coupling).
struct CoupledWalk : Walk {
  double transition_probability(const State& s, const Action& a, const State& next) const {
    if (a == 2) return next == State{s.pos, s.goal, true} ? 1.0 : 0.0;
    if (next.done || next.goal != s.goal) return 0.0;
    const int to = s.pos + (a == 0 ? -1 : 1);
    const bool open = to >= 0 && to < kCells && !blocked[to];
    if (!open) return next.pos == s.pos ? 1.0 : 0.0;
    if (next.pos == s.pos) return slip[s.pos];
    return next.pos == to ? 1.0 - slip[s.pos] : 0.0;
  }
};

}  // namespace

template <>
struct std::hash<Walk::State> {
  std::size_t operator()(const Walk::State& s) const noexcept {
    return static_cast<std::size_t>(s.pos * 64 + s.goal * 2 + (s.done ? 1 : 0));
  }
};
template <>
struct std::hash<Walk::Observation> {
  std::size_t operator()(const Walk::Observation& o) const noexcept {
    return static_cast<std::size_t>((o.pos + 1) * 2 + (o.at_goal ? 1 : 0));
  }
};

namespace {

static_assert(abt::ChangeableModel<Walk>);
static_assert(abt::HasRelocation<Walk>);
static_assert(!abt::HasRelocation<WalkWithoutRelocation>);
static_assert(abt::HasTransitionProbability<CoupledWalk>);
static_assert(!abt::HasTransitionProbability<Walk>);

using Kind = Walk::Change::Kind;
template <class M>
using Inspector = abt::detail::SolverInspector<abt::Solver<M>>;

abt::SolverOptions walk_options(std::uint64_t seed) {
  abt::SolverOptions o;
  o.seed = seed;
  o.exploration = 5.0;
  o.max_depth = 12;
  o.initial_particles = 200;
  o.min_particles = 200;
  return o;
}

/// Every stored step's reward is what the current model gives.
template <class M>
void expect_rewards_current(const abt::Solver<M>& solver) {
  std::size_t steps = 0;
  Inspector<M>::for_each_step(solver, [&](const auto& s, int a, double r, const auto& next) {
    ++steps;
    EXPECT_DOUBLE_EQ(r, solver.model().reward(s, a, next)) << "pos " << s.pos << " action " << a;
  });
  EXPECT_GT(steps, 0U);
}

template <class M>
void expect_same_trees(const abt::Solver<M>& a, const abt::Solver<M>& b) {
  ASSERT_EQ(Inspector<M>::belief_count(a), Inspector<M>::belief_count(b));
  const auto sa = Inspector<M>::action_stats(a);
  const auto sb = Inspector<M>::action_stats(b);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    ASSERT_EQ(sa[i].visits, sb[i].visits) << "action node " << i;
    ASSERT_NEAR(sa[i].total, sb[i].total, 1e-9 * std::max(1.0, std::abs(sb[i].total)))
        << "action node " << i;
  }
  ASSERT_EQ(Inspector<M>::histories(a), Inspector<M>::histories(b));
}

Walk::Change random_change(abt::Rng& rng, const Walk& model) {
  const auto kind = static_cast<Kind>(abt::uniform_index(rng, 6));
  const int cell = static_cast<int>(abt::uniform_index(rng, Walk::kCells));
  switch (kind) {
    case Kind::block: {
      int free = 0;
      for (bool b : model.blocked) free += !b;
      if (free <= 3) return {Kind::unblock, cell, 0.0};
      return {kind, cell, 0.0};
    }
    case Kind::unblock:
      return {kind, cell, 0.0};
    case Kind::reward:
      return {kind, cell, abt::uniform_real(rng, -3.0, 1.0)};
    case Kind::slip:
      return {kind, cell, abt::uniform_real(rng, 0.0, 0.9)};
    case Kind::noise:
      return {kind, cell, abt::uniform_real(rng, 0.0, 0.5)};
    case Kind::heuristic:
      return {kind, 0, abt::uniform_real(rng, 0.0, 2.0)};
  }
  return {Kind::heuristic, 0, 1.0};
}

// ---- the property test ------------------------------------------------------

template <class M>
void run_property(std::uint64_t seed, abt::LeafValuation leaf) {
  abt::SolverOptions options = walk_options(seed);
  options.leaf = leaf;
  abt::Solver<M> repaired(M{}, options);
  abt::Solver<M> reference(M{}, options);
  abt::Rng rng(abt::derive_seed(seed, 99));
  abt::Rng world(abt::derive_seed(seed, 7));
  typename M::State truth = repaired.model().sample_initial_state(world);
  repaired.improve(abt::Budget::episodes(400));
  reference.improve(abt::Budget::episodes(400));
  std::size_t repaired_total = 0;
  std::size_t kept_total = 0;
  for (int round = 0; round < 8; ++round) {
    std::vector<Walk::Change> batch;
    const std::size_t n = 1 + abt::uniform_index(rng, 2);
    Walk trial = repaired.model();
    for (std::size_t i = 0; i < n; ++i) {
      batch.push_back(random_change(rng, trial));
      trial.apply_change(batch.back());
    }
    const abt::ChangeResult a = repaired.apply_changes(batch, abt::ChangeHandling::repair);
    const abt::ChangeResult b = reference.apply_changes(batch, abt::ChangeHandling::replay);
    SCOPED_TRACE("seed " + std::to_string(seed) + " round " + std::to_string(round));
    EXPECT_EQ(a.entries_affected, b.entries_affected);
    EXPECT_EQ(a.episodes_repaired, b.episodes_repaired);
    EXPECT_EQ(a.episodes_kept, b.episodes_kept);
    EXPECT_EQ(a.episodes_rerouted, b.episodes_rerouted);
    EXPECT_EQ(a.episodes_removed, b.episodes_removed);
    repaired_total += a.episodes_repaired;
    kept_total += a.episodes_kept;
    expect_same_trees(repaired, reference);
    abt::detail::check_consistency(repaired);
    abt::detail::check_consistency(reference);
    expect_rewards_current(repaired);
    Inspector<M>::for_each_state(repaired, [&](const auto& s) {
      for (const Walk::Change& c : batch) {
        EXPECT_FALSE(abt::has(repaired.model().affected(c, s), abt::Affected::deleted))
            << "pos " << s.pos << " goal " << s.goal;
      }
    });
    // Planning goes on from the repaired trees, and now and then the agent
    // acts.
    repaired.improve(abt::Budget::episodes(150));
    reference.improve(abt::Budget::episodes(150));
    if (round % 3 == 2 && !truth.done) {
      for (const Walk::Change& c : batch) {
        if (abt::has(repaired.model().affected(c, truth), abt::Affected::deleted)) {
          truth = static_cast<const Walk&>(repaired.model()).relocate(truth, world);
        }
      }
      const auto action = repaired.best_action();
      ASSERT_TRUE(action.has_value());
      if (*action == 2) continue;  // keep the episode going
      const auto st = repaired.model().step(truth, *action, world);
      truth = st.next_state;
      const auto ua = repaired.update(*action, st.observation);
      const auto ub = reference.update(*action, st.observation);
      EXPECT_EQ(ua.status, ub.status);
      expect_same_trees(repaired, reference);
    }
  }
  // Each change touches a cell or two: some episodes must survive untouched.
  EXPECT_GT(kept_total, 0U);
  EXPECT_GT(repaired_total, 0U);
}

TEST(ChangeProperty, RepairEqualsReferenceWithHeuristicLeaves) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed)
    run_property<Walk>(seed, abt::LeafValuation::heuristic);
}

TEST(ChangeProperty, RepairEqualsReferenceWithRolloutLeaves) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    run_property<Walk>(seed, abt::LeafValuation::rollout);
}

TEST(ChangeProperty, RepairEqualsReferenceWithTransitionProbabilities) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    run_property<CoupledWalk>(seed, abt::LeafValuation::heuristic);
  }
}

TEST(ChangeProperty, RepairEqualsReferenceWithoutRelocation) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    run_property<WalkWithoutRelocation>(seed, abt::LeafValuation::heuristic);
  }
}

// ---- hand-checked repairs ---------------------------------------------------

/// A deterministic walk: no slip, no noise, so every episode is predictable.
Walk exact_walk() {
  Walk m;
  m.slip.fill(0.0);
  m.noise.fill(0.0);
  return m;
}

TEST(ApplyChanges, RewardChangeIsRepairedInPlaceAndMatchesRecomputation) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(3));
  solver.improve(abt::Budget::episodes(500));
  const auto before = solver.stats();
  const std::vector<Walk::Change> change{{Kind::reward, 4, -3.0}};
  const abt::ChangeResult r = solver.apply_changes(change);
  EXPECT_GT(r.states_affected, 0U);
  EXPECT_GT(r.episodes_repaired, 0U);
  EXPECT_EQ(r.episodes_rerouted, 0U);
  EXPECT_EQ(r.episodes_removed, 0U);
  EXPECT_EQ(r.model_steps, 0U) << "a reward change needs no simulation";
  // Mended in place: no entry was added.
  EXPECT_EQ(solver.stats().history_entries, before.history_entries);
  abt::detail::check_consistency(solver);
  expect_rewards_current(solver);
}

TEST(ApplyChanges, BlockedCellsAreRemovedFromEveryHistoryAndTheRootIsRefilled) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(4));
  solver.improve(abt::Budget::episodes(800));
  const std::size_t particles = solver.stats().root_particles;
  const std::vector<Walk::Change> change{{Kind::block, 3, 0.0}, {Kind::block, 4, 0.0}};
  const abt::ChangeResult r = solver.apply_changes(change);
  EXPECT_GT(r.episodes_removed, 0U);
  // Before the first update the root is the initial belief: each dropped
  // episode's start is replaced by a fresh draw from it.
  EXPECT_EQ(r.particles_resampled, r.episodes_removed);
  EXPECT_EQ(r.root_particles, particles);
  abt::detail::check_consistency(solver);
  Inspector<Walk>::for_each_state(solver, [](const Walk::State& s) {
    EXPECT_NE(s.pos, 3);
    EXPECT_NE(s.pos, 4);
    EXPECT_NE(s.goal, 3);
    EXPECT_NE(s.goal, 4);
  });
  // The solver plans on: moves into the wall now leave the agent in place.
  solver.improve(abt::Budget::episodes(200));
  abt::detail::check_consistency(solver);
}

TEST(ApplyChanges, NoiseChangeReroutesEpisodes) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(5));
  solver.improve(abt::Budget::episodes(800));
  const std::vector<Walk::Change> change{{Kind::noise, 2, 1.0}};  // always wrong now
  const abt::ChangeResult r = solver.apply_changes(change);
  // A certain flip sends the episodes that arrive in cell 2 down the other
  // branch; those that ended the walk there observe nothing and stay.
  EXPECT_GT(r.episodes_rerouted, 0U);
  EXPECT_LE(r.episodes_rerouted, r.episodes_repaired);
  abt::detail::check_consistency(solver);
}

TEST(CheckConsistency, NamesAReturnSumThatTheEpisodesDoNotGive) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(6));
  solver.improve(abt::Budget::episodes(300));
  abt::detail::check_consistency(solver);
  Inspector<Walk>::add_to_total(solver, 0, 1.0);
  try {
    abt::detail::check_consistency(solver);
    FAIL() << "the slip went unnoticed";
  } catch (const abt::LogicError& e) {
    EXPECT_NE(std::string(e.what()).find("check_consistency: action node 0 holds the return sum"),
              std::string::npos)
        << e.what();
  }
}

/// What `move_right` saw.
struct MovedRight {
  Walk::Observation observation;
  abt::UpdateStatus status;
};

/// Moves right from a stored particle that does not reach the goal there, and
/// updates the solver with the observation (so "not at the goal").
MovedRight move_right(abt::Solver<Walk>& solver, std::uint64_t seed) {
  Walk::State s0;
  for (const Walk::State& s : solver.root_particles()) {
    if (s.pos <= 5 && s.goal != s.pos + 1) s0 = s;
  }
  abt::Rng rng(seed);
  const auto st = solver.model().step(s0, 1, rng);
  return {st.observation, solver.update(1, st.observation).status};
}

TEST(ApplyChanges, AfterAnUpdateDeletedParticlesAreRelocated) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(6));
  solver.improve(abt::Budget::episodes(500));
  const MovedRight st = move_right(solver, 1);
  ASSERT_NE(st.status, abt::UpdateStatus::depleted);
  const std::size_t particles = solver.stats().root_particles;
  // Block a cell that some particle's goal is in, but not the agent's cell.
  int goal_cell = -1;
  for (const Walk::State& s : solver.root_particles()) {
    if (s.goal != st.observation.pos) goal_cell = s.goal;
  }
  ASSERT_GE(goal_cell, 0);
  const std::vector<Walk::Change> change{{Kind::block, goal_cell, 0.0}};
  const abt::ChangeResult r = solver.apply_changes(change);
  EXPECT_GT(r.particles_resampled, 0U);
  EXPECT_EQ(r.root_particles, particles);
  for (const Walk::State& s : solver.root_particles()) {
    EXPECT_NE(s.goal, goal_cell);
    EXPECT_EQ(s.pos, st.observation.pos) << "relocation keeps what was observed";
  }
  abt::detail::check_consistency(solver);
}

TEST(ApplyChanges, RebuildKeepsTheRootParticlesAndRerunsAsManyEpisodes) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(7));
  solver.improve(abt::Budget::episodes(300));
  const std::vector<Walk::Change> change{{Kind::reward, 1, -2.0}};
  const abt::ChangeResult r = solver.apply_changes(change, abt::ChangeHandling::rebuild);
  EXPECT_EQ(r.episodes_rerun, 300U);
  abt::detail::check_consistency(solver);
  expect_rewards_current(solver);
}

TEST(ApplyChanges, RebuildAfterAnUpdateRunsEachEpisodeAgainFromItsStart) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(12));
  solver.improve(abt::Budget::episodes(600));
  const MovedRight st = move_right(solver, 2);
  ASSERT_NE(st.status, abt::UpdateStatus::depleted);
  solver.improve(abt::Budget::episodes(400));
  const auto before = solver.root_particles();
  const std::vector<Walk::Change> change{{Kind::reward, st.observation.pos, -2.0}};
  const abt::ChangeResult r = solver.apply_changes(change, abt::ChangeHandling::rebuild);
  EXPECT_GT(r.episodes_rerun, 400U);
  EXPECT_EQ(r.episodes_removed, before.size());
  EXPECT_EQ(r.root_particles, before.size()) << "as many histories as before, no more";
  auto after = solver.root_particles();
  auto sorted = before;
  auto key = [](const Walk::State& a, const Walk::State& b) {
    return std::tie(a.pos, a.goal, a.done) < std::tie(b.pos, b.goal, b.done);
  };
  std::sort(sorted.begin(), sorted.end(), key);
  std::sort(after.begin(), after.end(), key);
  EXPECT_EQ(after, sorted) << "the same start states";
  abt::detail::check_consistency(solver);
  expect_rewards_current(solver);
}

TEST(ApplyChanges, ARejectedChangeLeavesTheSolverAsItWas) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(8));
  solver.improve(abt::Budget::episodes(300));
  const auto before = Inspector<Walk>::histories(solver);
  const std::vector<Walk::Change> changes{{Kind::reward, 2, -2.0}, {Kind::slip, 11, 0.5}};
  try {
    solver.apply_changes(changes);
    FAIL() << "the bad cell was accepted";
  } catch (const abt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cell 11"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Inspector<Walk>::histories(solver), before);
  EXPECT_EQ(solver.model().step_reward[2], -1.0) << "the first change must not have been kept";
  abt::detail::check_consistency(solver);
}

TEST(ApplyChanges, NoChangeDoesNothing) {
  abt::Solver<Walk> solver(exact_walk(), walk_options(9));
  solver.improve(abt::Budget::episodes(100));
  const abt::ChangeResult r = solver.apply_changes(std::vector<Walk::Change>{});
  EXPECT_EQ(r.episodes_repaired, 0U);
  EXPECT_EQ(r.root_particles, solver.stats().root_particles);
}

/// A walk whose `next_state` throws once the trap is set, to check that a
/// model failure during a repair leaves a usable solver.
struct TrappedWalk : Walk {
  bool trap = false;
  State next_state(const State& s, const Action& a, Rng& rng) const {
    if (trap) throw abt::ModelError("trapped");
    return Walk::next_state(s, a, rng);
  }
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    State next = next_state(s, a, rng);
    Observation o = observe(next, a, rng);
    return {next, o, reward(s, a, next), next.done};
  }
  void apply_change(const Change& c) {
    Walk::apply_change(c);
    if (c.kind == Kind::slip) trap = true;
  }
};

TEST(ApplyChanges, AModelFailureDuringRepairKeepsTheSurvivingParticles) {
  abt::Solver<TrappedWalk> solver(TrappedWalk{}, walk_options(10));
  solver.improve(abt::Budget::episodes(300));
  const std::vector<Walk::Change> change{{Kind::slip, 2, 0.5}};
  EXPECT_THROW(solver.apply_changes(change), abt::ModelError);
  abt::detail::check_consistency(solver);
  EXPECT_EQ(solver.stats().root_particles, 200U) << "reset to the initial belief";
}

/// The share of stored moves from `cell` (towards an open cell) that stayed.
template <class M>
double stay_share(const abt::Solver<M>& solver, int cell, std::size_t& count) {
  std::size_t stays = 0;
  count = 0;
  Inspector<M>::for_each_step(solver, [&](const auto& s, int a, double, const auto& next) {
    if (s.pos != cell || a != 1) return;
    ++count;
    stays += next.pos == s.pos;
  });
  return count == 0 ? 0.0 : static_cast<double>(stays) / static_cast<double>(count);
}

TEST(ApplyChanges, CoupledRepairDrawsFromTheNewTransitionDistribution) {
  // Cell 3's slip goes from 0.1 to 0.6: the stored moves right from cell 3
  // must stay in place about 60% of the time after the repair, whether the
  // coupling kept a stored move or drew a new one; and the moves that were
  // already slips are all kept.
  for (double slip : {0.6, 0.05}) {
    abt::Solver<CoupledWalk> solver(CoupledWalk{}, walk_options(11));
    solver.improve(abt::Budget::episodes(20000));
    std::size_t before = 0;
    const double share_before = stay_share(solver, 3, before);
    ASSERT_GT(before, 2000U);
    EXPECT_NEAR(share_before, 0.1, 0.03);
    const std::vector<Walk::Change> change{{Kind::slip, 3, slip}};
    const abt::ChangeResult r = solver.apply_changes(change);
    std::size_t after = 0;
    const double share_after = stay_share(solver, 3, after);
    // Three standard errors of a share out of `after` samples.
    EXPECT_NEAR(share_after, slip, 3.0 * std::sqrt(slip * (1.0 - slip) / after) + 0.01)
        << "slip " << slip;
    EXPECT_GT(r.episodes_kept, 0U);
    abt::detail::check_consistency(solver);
  }
}

// ---- changes during a simulated episode ----------------------------------------

TEST(RunEpisodeWithChanges, AppliesEachStepsChangesToWorldAndSolver) {
  const Walk model = exact_walk();
  abt::RunOptions run;
  run.max_steps = 12;
  run.budget = abt::Budget::episodes(200);
  const std::vector<abt::ScheduledChange<Walk::Change>> schedule{
      {1, {{Kind::reward, 2, -2.0}}},
      {3, {{Kind::block, 0, 0.0}, {Kind::block, 7, 0.0}}},
      {3, {{Kind::noise, 4, 0.3}}},
      {50, {{Kind::reward, 1, -2.0}}},  // after the end: never happens
  };
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const abt::EpisodeResult r =
        abt::run_episode(model, walk_options(0), run, seed, std::span(schedule));
    std::size_t expected = r.steps > 3 ? 2 : r.steps > 1 ? 1 : 0;
    ASSERT_EQ(r.changes.size(), expected) << "seed " << seed;
    if (expected >= 1) {
      EXPECT_EQ(r.changes[0].step, 1U);
      EXPECT_GE(r.changes[0].wall_seconds, 0.0);
    }
    if (expected == 2) {
      EXPECT_EQ(r.changes[1].step, 3U);
      EXPECT_GT(r.changes[1].result.states_affected, 0U);
    }
  }
}

TEST(RunEpisodeWithChanges, RebuildRerunsTheTreeWhereRepairKeepsIt) {
  const Walk model = exact_walk();
  abt::RunOptions run;
  run.max_steps = 8;
  run.budget = abt::Budget::episodes(300);
  const std::vector<abt::ScheduledChange<Walk::Change>> schedule{{2, {{Kind::reward, 3, -3.0}}}};
  const abt::EpisodeResult repaired =
      abt::run_episode(model, walk_options(0), run, 5, std::span(schedule));
  const abt::EpisodeResult rebuilt = abt::run_episode(
      model, walk_options(0), run, 5, std::span(schedule), abt::ChangeHandling::rebuild);
  ASSERT_EQ(repaired.changes.size(), 1U);
  ASSERT_EQ(rebuilt.changes.size(), 1U);
  EXPECT_EQ(repaired.changes[0].result.episodes_rerun, 0U);
  EXPECT_GT(repaired.changes[0].result.episodes_kept, 0U);
  EXPECT_GT(rebuilt.changes[0].result.episodes_rerun, 0U);
  EXPECT_EQ(rebuilt.changes[0].result.episodes_kept, 0U);
}

TEST(RunEpisodeWithChanges, AWorldStateThatIsDeletedIsRelocated) {
  // Block every cell but two: wherever the agent or goal stood, most runs see
  // the world's state moved.
  const Walk model = exact_walk();
  abt::RunOptions run;
  run.max_steps = 3;
  run.budget = abt::Budget::episodes(50);
  std::vector<Walk::Change> walls;
  for (int c = 1; c < Walk::kCells - 1; ++c) walls.push_back({Kind::block, c, 0.0});
  const std::vector<abt::ScheduledChange<Walk::Change>> schedule{{0, walls}};
  std::size_t moved = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const abt::EpisodeResult r =
        abt::run_episode(model, walk_options(0), run, seed, std::span(schedule));
    ASSERT_EQ(r.changes.size(), 1U);
    moved += r.changes[0].true_state_moved;
  }
  EXPECT_GT(moved, 5U);
}

}  // namespace
