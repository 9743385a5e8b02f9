// The sweep action (a survey path in the problem): the survey flown on at
// z_max sweep_step metres a step, a victim seen anywhere on the way, the
// particles that agree with such a detection, a heuristic that follows the
// path, the default it is while the path goes on, and the change flags that
// reach as far as a sweep flies.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "abt/errors.hpp"
#include "abt/random.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"
#include "sar/exact_trial.hpp"

namespace {

using abt::sar::Move;
using abt::sar::SearchProblem;
using abt::sar::SearchState;
using abt::sar::VictimSearchModel;
using Eigen::Vector2d;
using Eigen::Vector3d;

/// The paper's trial without noise, with a three-leg survey path: north up
/// x = 2 (58 m), east to x = 7 (5 m), south down x = 7 (58 m); 8 m a sweep.
SearchProblem swept_problem() {
  SearchProblem p = abt::sar::test::exact_trial_problem();
  p.settings.sweep_step = 8.0;
  p.sweep = {{2.0, 2.0}, {2.0, 60.0}, {7.0, 60.0}, {7.0, 2.0}};
  p.start = {2.0, 2.0, 16.0};
  return p;
}

SearchState uav_at(double x, double y, double z, double sweep_at, Vector2d victim) {
  SearchState s;
  s.x = x;
  s.y = y;
  s.z = z;
  s.sweep_at = sweep_at;
  s.victim_x = victim.x();
  s.victim_y = victim.y();
  return s;
}

TEST(SarSweep, OnlyAProblemWithAPathHasTheAction) {
  SearchProblem plain = swept_problem();
  plain.sweep.clear();
  const VictimSearchModel without(plain);
  const VictimSearchModel with(swept_problem());
  EXPECT_EQ(without.actions({}).size(), 7U);
  ASSERT_EQ(with.actions({}).size(), 8U);
  EXPECT_EQ(with.actions({}).back(), Move::sweep);
  EXPECT_EQ(abt::sar::to_string(Move::sweep), "sweep");
  EXPECT_DOUBLE_EQ(with.sweep_length(), 121.0);
  EXPECT_EQ(without.sweep_length(), 0.0);
  EXPECT_THROW((void)without.sweep_move({2.0, 2.0, 16.0}, 0.0), abt::LogicError);
  // Its setpoint depends on the path flown, which a position does not tell.
  EXPECT_FALSE(with.setpoint({2.0, 2.0, 16.0}, Move::sweep).allFinite());
}

TEST(SarSweep, IsTheDefaultWhileThePathGoesOnAndNothingIsDetected) {
  SearchProblem plain = swept_problem();
  plain.sweep.clear();
  EXPECT_EQ(VictimSearchModel(plain).default_action({}), std::nullopt);
  const VictimSearchModel model(swept_problem());
  SearchState s = uav_at(2.0, 10.0, 16.0, 8.0, {20.0, 30.0});
  EXPECT_EQ(model.default_action(s), Move::sweep);
  s.detected = true;
  EXPECT_EQ(model.default_action(s), std::nullopt);
  s.detected = false;
  s.sweep_at = model.sweep_length();
  EXPECT_EQ(model.default_action(s), std::nullopt);
}

TEST(SarSweep, FliesThePathOnAtZMaxAndHoldsAtItsEnd) {
  const VictimSearchModel model(swept_problem());
  abt::Rng rng(1);
  const Vector2d far_victim{20.0, 30.0};
  SearchState s = uav_at(2.0, 2.0, 10.0, 0.0, far_victim);
  s = model.next_state(s, Move::sweep, rng);
  EXPECT_EQ(Vector3d(s.x, s.y, s.z), Vector3d(2.0, 10.0, 16.0));
  EXPECT_EQ(s.sweep_at, 8.0);
  EXPECT_FALSE(s.out_of_region);
  // Round the corner: 56 m flown, 8 more end 1 m down the third leg.
  s.sweep_at = 56.0;
  s.y = 58.0;
  s = model.next_state(s, Move::sweep, rng);
  EXPECT_NEAR(s.x, 7.0, 1e-12);
  EXPECT_NEAR(s.y, 59.0, 1e-12);
  EXPECT_EQ(s.sweep_at, 64.0);
  // At the end it holds.
  s.sweep_at = 120.0;
  s.y = 3.0;
  s = model.next_state(s, Move::sweep, rng);
  EXPECT_EQ(Vector3d(s.x, s.y, s.z), Vector3d(7.0, 2.0, 16.0));
  EXPECT_EQ(s.sweep_at, 121.0);
  const SearchState held = model.next_state(s, Move::sweep, rng);
  EXPECT_EQ(Vector3d(held.x, held.y, held.z), Vector3d(7.0, 2.0, 16.0));
  EXPECT_EQ(held.sweep_at, 121.0);
  // Other moves keep the progress.
  EXPECT_EQ(model.next_state(s, Move::down, rng).sweep_at, 121.0);
}

TEST(SarSweep, AfterADetourItFliesBackBeforeFlyingOn) {
  const VictimSearchModel model(swept_problem());
  abt::Rng rng(5);
  // 10 m east of the path's point at 20 m (2, 22): 8 m back towards it.
  SearchState s = uav_at(12.0, 22.0, 8.0, 20.0, {20.0, 50.0});
  s = model.next_state(s, Move::sweep, rng);
  EXPECT_NEAR(s.x, 4.0, 1e-12);
  EXPECT_NEAR(s.y, 22.0, 1e-12);
  EXPECT_EQ(s.z, 16.0);
  EXPECT_EQ(s.sweep_at, 20.0);
  // Within half a step of it now: on along the path.
  s = model.next_state(s, Move::sweep, rng);
  EXPECT_EQ(Vector3d(s.x, s.y, s.z), Vector3d(2.0, 30.0, 16.0));
  EXPECT_EQ(s.sweep_at, 28.0);
  // The heuristic counts the way back: a victim ahead is worth less from the detour.
  const Vector2d ahead{2.0, 45.0};
  EXPECT_GT(model.heuristic_value(uav_at(2.0, 22.0, 16.0, 20.0, ahead)),
            model.heuristic_value(uav_at(18.0, 22.0, 16.0, 20.0, ahead)));
}

TEST(SarSweep, AVictimPassedOnTheWayIsDetected) {
  const VictimSearchModel model(swept_problem());
  abt::Rng rng(2);
  // From y = 2 to y = 10 at 16 m: the footprint (5.17 m along y) ends over
  // y 7.4 to 12.6 and started over -0.6 to 4.6; y = 6 lies between.
  const SearchState passed = model.next_state(uav_at(2.0, 2.0, 16.0, 0.0, {2.0, 6.0}),
                                              Move::sweep, rng);
  EXPECT_FALSE(model.footprint_at({passed.x, passed.y, passed.z}).contains({2.0, 6.0}));
  EXPECT_TRUE(passed.detected);
  EXPECT_GT(passed.confidence, 0.0);
  // A forward move from the same place ends short of it and does not pass it.
  const SearchState aside = model.next_state(uav_at(2.0, 2.0, 16.0, 0.0, {20.0, 6.0}),
                                             Move::sweep, rng);
  EXPECT_FALSE(aside.detected);
  // The observation of such a step: a detection where the victim was.
  const abt::sar::SearchObservation o = model.observe(passed, Move::sweep, rng);
  EXPECT_TRUE(o.detected);
  EXPECT_EQ(Vector2d(o.victim_x, o.victim_y), Vector2d(2.0, 6.0));
}

TEST(SarSweep, ParticlesForADetectionBehindTheUavAgreeWithIt) {
  const VictimSearchModel model(swept_problem());
  abt::Rng rng(3);
  const SearchState before = uav_at(2.0, 2.0, 16.0, 0.0, {15.0, 40.0});
  abt::sar::SearchObservation o;
  o.x = 2.0;
  o.y = 10.0;
  o.z = 16.0;
  o.detected = true;
  o.victim_x = 2.0;
  o.victim_y = 6.0;
  o.confidence = 0.3;
  const std::vector<SearchState> previous = {before};
  const std::vector<SearchState> made = model.generate_particles(previous, Move::sweep, o, 50, rng);
  ASSERT_EQ(made.size(), 50U);
  for (const SearchState& s : made) {
    EXPECT_TRUE(s.detected);
    EXPECT_EQ(s.sweep_at, 8.0);
    EXPECT_NEAR(s.victim_y, 6.0, 1e-9);
  }
  // Without a detection, no particle keeps a victim anywhere the sweep saw.
  o.detected = false;
  o.victim_x = o.victim_y = o.confidence = 0.0;
  for (const SearchState& s : model.generate_particles(previous, Move::sweep, o, 200, rng)) {
    EXPECT_FALSE(s.detected);
    EXPECT_FALSE(std::abs(s.victim_x - 2.0) < 3.0 && s.victim_y > -0.5 && s.victim_y < 12.5)
        << s.victim_x << ", " << s.victim_y;
  }
}

TEST(SarSweep, HeuristicValuesTheOrderOfThePathNotTheStraightLine) {
  SearchProblem plain_problem = swept_problem();
  plain_problem.sweep.clear();
  const VictimSearchModel plain(plain_problem);
  const VictimSearchModel swept(swept_problem());
  // Near in a straight line but late on the path (its third leg), and far
  // in a straight line but early on it (its first leg).
  const SearchState near_late = uav_at(2.0, 2.0, 16.0, 0.0, {7.0, 10.0});
  const SearchState far_early = uav_at(2.0, 2.0, 16.0, 0.0, {2.0, 40.0});
  EXPECT_GT(plain.heuristic_value(near_late), plain.heuristic_value(far_early));
  EXPECT_GT(swept.heuristic_value(far_early), swept.heuristic_value(near_late));
  // Once the path is past a victim (missed there), the straight line values
  // it again: the nearer, the more.
  EXPECT_GT(swept.heuristic_value(uav_at(2.0, 50.0, 16.0, 48.0, {2.0, 40.0})),
            swept.heuristic_value(uav_at(2.0, 50.0, 16.0, 48.0, {2.0, 20.0})));
}

TEST(SarSweep, ChangesAsFarAsASweepFliesAreFlagged) {
  const VictimSearchModel before(swept_problem());
  // A mast on the path 8 m ahead: beyond every one of the seven moves
  // (4.21 m at most), on the sweep's way.
  abt::sar::ObstacleFound mast;
  mast.box.min = {1.5, 9.0, 0.0};
  mast.box.max = {2.5, 11.0, 20.0};
  VictimSearchModel after = before;
  after.apply_change(mast);
  const SearchState s = uav_at(2.0, 2.0, 16.0, 0.0, {20.0, 40.0});
  abt::Rng r1(4);
  abt::Rng r2(4);
  EXPECT_FALSE(before.next_state(s, Move::sweep, r1).crashed);
  EXPECT_TRUE(after.next_state(s, Move::sweep, r2).crashed);
  EXPECT_TRUE(abt::has(after.affected(mast, s), abt::Affected::transition));
  // Ground seen where the sweep ends changes its eps: flagged too.
  VictimSearchModel seen = before;
  const abt::sar::GroundSeen ahead{before.footprint_at({2.0, 10.0, 16.0})};
  seen.apply_change(ahead);
  EXPECT_NE(before.reward(s, Move::sweep, before.next_state(s, Move::sweep, r1)),
            seen.reward(s, Move::sweep, seen.next_state(s, Move::sweep, r2)));
  EXPECT_TRUE(abt::has(seen.affected(ahead, s), abt::Affected::reward));
}

TEST(SarSweep, ABadPathIsRefused) {
  SearchProblem p = swept_problem();
  p.sweep = {{2.0, 2.0}};
  EXPECT_THROW(VictimSearchModel{p}, abt::InvalidArgument);
  p = swept_problem();
  p.sweep[2] = {70.0, 60.0};
  try {
    (void)VictimSearchModel(p);
    ADD_FAILURE() << "accepted a point outside the area";
  } catch (const abt::InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "sweep[2]: (70, 60) is not a point of the survey area");
  }
  p = swept_problem();
  p.settings.sweep_step = 0.0;
  try {
    (void)VictimSearchModel(p);
    ADD_FAILURE() << "accepted a path without a step";
  } catch (const abt::InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()),
              "settings.sweep_step: must be positive with a survey path, got 0");
  }
}

}  // namespace
