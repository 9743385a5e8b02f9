// Model changes of the victim-search model (abt/change.hpp): an obstacle
// found, ground seen. Invalid changes, what a change does to the dynamics,
// the completeness and locality of `affected`, copy on write, relocation,
// and the split dynamics that `step` is made of.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "abt/change.hpp"
#include "abt/errors.hpp"
#include "abt/random.hpp"
#include "abt/sar/footprint_map.hpp"
#include "abt/sar/occupancy.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"
#include "abt/solver.hpp"
#include "sar/exact_trial.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::Affected;
using abt::has;
using abt::sar::Box;
using abt::sar::GroundSeen;
using abt::sar::kMoves;
using abt::sar::Move;
using abt::sar::ObstacleFound;
using abt::sar::SearchChange;
using abt::sar::SearchProblem;
using abt::sar::SearchState;
using abt::sar::VictimSearchModel;
using abt::sar::test::error_of;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The paper's trial (tree and car, position noise 0.1 m).
SearchProblem trial_problem() { return abt::sar::make_problem(abt::sar::default_scenario()); }

/// The trial without noise, so that steps are exact.
SearchProblem exact_problem() { return abt::sar::test::exact_trial_problem(); }

SearchChange obstacle(const Vector3d& min, const Vector3d& max, std::string name = {}) {
  return ObstacleFound{Box{std::move(name), min, max}};
}

SearchState uav_at(double x, double y, double z) {
  SearchState s;
  s.x = x;
  s.y = y;
  s.z = z;
  s.victim_x = 2.0;  // far from anything the tests look at
  s.victim_y = 2.0;
  return s;
}

Vector3d position(const SearchState& s) { return {s.x, s.y, s.z}; }

bool same_step(const abt::Step<SearchState, abt::sar::SearchObservation>& a,
               const abt::Step<SearchState, abt::sar::SearchObservation>& b) {
  return a.next_state == b.next_state && a.observation == b.observation && a.reward == b.reward &&
         a.terminal == b.terminal;
}

/// States the solver would hold: the initial belief, random walks from it
/// and from spread-out starts, and states scattered about `centre` (each
/// after one hover step, so that its detection flags are the model's).
std::vector<SearchState> sample_states(const VictimSearchModel& model, const Vector3d& centre,
                                       double spread, std::uint64_t seed) {
  abt::Rng rng(seed);
  const abt::sar::SearchSettings& set = model.settings();
  std::vector<SearchState> out;
  const auto walk = [&](SearchState s, int length) {
    for (int i = 0; i < length; ++i) {
      out.push_back(s);
      if (model.is_terminal(s)) return;
      s = model.step(s, kMoves[abt::uniform_index(rng, kMoves.size())], rng).next_state;
    }
    out.push_back(s);
  };
  for (int i = 0; i < 40; ++i) walk(model.sample_initial_state(rng), 40);
  for (int i = 0; i < 1500; ++i) {
    SearchState s = model.sample_initial_state(rng);
    const double x = std::clamp(centre.x() + abt::uniform_real(rng, -spread, spread), 0.5, 23.5);
    const double y = std::clamp(centre.y() + abt::uniform_real(rng, -spread, spread), 0.5, 61.5);
    s.x = x;
    s.y = y;
    s.z = abt::uniform_real(rng, set.z_min, set.z_max);
    s.steps = static_cast<std::int32_t>(abt::uniform_index(rng, 100));
    s = model.step(s, Move::hover, rng).next_state;
    if (i % 10 == 0) {
      walk(s, 10);
    } else {
      out.push_back(s);
    }
  }
  return out;
}

/// The model's behaviour on a few states, to tell whether a change took.
std::vector<abt::Step<SearchState, abt::sar::SearchObservation>> behaviour(
    const VictimSearchModel& model, const std::vector<SearchState>& states) {
  std::vector<abt::Step<SearchState, abt::sar::SearchObservation>> out;
  std::uint64_t seed = 1;
  for (const SearchState& s : states) {
    for (const Move a : kMoves) {
      abt::Rng rng(seed++);
      out.push_back(model.step(s, a, rng));
    }
  }
  return out;
}

bool same_behaviour(const VictimSearchModel& a, const VictimSearchModel& b,
                    const std::vector<SearchState>& states) {
  const auto x = behaviour(a, states);
  const auto y = behaviour(b, states);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!same_step(x[i], y[i])) return false;
  }
  return true;
}

// ---- the concept ----

static_assert(abt::ChangeableModel<VictimSearchModel>);
static_assert(abt::HasRelocation<VictimSearchModel>);

// ---- the split dynamics ----

TEST(SarSplitDynamics, StepIsTheCompositionDrawForDraw) {
  SearchProblem inspection = trial_problem();
  inspection.start = {12.0, 40.0, 10.0};  // beside the tree, low enough to crash into it
  inspection.prior.kind = abt::sar::VictimPrior::Kind::footprint;
  inspection.prior.footprint_at = inspection.start;
  inspection.prior.absent_probability = 0.3;
  VictimSearchModel changed(trial_problem());
  changed.apply_change(obstacle({8, 10, 0}, {9, 30, 12}));
  changed.apply_change(GroundSeen{changed.footprint_at({12, 20, 16})});
  const std::vector<VictimSearchModel> models = {VictimSearchModel(trial_problem()),
                                                 VictimSearchModel(inspection),
                                                 VictimSearchModel(exact_problem()), changed};
  std::size_t detections = 0;
  std::size_t crashes = 0;
  for (std::size_t m = 0; m < models.size(); ++m) {
    const VictimSearchModel& model = models[m];
    abt::Rng walk(100 + m);
    for (int w = 0; w < 32; ++w) {
      SearchState s = model.sample_initial_state(walk);
      for (int t = 0; t < 60 && !model.is_terminal(s); ++t) {
        for (const Move a : kMoves) {
          abt::Rng joint(walk());
          abt::Rng split = joint;
          const auto step = model.step(s, a, joint);
          const SearchState next = model.next_state(s, a, split);
          const abt::sar::SearchObservation o = model.observe(next, a, split);
          const double r = model.reward(s, a, next);
          ASSERT_EQ(step.next_state, next) << "model " << m << " walk " << w << " step " << t;
          ASSERT_EQ(step.observation, o) << "model " << m << " walk " << w << " step " << t;
          ASSERT_EQ(step.reward, r) << "model " << m << " walk " << w << " step " << t;
          ASSERT_EQ(step.terminal, model.is_terminal(next));
          ASSERT_TRUE(joint == split) << "the engines parted: model " << m << " walk " << w;
          detections += next.detected ? 1 : 0;
          crashes += next.crashed ? 1 : 0;
        }
        s = model.step(s, kMoves[abt::uniform_index(walk, kMoves.size())], walk).next_state;
      }
    }
  }
  EXPECT_GT(detections, 0U) << "the walks never saw the victim";
  EXPECT_GT(crashes, 0U) << "the walks never crashed";
}

// ---- the occupancy and footprint additions ----

TEST(SarChanges, BoxVoxelsNeverDropAThinObstacle) {
  const abt::sar::OccupancyMap empty;  // resolution 0.25
  const abt::sar::VoxelBlock exact = empty.box_voxels({"", {0, 0, 0}, {5, 1, 2}});
  EXPECT_EQ(exact.min, Vector3d(0, 0, 0));
  EXPECT_EQ(exact.max, Vector3d(5, 1, 2));
  EXPECT_EQ(exact.voxels, 20U * 4U * 8U);
  // A pole thinner than a voxel fills the voxels it lies in.
  const abt::sar::VoxelBlock pole = empty.box_voxels({"", {1.1, 2.3, 0}, {1.2, 2.3, 3}});
  EXPECT_EQ(pole.min, Vector3d(1.0, 2.25, 0));
  EXPECT_EQ(pole.max, Vector3d(1.25, 2.5, 3));
  EXPECT_EQ(pole.voxels, 12U);

  const abt::sar::OccupancyMap map = empty.with_box({"", {1.1, 2.3, 0}, {1.2, 2.3, 3}});
  EXPECT_EQ(map.occupied_voxels(), 12U);
  EXPECT_TRUE(map.collides({1.15, 2.3, 1.0}, 0.0));
  EXPECT_TRUE(map.collides({1.55, 2.3, 1.0}, 0.35));
  EXPECT_FALSE(map.collides({1.7, 2.3, 1.0}, 0.35));
  EXPECT_TRUE(empty.empty());  // the original is left as it was

  // Adding to a scene keeps what was there.
  const abt::sar::OccupancyMap scene =
      abt::sar::OccupancyMap::from_scene({0.5, {{"", {0, 0, 0}, {1, 1, 1}}}, {}});
  const std::size_t before = scene.occupied_voxels();
  const abt::sar::OccupancyMap more = scene.with_box({"", {4, 4, 0}, {5, 5, 1}});
  EXPECT_EQ(scene.occupied_voxels(), before);
  EXPECT_EQ(more.occupied_voxels(), before + 8U);
  EXPECT_TRUE(more.collides({0.5, 0.5, 0.5}, 0.0));
  EXPECT_TRUE(more.collides({4.5, 4.5, 0.5}, 0.0));
  EXPECT_DOUBLE_EQ(more.resolution(), 0.5);
}

TEST(SarChanges, CellsUnderCountsWhatOverlapAverages) {
  abt::sar::FootprintMap map({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 1.0);
  const abt::sar::Footprint square{
      {Eigen::Vector2d(2, 2), Eigen::Vector2d(4, 2), Eigen::Vector2d(4, 4), Eigen::Vector2d(2, 4)}};
  EXPECT_EQ(map.cells_under(square), 4U);  // centres 2.5 and 3.5 on each axis
  const abt::sar::Footprint tiny{{Eigen::Vector2d(5.1, 5.1), Eigen::Vector2d(5.2, 5.1),
                                  Eigen::Vector2d(5.2, 5.2), Eigen::Vector2d(5.1, 5.2)}};
  EXPECT_EQ(map.cells_under(tiny), 1U);  // the cell under its centre stands for it
  const abt::sar::Footprint away{{Eigen::Vector2d(20, 20), Eigen::Vector2d(24, 20),
                                  Eigen::Vector2d(24, 24), Eigen::Vector2d(20, 24)}};
  EXPECT_EQ(map.cells_under(away), 0U);
}

// ---- invalid changes ----

TEST(SarChanges, InvalidChangesThrowNamingTheValueAndChangeNothing) {
  const VictimSearchModel pristine(trial_problem());
  VictimSearchModel model = pristine;
  const std::vector<SearchState> probe =
      sample_states(pristine, {12, 30, 10}, 12.0, 5);  // a few thousand states
  const std::vector<SearchState> few(probe.begin(), probe.begin() + 300);

  struct Case {
    SearchChange change;
    std::vector<std::string> says;
  };
  abt::sar::Footprint nan_corner = pristine.footprint_at({12, 30, 16});
  nan_corner.corners[2].x() = kNaN;
  const abt::sar::Footprint off_area{{Eigen::Vector2d(200, 200), Eigen::Vector2d(204, 200),
                                      Eigen::Vector2d(204, 204), Eigen::Vector2d(200, 204)}};
  const std::vector<Case> cases = {
      {obstacle({kNaN, 1, 1}, {2, 2, 2}), {"ObstacleFound.box.min", "must be finite", "nan"}},
      {obstacle({1, 1, 1}, {2, kNaN, 2}), {"ObstacleFound.box.max", "nan"}},
      {obstacle({1, 1, 1}, {std::numeric_limits<double>::infinity(), 2, 2}),
       {"ObstacleFound.box.max", "inf"}},
      {obstacle({5, 5, 5}, {4, 6, 6}, "wall"),
       {"ObstacleFound 'wall'.box.max.x", "must be at least min.x (5)", "got 4"}},
      {obstacle({5, 5, 5}, {6, 6, 4.5}), {"box.max.z", "must be at least min.z (5)", "4.5"}},
      {obstacle({100, 100, 0}, {101, 101, 5}), {"ObstacleFound.box", "outside the survey area"}},
      {obstacle({-3, 10, 0}, {-0.4, 12, 5}), {"outside the survey area", "-0.4"}},
      {obstacle({1e5, 0, 0}, {1e5 + 1, 1, 1}), {"ObstacleFound.box", "outside the map's range"}},
      {obstacle({0, 0, 0}, {24, 62, 1000}), {"ObstacleFound.box", "voxels"}},
      {GroundSeen{nan_corner}, {"GroundSeen.footprint.corners[2]", "must be finite", "nan"}},
      {GroundSeen{off_area}, {"GroundSeen.footprint", "covers no cell of the survey area", "200"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string message = error_of([&] { model.apply_change(cases[i].change); });
    for (const std::string& part : cases[i].says) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "case " << i << ": '" << message << "' does not say '" << part << "'";
    }
    EXPECT_EQ(model.problem().occupancy.occupied_voxels(),
              pristine.problem().occupancy.occupied_voxels())
        << "case " << i;
    EXPECT_EQ(model.problem().seen, pristine.problem().seen) << "case " << i;
    EXPECT_EQ(model.area_explored(), pristine.area_explored()) << "case " << i;
    EXPECT_TRUE(same_behaviour(model, pristine, few)) << "case " << i;
  }
  // A box that reaches the area from just outside it is an obstacle.
  EXPECT_NO_THROW(model.apply_change(obstacle({-3, 10, 0}, {-0.2, 12, 5})));
}

// ---- an obstacle found ----

TEST(SarChanges, AMoveIntoANewObstacleCrashesAndTheFlagTurnsOn) {
  for (const bool empty_map : {false, true}) {
    SearchProblem p = exact_problem();
    if (empty_map) p.occupancy = abt::sar::OccupancyMap();
    const VictimSearchModel before(p);
    VictimSearchModel after = before;
    // Forward at 10 m is 0.6 * 10 * 1.52 / 4.7 = 1.94 m; the wall starts 1 m ahead.
    const SearchChange wall = obstacle({5, 21, 0}, {7, 22, 12}, "wall");
    after.apply_change(wall);
    EXPECT_GT(after.problem().occupancy.occupied_voxels(),
              before.problem().occupancy.occupied_voxels());

    const SearchState s = uav_at(6, 20, 10);
    abt::Rng r1(1);
    abt::Rng r2(1);
    const auto old_step = before.step(s, Move::forward, r1);
    const auto new_step = after.step(s, Move::forward, r2);
    EXPECT_FALSE(old_step.next_state.crashed);
    EXPECT_TRUE(new_step.next_state.crashed);
    EXPECT_TRUE(new_step.terminal);
    EXPECT_DOUBLE_EQ(new_step.reward, p.settings.reward.crash);
    EXPECT_TRUE(new_step.observation.obstacle_ahead);
    EXPECT_FALSE(old_step.observation.obstacle_ahead);
    // Backward, away from it, flies as before.
    abt::Rng r3(2);
    abt::Rng r4(2);
    EXPECT_TRUE(same_step(before.step(s, Move::backward, r3), after.step(s, Move::backward, r4)));

    // The obstacle flag of an arrival 2 m before the wall, facing it.
    const Vector3d near{6, 19, 10};
    EXPECT_FALSE(before.obstacle_ahead(near, Move::forward));
    EXPECT_TRUE(after.obstacle_ahead(near, Move::forward));
    EXPECT_FALSE(after.obstacle_ahead(near, Move::backward));
    const SearchState from = uav_at(6, 19.0 - 1.94, 10);
    abt::Rng r5(3);
    EXPECT_TRUE(after.step(from, Move::forward, r5).observation.obstacle_ahead);

    // The flags.
    EXPECT_TRUE(has(after.affected(wall, s), Affected::transition));
    EXPECT_TRUE(has(after.affected(wall, s), Affected::reward));
    EXPECT_TRUE(has(after.affected(wall, s), Affected::observation));
    EXPECT_FALSE(has(after.affected(wall, s), Affected::deleted));
    EXPECT_TRUE(has(after.affected(wall, uav_at(6, 19, 10)), Affected::observation));
    EXPECT_EQ(after.affected(wall, uav_at(6, 21.5, 10)), Affected::deleted);
    EXPECT_EQ(after.affected(wall, uav_at(6, 20.7, 10)), Affected::deleted);
    SearchState wreck = uav_at(6, 21.5, 10);
    wreck.crashed = true;  // a crash into the wall can happen: not deleted, and terminal
    EXPECT_EQ(after.affected(wall, wreck), Affected::none);
    EXPECT_EQ(after.affected(wall, uav_at(6, 50, 10)), Affected::none);
    EXPECT_EQ(after.affected(wall, uav_at(20, 21.5, 10)), Affected::none);
    // Above the wall's top (12 m) by more than a climb, the noise and the radius.
    EXPECT_EQ(after.affected(wall, uav_at(6, 21.5, 15.5)), Affected::none);
    // No heuristic flag: the heuristic ignores obstacles.
    EXPECT_DOUBLE_EQ(after.heuristic_value(s), before.heuristic_value(s));
  }
}

TEST(SarChanges, ACopyMadeBeforeAnObstacleKeepsItsMap) {
  const VictimSearchModel original(exact_problem());
  VictimSearchModel changed = original;
  const VictimSearchModel copy = changed;
  changed.apply_change(obstacle({5, 21, 0}, {7, 22, 12}));
  EXPECT_EQ(copy.problem().occupancy.occupied_voxels(),
            original.problem().occupancy.occupied_voxels());
  EXPECT_EQ(copy.problem().occupancy.tree(), original.problem().occupancy.tree());
  EXPECT_NE(changed.problem().occupancy.tree(), original.problem().occupancy.tree());
  abt::Rng r1(4);
  EXPECT_FALSE(copy.step(uav_at(6, 20, 10), Move::forward, r1).next_state.crashed);
  // Copy assignment takes the changed map.
  VictimSearchModel assigned = original;
  assigned = changed;
  abt::Rng r2(4);
  EXPECT_TRUE(assigned.step(uav_at(6, 20, 10), Move::forward, r2).next_state.crashed);
}

/// What check_complete found: how many steps differed, by kind, and how
/// many states the change flagged.
struct Differences {
  std::size_t transitions = 0;
  std::size_t observations = 0;
  std::size_t rewards = 0;
  std::size_t deleted = 0;
  std::size_t flagged = 0;
};

/// Steps every sampled state with every action on both models from equal
/// engines (and observes an arrival in it), and checks that whatever differs
/// is flagged where the solver looks for it: a different next state or end
/// on the state left, a different observation on the state arrived in, a
/// different reward alone on the state left; a state that can no longer
/// occur is deleted, and a deleted state is one inside the new obstacle.
Differences check_complete(const VictimSearchModel& before, const VictimSearchModel& after,
                           const SearchChange& change, const std::vector<SearchState>& states) {
  Differences d;
  const double radius = after.settings().uav_radius;
  std::uint64_t seed = 77;
  for (const SearchState& s : states) {
    const Affected flags = after.affected(change, s);
    if (flags != Affected::none) ++d.flagged;
    // The state itself: can it still occur?
    const bool gone = !s.crashed && after.problem().occupancy.collides(position(s), radius) &&
                      !before.problem().occupancy.collides(position(s), radius);
    if (gone) {
      ++d.deleted;
      EXPECT_TRUE(has(flags, Affected::deleted)) << "not deleted: " << position(s).transpose();
    }
    if (has(flags, Affected::deleted)) {
      EXPECT_TRUE(after.problem().occupancy.collides(position(s), radius + 1e-5))
          << "deleted but clear: " << position(s).transpose();
      continue;  // every entry holding it goes
    }
    if (before.heuristic_value(s) != after.heuristic_value(s)) {
      EXPECT_TRUE(has(flags, Affected::heuristic)) << "heuristic differs, not flagged";
    }
    for (const Move a : kMoves) {
      // The observation of an arrival in s, from equal engines.
      abt::Rng o1(seed);
      abt::Rng o2(seed);
      if (!(before.observe(s, a, o1) == after.observe(s, a, o2))) {
        ++d.observations;
        EXPECT_TRUE(has(flags, Affected::observation))
            << "arrival observation differs, not flagged: " << position(s).transpose() << " "
            << abt::sar::to_string(a);
      }
      if (before.is_terminal(s) && after.is_terminal(s)) {
        ++seed;
        continue;  // no step leaves it
      }
      abt::Rng r1(seed);
      abt::Rng r2(seed);
      ++seed;
      const auto x = before.step(s, a, r1);
      const auto y = after.step(s, a, r2);
      if (!(x.next_state == y.next_state) || x.terminal != y.terminal ||
          before.is_terminal(s) != after.is_terminal(s)) {
        ++d.transitions;
        EXPECT_TRUE(has(flags, Affected::transition))
            << "next state differs, not flagged: " << position(s).transpose() << " "
            << abt::sar::to_string(a);
      } else if (!(x.observation == y.observation)) {
        ++d.observations;
        EXPECT_TRUE(has(after.affected(change, y.next_state), Affected::observation))
            << "observation differs, arrival not flagged: " << position(y.next_state).transpose();
      } else if (x.reward != y.reward) {
        ++d.rewards;
        EXPECT_TRUE(has(flags, Affected::reward))
            << "reward differs, not flagged: " << position(s).transpose() << " "
            << abt::sar::to_string(a);
      }
    }
  }
  return d;
}

/// Horizontal distance from the UAV of s to the box [low, high].
double horizontal_gap(const SearchState& s, const Eigen::Vector2d& low,
                      const Eigen::Vector2d& high) {
  const double gx = std::max({0.0, low.x() - s.x, s.x - high.x()});
  const double gy = std::max({0.0, low.y() - s.y, s.y - high.y()});
  return std::hypot(gx, gy);
}

TEST(SarChanges, ObstacleFlagsAreCompleteAndLocal) {
  struct Case {
    Vector3d min;
    Vector3d max;
    bool reachable;  ///< whether the UAV can come near it at all
  };
  const std::vector<Case> cases = {
      {{10.0, 20.0, 0.0}, {11.0, 21.0, 14.0}, true},  // a mast
      {{0.0, 30.0, 0.0}, {24.2, 30.4, 8.0}, true},    // a wall across the area
      {{14.1, 44.1, 9.0}, {15.9, 45.9, 11.0}, true},  // a floating block (a branch)
      {{3.0, 8.0, 0.0}, {5.0, 9.0, 1.5}, false},      // below the flying altitudes
  };
  const VictimSearchModel before(trial_problem());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const SearchChange change = obstacle(c.min, c.max);
    VictimSearchModel after = before;
    after.apply_change(change);
    const std::vector<SearchState> states =
        sample_states(before, 0.5 * (c.min + c.max), 9.0, 10 + i);
    const Differences d = check_complete(before, after, change, states);
    if (c.reachable) {
      EXPECT_GT(d.transitions, 20U) << "case " << i << ": too few crashes to test anything";
      EXPECT_GT(d.observations, 20U) << "case " << i;
      EXPECT_GT(d.deleted, 0U) << "case " << i;
    } else {
      EXPECT_EQ(d.flagged, 0U) << "case " << i << ": nothing can reach it";
    }
    // Far from the change: no flag. A move is at most 4.21 m, plus 0.8 m of
    // noise and the radius.
    std::size_t far = 0;
    for (const SearchState& s : states) {
      if (horizontal_gap(s, c.min.head<2>(), c.max.head<2>()) <= 6.0) continue;
      ++far;
      EXPECT_EQ(after.affected(change, s), Affected::none)
          << "case " << i << ": flagged far away at " << position(s).transpose();
    }
    EXPECT_GT(far, 100U) << "case " << i;
    EXPECT_LT(d.flagged, states.size()) << "case " << i << ": every state flagged";
  }
}

// ---- ground seen ----

TEST(SarChanges, GroundSeenChangesOnlyFlaggedRewardsAndCopiesKeepTheirMap) {
  SearchProblem p = trial_problem();
  auto given = std::make_shared<abt::sar::FootprintMap>(p.area, 0.5);
  p.seen = given;
  const VictimSearchModel before(p);
  VictimSearchModel after = before;
  const VictimSearchModel copy = after;
  const SearchChange seen = GroundSeen{before.footprint_at({12, 30, 16})};
  after.apply_change(seen);

  // Copy on write: the map the model was given, and the copy's, are unchanged.
  EXPECT_EQ(given->seen_cells(), 0U);
  EXPECT_EQ(copy.problem().seen.get(), given.get());
  EXPECT_NE(after.problem().seen.get(), given.get());
  EXPECT_GT(after.problem().seen->seen_cells(), 0U);
  EXPECT_FALSE(after.area_explored());

  const std::vector<SearchState> states = sample_states(before, {12, 30, 12}, 10.0, 21);
  const Differences d = check_complete(before, after, seen, states);
  EXPECT_EQ(d.transitions, 0U);
  EXPECT_EQ(d.observations, 0U);
  EXPECT_EQ(d.deleted, 0U);
  EXPECT_GT(d.rewards, 100U) << "too few reward changes to test anything";
  EXPECT_TRUE(same_behaviour(copy, before, {states.begin(), states.begin() + 200}));

  // Only reward flags, and none far away: a move (4.21 m), 0.8 m of noise,
  // half a footprint at 16 m plus a climb (3.9 m) and a cell.
  const abt::sar::Footprint& f = std::get<GroundSeen>(seen).footprint;
  Eigen::Vector2d low = f.corners[0];
  Eigen::Vector2d high = f.corners[0];
  for (const Eigen::Vector2d& c : f.corners) {
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
  std::size_t far = 0;
  for (const SearchState& s : states) {
    const Affected flags = after.affected(seen, s);
    EXPECT_TRUE(flags == Affected::none || flags == Affected::reward);
    if (after.is_terminal(s)) {
      EXPECT_EQ(flags, Affected::none);
    }
    if (horizontal_gap(s, low, high) <= 10.0) continue;
    ++far;
    EXPECT_EQ(flags, Affected::none) << "flagged far away at " << position(s).transpose();
  }
  EXPECT_GT(far, 100U);

  // Seeing the same ground again changes nothing (and is no error).
  VictimSearchModel again = after;
  again.apply_change(seen);
  EXPECT_EQ(again.problem().seen->seen_cells(), after.problem().seen->seen_cells());
  EXPECT_TRUE(same_behaviour(again, after, {states.begin(), states.begin() + 200}));
}

TEST(SarChanges, GroundSeenFlagsReachAsFarAsTheNoise) {
  const VictimSearchModel before(trial_problem());
  const abt::sar::FootprintMap& grid = *before.problem().seen;
  // A footprint whose north and east edges lie just past a row and a column
  // of cell centres: a next footprint that reaches them by the noise alone
  // reads a changed cell.
  abt::sar::Footprint f = before.footprint_at({12, 30, 16});
  Eigen::Vector2d high = f.corners[0];
  for (const Eigen::Vector2d& c : f.corners) high = high.cwiseMax(c);
  const double cell = grid.cell_size();
  const Eigen::Vector2d steps = ((high - grid.origin()) / cell).array() - 0.5;
  const Eigen::Vector2d centre = grid.origin() + cell * (steps.array().floor() + 0.5).matrix();
  const Eigen::Vector2d shift = centre + Eigen::Vector2d::Constant(1e-6) - high;
  for (Eigen::Vector2d& c : f.corners) c += shift;
  const SearchChange seen = GroundSeen{f};
  VictimSearchModel after = before;
  after.apply_change(seen);
  // Lines of states at z_max north and east of it, from where one move back
  // brings the next footprint to the edge.
  std::vector<SearchState> states;
  for (double d = 4.0; d <= 9.5; d += 0.005) {
    states.push_back(uav_at(12.0 + shift.x(), centre.y() + d, 16.0));
    states.push_back(uav_at(centre.x() + d, 30.0 + shift.y(), 16.0));
  }
  const Differences d = check_complete(before, after, seen, states);
  EXPECT_GT(d.rewards, 100U);
}

TEST(SarChanges, SeeingTheWholeAreaEndsEveryEpisode) {
  SearchProblem p = exact_problem();
  p.area = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  p.start = {2, 2, 16};
  p.occupancy = abt::sar::OccupancyMap();
  p.seen = nullptr;  // an empty map of this area
  const VictimSearchModel before(p);
  VictimSearchModel after = before;
  abt::Rng rng(9);
  const SearchState start = before.sample_initial_state(rng);
  ASSERT_FALSE(before.is_terminal(start));
  ASSERT_FALSE(before.area_explored());
  // The footprint at 16 m (7.0 x 5.2 m) covers the 4 m square.
  const SearchChange seen = GroundSeen{before.footprint_at({2, 2, 16})};
  after.apply_change(seen);
  EXPECT_TRUE(after.area_explored());
  EXPECT_TRUE(after.is_terminal(start));
  EXPECT_DOUBLE_EQ(after.heuristic_value(start), 0.0);
  EXPECT_EQ(after.affected(seen, start), Affected::transition | Affected::heuristic);
  SearchState late = start;
  late.steps = 1000;  // past t_max: terminal before and after
  EXPECT_EQ(after.affected(seen, late), Affected::none);
  SearchState wreck = start;
  wreck.crashed = true;
  EXPECT_EQ(after.affected(seen, wreck), Affected::none);
  EXPECT_FALSE(before.area_explored());  // the original is unchanged
}

// ---- relocation ----

TEST(SarChanges, RelocationLeavesTheObstacleByTheNearestWay) {
  VictimSearchModel model(exact_problem());
  abt::Rng rng(3);
  const double r = model.settings().uav_radius;

  // A low block: straight up out of it.
  const SearchChange block = obstacle({3, 18, 0}, {9, 24, 9});
  model.apply_change(block);
  const SearchState inside = uav_at(6, 21, 8);
  ASSERT_EQ(model.affected(block, inside), Affected::deleted);
  const SearchState up = model.relocate(inside, rng);
  EXPECT_DOUBLE_EQ(up.x, 6.0);
  EXPECT_DOUBLE_EQ(up.y, 21.0);
  EXPECT_GE(up.z, 9.0 + r);
  EXPECT_LE(up.z, 9.0 + r + model.problem().occupancy.resolution() + 1e-9);
  EXPECT_FALSE(up.crashed);
  EXPECT_FALSE(has(model.affected(block, up), Affected::deleted));
  EXPECT_EQ(up.steps, inside.steps);
  EXPECT_EQ(up.victim_x, inside.victim_x);

  // A tower above the flying altitudes: sideways, to the nearer face.
  const SearchChange tower = obstacle({10, 30, 0}, {12, 40, 30});
  model.apply_change(tower);
  const SearchState in_tower = uav_at(10.3, 35, 10);
  ASSERT_EQ(model.affected(tower, in_tower), Affected::deleted);
  const SearchState out = model.relocate(in_tower, rng);
  EXPECT_FALSE(has(model.affected(tower, out), Affected::deleted));
  EXPECT_FALSE(model.problem().occupancy.collides(position(out), r));
  EXPECT_DOUBLE_EQ(out.z, 10.0);
  EXPECT_LT(out.x, 10.0 - r + 1e-9);
  EXPECT_NEAR(out.x, 10.0 - r, 0.3);
  EXPECT_NEAR(out.y, 35.0, 1e-9);

  // A clear state stays where it is.
  const SearchState clear = uav_at(2, 2, 16);
  EXPECT_EQ(model.relocate(clear, rng), clear);
}

// ---- with the solver ----

TEST(SarChanges, TheSolverRepairsItsTreeAsAReplayWould) {
  // The benchmark's schedule (benchmarks/changes/sar-obstacle.json), brought
  // nearer the start: a row of trees across the way north, ground seen past it.
  const std::vector<SearchChange> batch = {
      obstacle({0, 3, 0}, {12, 4.5, 18}, "trees"),
      GroundSeen{VictimSearchModel(trial_problem()).footprint_at({4, 8, 16})},
      GroundSeen{VictimSearchModel(trial_problem()).footprint_at({10, 8, 16})}};
  for (const bool after_update : {false, true}) {
    abt::SolverOptions options;
    options.exploration = 150.0;
    options.seed = 11;
    // Two solvers that plan alike (same seed, same calls): one repairs, the
    // other replays (the solver's reference).
    abt::Solver<VictimSearchModel> repaired(VictimSearchModel(trial_problem()), options);
    abt::Solver<VictimSearchModel> replayed(VictimSearchModel(trial_problem()), options);
    for (abt::Solver<VictimSearchModel>* solver : {&repaired, &replayed}) {
      (void)solver->improve(abt::Budget::episodes(400));
      if (!after_update) continue;
      // Fly one step north and observe what the model says the camera sees.
      abt::Rng world(5);
      const SearchState truth = solver->model().sample_initial_state(world);
      const auto step = solver->model().step(truth, Move::forward, world);
      ASSERT_NE(solver->update(Move::forward, step.observation).status,
                abt::UpdateStatus::depleted);
      (void)solver->improve(abt::Budget::episodes(200));
    }
    const abt::ChangeResult r = repaired.apply_changes(batch);
    const abt::ChangeResult q = replayed.apply_changes(batch, abt::ChangeHandling::replay);
    EXPECT_GT(r.states_affected, 0U);
    EXPECT_GT(r.episodes_repaired, 0U);
    EXPECT_GT(r.episodes_kept, 0U) << "the changes are local: some episodes stay as they were";
    EXPECT_EQ(r.states_affected, q.states_affected);
    EXPECT_NO_THROW(abt::detail::check_consistency(repaired, 1e-9));
    const auto a = repaired.root_actions();
    const auto b = replayed.root_actions();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].action, b[i].action);
      EXPECT_EQ(a[i].visits, b[i].visits);
      EXPECT_NEAR(a[i].mean_return, b[i].mean_return, 1e-9 * (1.0 + std::abs(b[i].mean_return)));
    }
    // The repaired tree plans on.
    (void)repaired.improve(abt::Budget::episodes(200));
    EXPECT_TRUE(repaired.best_action().has_value());
    EXPECT_NO_THROW(abt::detail::check_consistency(repaired, 1e-9));
  }
}

}  // namespace
