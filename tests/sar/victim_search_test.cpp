// The victim-search POMDP model: actions and geofence, detection and
// confidence, crash, terminal conditions, observation keys, the belief's
// support, replenishment, and a short plan with the solver.
#include "abt/sar/victim_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "abt/errors.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/solver.hpp"
#include "sar/exact_trial.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::Move;
using abt::sar::SearchProblem;
using abt::sar::SearchState;
using abt::sar::VictimSearchModel;

/// The paper's trial, with no position noise so that steps are exact.
SearchProblem exact_problem() { return abt::sar::test::exact_trial_problem(); }

SearchState at(double x, double y, double z, double vx, double vy) {
  SearchState s;
  s.x = x;
  s.y = y;
  s.z = z;
  s.victim_x = vx;
  s.victim_y = vy;
  return s;
}

TEST(VictimSearch, HorizontalStepsKeepFortyPercentOverlap) {
  const VictimSearchModel model(exact_problem());
  // Footprint 7.01 x 5.17 m at 16 m (forward along the 5.17 m side), 60 % of it.
  EXPECT_NEAR(model.displacement(Move::forward, 16.0).y(), 0.6 * 16.0 * 1.52 / 4.7, 1e-12);
  EXPECT_NEAR(model.displacement(Move::right, 16.0).x(), 0.6 * 16.0 * 2.06 / 4.7, 1e-12);
  EXPECT_NEAR(model.displacement(Move::forward, 16.0).y(), 3.10, 0.005);
  EXPECT_NEAR(model.displacement(Move::right, 16.0).x(), 4.21, 0.005);
  EXPECT_NEAR(model.displacement(Move::left, 5.25).x(), -0.6 * 2.30, 0.005);
  EXPECT_NEAR(model.displacement(Move::backward, 5.25).y(), -0.6 * 1.70, 0.005);
  EXPECT_EQ(model.displacement(Move::up, 10.0), Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(model.displacement(Move::down, 10.0), Eigen::Vector3d(0, 0, -2));
  EXPECT_EQ(model.displacement(Move::hover, 10.0), Eigen::Vector3d::Zero());
}

TEST(VictimSearch, HeadingRotatesTheSteps) {
  SearchProblem p = exact_problem();
  p.settings.yaw = -M_PI / 2;  // compass heading 90 deg: forward is east
  const VictimSearchModel model(p);
  const Eigen::Vector3d forward = model.displacement(Move::forward, 16.0);
  EXPECT_NEAR(forward.x(), 3.10, 0.005);
  EXPECT_NEAR(forward.y(), 0.0, 1e-12);
}

TEST(VictimSearch, FootprintIsTheCamerasProjection) {
  SearchProblem p = exact_problem();
  p.camera.pitch_deg = 15.0;
  p.settings.yaw = 0.7;
  const VictimSearchModel model(p);
  abt::Rng rng(13);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d uav{abt::uniform_real(rng, 0, 24), abt::uniform_real(rng, 0, 62),
                              abt::uniform_real(rng, 5.25, 16)};
    const abt::sar::Footprint scaled = model.footprint_at(uav);
    const abt::sar::Footprint direct = abt::sar::project_footprint(p.camera, uav, 0.7);
    for (std::size_t c = 0; c < 4; ++c) {
      EXPECT_NEAR((scaled.corners[c] - direct.corners[c]).norm(), 0.0, 1e-9);
    }
  }
}

TEST(VictimSearch, ClimbStopsAtTheLimitsAndIsRefusedThere) {
  const VictimSearchModel model(exact_problem());
  EXPECT_NEAR(model.setpoint({5, 5, 6}, Move::down).z(), 5.25, 1e-12);
  EXPECT_TRUE(std::isnan(model.setpoint({5, 5, 5.25}, Move::down).z()));
  EXPECT_TRUE(std::isnan(model.setpoint({5, 5, 16}, Move::up).z()));
  EXPECT_NEAR(model.setpoint({5, 5, 15}, Move::up).z(), 16.0, 1e-12);
}

TEST(VictimSearch, ADetectionPriorIsNormalAboutTheDetection) {
  SearchProblem p = exact_problem();
  p.prior.kind = abt::sar::VictimPrior::Kind::detection;
  p.prior.detection = Eigen::Vector2d(12.0, 30.0);
  p.prior.detection_sd = 0.8;
  const VictimSearchModel model(p);
  abt::Rng rng(5);
  constexpr int kDraws = 4000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector2d squares = Eigen::Vector2d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    const SearchState s = model.sample_initial_state(rng);
    const Eigen::Vector2d d(s.victim_x - 12.0, s.victim_y - 30.0);
    sum += d;
    squares += d.cwiseProduct(d);
  }
  // Means within 4 standard errors (0.8 / sqrt(4000) = 0.013), sds within 5 %.
  EXPECT_NEAR(sum.x() / kDraws, 0.0, 0.05);
  EXPECT_NEAR(sum.y() / kDraws, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(squares.x() / kDraws), 0.8, 0.04);
  EXPECT_NEAR(std::sqrt(squares.y() / kDraws), 0.8, 0.04);
  p.prior.detection_sd = 0.0;
  EXPECT_EQ(abt::sar::test::error_of([&] { (void)VictimSearchModel(p); }),
            "prior.detection_sd: must be positive, got 0");
  p.prior.detection_sd = 1.0;
  p.prior.detection.x() = std::nan("");
  EXPECT_EQ(abt::sar::test::error_of([&] { (void)VictimSearchModel(p); }),
            "prior.detection: must be finite");
}

TEST(VictimSearch, GeofenceHoldsTheUavAndCostsROut) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(1);
  const SearchState s = at(0.5, 0.5, 16, 20, 50);
  const auto step = model.step(s, Move::backward, rng);  // y would be -2.6
  EXPECT_TRUE(step.next_state.out_of_region);
  EXPECT_DOUBLE_EQ(step.next_state.x, 0.5);
  EXPECT_DOUBLE_EQ(step.next_state.y, 0.5);
  EXPECT_DOUBLE_EQ(step.reward, -25.0);
  EXPECT_FALSE(step.terminal);
  // The next good move clears the flag.
  const auto back = model.step(step.next_state, Move::forward, rng);
  EXPECT_FALSE(back.next_state.out_of_region);
  EXPECT_NEAR(back.next_state.y, 0.5 + 3.10, 0.005);
}

TEST(VictimSearch, VictimUnderTheFootprintIsDetectedWithModelledConfidence) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(2);
  // From (5, 5, 16) forward to (5, 8.10, 16); the victim 1 m east of there.
  const auto step = model.step(at(5, 5, 16, 6, 8.1), Move::forward, rng);
  ASSERT_TRUE(step.next_state.detected);
  const double distance = 1.0 + std::abs(8.1 - step.next_state.y) + 16.0;
  EXPECT_NEAR(step.next_state.confidence, model.settings().confidence_model()(distance), 1e-12);
  EXPECT_TRUE(step.observation.detected);
  EXPECT_NEAR(step.observation.victim_x, 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(step.observation.confidence, step.next_state.confidence);
  // Algorithm 1's detection branch at the top altitude: r_dtc only.
  EXPECT_DOUBLE_EQ(step.reward, 25.0);
  EXPECT_FALSE(step.terminal);
}

TEST(VictimSearch, ACurveByHeightGivesTheConfidenceOfTheUavsHeight) {
  SearchProblem p = exact_problem();
  p.settings.confidence_by_height = abt::sar::HeightCurve{{{14.0, 0.7}, {16.0, 0.35}}};
  p.settings.threshold = 0.6;
  const VictimSearchModel model(std::move(p));
  abt::Rng rng(2);
  // The step of the test above: 1 m east of the victim at 16 m.
  const auto top = model.step(at(5, 5, 16, 6, 8.1), Move::forward, rng);
  ASSERT_TRUE(top.next_state.detected);
  EXPECT_DOUBLE_EQ(top.next_state.confidence, 0.35);
  EXPECT_DOUBLE_EQ(top.observation.confidence, 0.35);
  EXPECT_FALSE(top.terminal);
  // Two metres down: 0.7 >= zeta confirms, where Eq. zeta (0.18 at the
  // Manhattan distance of 15 m) would not.
  const auto low = model.step(top.next_state, Move::down, rng);
  ASSERT_TRUE(low.next_state.detected);
  EXPECT_NEAR(low.next_state.z, 14.0, 1e-9);
  EXPECT_NEAR(low.next_state.confidence, 0.7, 1e-9);
  EXPECT_TRUE(low.terminal);
}

TEST(VictimSearch, DescendingOverTheVictimConfirmsIt) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(3);
  // At 8 m directly above: c = 0.1 + 0.9 * 8 / 10.75 = 0.77 < 0.85.
  SearchState s = at(10, 10, 8, 10, 10);
  s.detected = true;
  s.confidence = model.modelled_confidence(s);
  ASSERT_LT(s.confidence, 0.85);
  ASSERT_FALSE(model.is_terminal(s));
  const auto step = model.step(s, Move::down, rng);  // to 6 m: c = 0.937
  EXPECT_NEAR(step.next_state.confidence, 0.1 + 0.9 * 10.0 / 10.75, 1e-12);
  EXPECT_TRUE(step.terminal);
  const double lowness = 1.0 - (6.0 - 5.25) / 10.75;
  EXPECT_NEAR(step.reward, 25.0 + 25.0 * lowness + 50.0, 1e-9);
}

TEST(VictimSearch, ExplorationRewardUsesDistanceAndLowness) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(4);
  // Hover at 16 m far from the victim: action cost and distance cost, nothing seen yet.
  const auto step = model.step(at(2, 2, 16, 20, 60), Move::hover, rng);
  ASSERT_FALSE(step.next_state.detected);
  const double d_v = 18.0 + 58.0;
  const double expected = -2.5 - 25.0 * (1.0 - std::pow(0.5, 4.0 * d_v / model.survey_span()));
  EXPECT_NEAR(step.reward, expected, 1e-9);
  EXPECT_NEAR(model.survey_span(), 24.15 + 62.35, 0.02);  // WGS84 extents of the corners
}

TEST(VictimSearch, SeenGroundCostsROverlap) {
  SearchProblem p = exact_problem();
  auto seen = std::make_shared<abt::sar::FootprintMap>(p.area, 0.5);
  const VictimSearchModel plain(p);
  seen->mark_seen(plain.footprint_at({10, 10, 16}));
  p.seen = seen;
  const VictimSearchModel model(p);
  abt::Rng rng(5);
  const SearchState s = at(10, 10, 16, 10.5, 60);
  const double fresh = plain.step(s, Move::hover, rng).reward;
  const double again = model.step(s, Move::hover, rng).reward;
  EXPECT_NEAR(again - fresh, -5.0, 1e-9);  // eps = 1 over a footprint seen before
}

TEST(VictimSearch, FlyingIntoTheTreeCrashes) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(6);
  // The default scenario's tree: centre (12, 44), 2.5 m radius, 5 m tall.
  const auto step = model.step(at(12, 44, 6, 1, 1), Move::down, rng);  // to 5.25 m
  EXPECT_TRUE(step.next_state.crashed);
  EXPECT_TRUE(step.terminal);
  EXPECT_DOUBLE_EQ(step.reward, -50.0);
  EXPECT_TRUE(step.observation.obstacle_ahead);
  // Low beside the tree nothing happens, and the flag reports the tree ahead:
  // from y = 40.52 the next forward step (to 41.54, UAV radius 0.35) reaches
  // the canopy's voxels, which start at y = 41.5.
  const auto beside = model.step(at(12, 39.5, 5.25, 1, 1), Move::forward, rng);
  EXPECT_FALSE(beside.next_state.crashed);
  EXPECT_NEAR(beside.next_state.y, 39.5 + 0.6 * 5.25 * 1.52 / 4.7, 1e-9);
  EXPECT_TRUE(beside.observation.obstacle_ahead);
  EXPECT_TRUE(model.obstacle_ahead({12, 40.52, 5.25}, Move::forward));
  EXPECT_FALSE(model.obstacle_ahead({12, 40.52, 5.25}, Move::backward));
  EXPECT_TRUE(model.obstacle_ahead({12, 44, 6}, Move::down));  // onto the canopy
  // At 6 m the UAV clears the 5 m tree; in the open nothing is ahead.
  const auto over = model.step(at(12, 39.5, 6, 1, 1), Move::forward, rng);
  EXPECT_FALSE(over.observation.obstacle_ahead);
  const auto clear = model.step(at(3, 10, 5.25, 1, 1), Move::forward, rng);
  EXPECT_FALSE(clear.observation.obstacle_ahead);
}

TEST(VictimSearch, AClearanceKeepsMovesOffObstaclesButLetsTheUavOut) {
  SearchProblem p = exact_problem();
  p.settings.clearance = 1.0;
  const VictimSearchModel wary(p);
  const VictimSearchModel plain(exact_problem());
  abt::Rng rng(6);
  // The tree of the test above; forward from y = 39.5 at 5.25 m ends at
  // 40.52, 0.98 m short of the canopy's voxels (y = 41.5): clear by the
  // radius (0.35 m), not by the radius and the clearance (1.35 m).
  const SearchState s = at(12, 39.5, 5.25, 1, 1);
  EXPECT_FALSE(plain.step(s, Move::forward, rng).next_state.crashed);
  const auto near = wary.step(s, Move::forward, rng);
  EXPECT_TRUE(near.next_state.crashed);
  EXPECT_TRUE(near.observation.obstacle_ahead);
  EXPECT_TRUE(wary.obstacle_ahead({12, 39.5, 5.25}, Move::forward));
  EXPECT_FALSE(plain.obstacle_ahead({12, 39.5, 5.25}, Move::forward));
  // A UAV already within the clearance keeps the radius alone: backing away
  // is no crash, and flying on into the canopy still is.
  const SearchState close = at(12, 40.52, 5.25, 1, 1);
  EXPECT_FALSE(wary.step(close, Move::backward, rng).next_state.crashed);
  EXPECT_TRUE(wary.step(close, Move::forward, rng).next_state.crashed);
  // Away from every obstacle the clearance changes nothing.
  EXPECT_FALSE(wary.step(at(3, 10, 5.25, 1, 1), Move::forward, rng).next_state.crashed);
  p.settings.clearance = -0.5;
  EXPECT_EQ(abt::sar::test::error_of([&] { (void)VictimSearchModel(p); }),
            "settings.clearance: must be >= 0, got -0.5");
}

TEST(VictimSearch, TerminalAtConfirmationTimeOutOrCrash) {
  const VictimSearchModel model(exact_problem());
  SearchState s = at(5, 5, 16, 50, 50);
  EXPECT_FALSE(model.is_terminal(s));
  s.steps = 150;  // 150 * 4 s = t_max
  EXPECT_TRUE(model.is_terminal(s));
  s.steps = 149;
  EXPECT_FALSE(model.is_terminal(s));
  s.crashed = true;
  EXPECT_TRUE(model.is_terminal(s));
  s = at(5, 5, 6, 5, 5);
  s.detected = true;
  s.confidence = 0.85;
  EXPECT_TRUE(model.is_terminal(s));
}

TEST(VictimSearch, WholeAreaSeenEndsTheSearch) {
  SearchProblem p = exact_problem();
  auto seen = std::make_shared<abt::sar::FootprintMap>(p.area, 2.0);
  for (double x = 0; x <= 26; x += 4) {
    for (double y = 0; y <= 64; y += 3)
      seen->mark_seen(VictimSearchModel(p).footprint_at({x, y, 16}));
  }
  ASSERT_DOUBLE_EQ(seen->coverage(), 1.0);
  p.seen = seen;
  const VictimSearchModel model(p);
  EXPECT_TRUE(model.area_explored());
  EXPECT_TRUE(model.is_terminal(at(5, 5, 16, 50, 50)));
  // A camera that can miss the victim leaves it possibly anywhere it
  // looked: the search goes on.
  p.settings.miss_probability = 0.1;
  const VictimSearchModel missing(p);
  EXPECT_FALSE(missing.area_explored());
  EXPECT_FALSE(missing.is_terminal(at(5, 5, 16, 50, 50)));
}

TEST(VictimSearch, AreaPriorDrawsTheVictimWhereTheCameraHasNotLooked) {
  // The southern half of the area seen: the paper's model puts no victim
  // there; with a miss probability of 0.25 it keeps a share of
  // 0.25 / (0.25 + 1) = 0.2 of them there (the halves are nearly equal).
  SearchProblem p = exact_problem();
  auto seen = std::make_shared<abt::sar::FootprintMap>(p.area, 0.5);
  for (double x = 0; x <= 26; x += 3) {
    for (double y = 0; y <= 28; y += 2) {
      seen->mark_seen(VictimSearchModel(p).footprint_at({x, y, 16}));
    }
  }
  ASSERT_GT(seen->coverage(), 0.4);
  ASSERT_LT(seen->coverage(), 0.6);
  p.seen = seen;
  const auto share_seen = [&](const SearchProblem& problem) {
    const VictimSearchModel model(problem);
    abt::Rng rng(23);
    double in_seen = 0.0;
    constexpr int kDraws = 4000;
    for (int i = 0; i < kDraws; ++i) {
      const SearchState s = model.sample_initial_state(rng);
      in_seen += seen->seen_at({s.victim_x, s.victim_y}) ? 1.0 : 0.0;
    }
    return in_seen / kDraws;
  };
  EXPECT_EQ(share_seen(p), 0.0);
  p.settings.miss_probability = 0.25;
  const double c = seen->coverage();
  const double expected = 0.25 * c / (0.25 * c + (1.0 - c));
  // Standard error about 0.0064 at 4000 draws; allow four of them.
  EXPECT_NEAR(share_seen(p), expected, 0.026);
}

TEST(VictimSearch, AreaPriorSpreadsOverTheSurvey) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(7);
  double mean_x = 0.0;
  double mean_y = 0.0;
  constexpr int kDraws = 4000;
  for (int i = 0; i < kDraws; ++i) {
    const SearchState s = model.sample_initial_state(rng);
    ASSERT_TRUE(model.inside_area({s.victim_x, s.victim_y}));
    ASSERT_DOUBLE_EQ(s.z, 16.0);
    mean_x += s.victim_x / kDraws;
    mean_y += s.victim_y / kDraws;
  }
  // Uniform over about 24.15 x 62.35 m: the mean is the centre, SE ~0.11 / 0.29 m.
  EXPECT_NEAR(mean_x, 12.05, 0.5);
  EXPECT_NEAR(mean_y, 31.18, 1.2);
}

TEST(VictimSearch, FootprintPriorStaysUnderTheFootprint) {
  SearchProblem p = exact_problem();
  p.prior.kind = abt::sar::VictimPrior::Kind::footprint;
  p.prior.footprint_at = {12, 20, 16};
  p.prior.absent_probability = 0.25;
  p.start = {12, 20, 16};
  const VictimSearchModel model(p);
  const abt::sar::Footprint f = model.footprint_at(p.prior.footprint_at);
  abt::Rng rng(8);
  int absent = 0;
  constexpr int kDraws = 2000;
  for (int i = 0; i < kDraws; ++i) {
    const SearchState s = model.sample_initial_state(rng);
    if (!s.victim_present) {
      ++absent;
      EXPECT_FALSE(s.detected);
      continue;
    }
    EXPECT_TRUE(f.contains({s.victim_x, s.victim_y}));
    EXPECT_TRUE(s.detected);  // the inspection starts over the detection
  }
  EXPECT_NEAR(absent / double(kDraws), 0.25, 0.03);  // 3 SE
}

TEST(VictimSearch, ObservationKeyBucketsContinuousParts) {
  const VictimSearchModel model(exact_problem());
  // Positions to the nearest 2 m, victim estimates to the nearest 2 m,
  // confidence to the nearest 0.1.
  abt::sar::SearchObservation a;
  a.x = 3.2;
  a.y = 7.9;
  a.z = 16.0;
  abt::sar::SearchObservation b = a;
  b.x = 4.9;   // 2.45 -> 2, as 1.6 -> 2
  b.z = 15.9;  // a UAV just under the ceiling stays in the top bucket
  EXPECT_EQ(model.observation_key(a), model.observation_key(b));
  b.x = 5.1;  // 2.55 -> 3
  EXPECT_NE(model.observation_key(a), model.observation_key(b));
  // Without a detection the victim fields do not matter.
  b = a;
  b.victim_x = 100.0;
  EXPECT_EQ(model.observation_key(a), model.observation_key(b));
  a.detected = b.detected = true;
  a.confidence = 0.41;
  b.confidence = 0.44;
  b.victim_x = a.victim_x = 10.0;
  EXPECT_EQ(model.observation_key(a), model.observation_key(b));
  b.confidence = 0.46;
  EXPECT_NE(model.observation_key(a), model.observation_key(b));
  b.confidence = 0.41;
  b.victim_x = 11.2;  // 5.6 -> 6, against 5
  EXPECT_NE(model.observation_key(a), model.observation_key(b));
}

TEST(VictimSearch, RewardsStayInsideTheRange) {
  const VictimSearchModel model(exact_problem());
  const abt::RewardRange range = model.reward_range();
  EXPECT_LE(range.min, -50.0);
  EXPECT_GE(range.max, 100.0);
}

TEST(VictimSearch, HeuristicPrefersBeingCloserToTheVictim) {
  const VictimSearchModel model(exact_problem());
  const double far = model.heuristic_value(at(0, 0, 16, 20, 60));
  const double near = model.heuristic_value(at(15, 50, 16, 20, 60));
  EXPECT_GT(near, far);
  SearchState over = at(20, 60, 8, 20, 60);
  over.detected = true;
  over.confidence = model.modelled_confidence(over);
  EXPECT_GT(model.heuristic_value(over), near);
  SearchState absent = at(0, 0, 16, 0, 0);
  absent.victim_present = false;
  EXPECT_LT(model.heuristic_value(absent), 0.0);
}

TEST(VictimSearch, GeneratedParticlesAgreeWithTheObservation) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(9);
  std::vector<SearchState> previous;
  for (int i = 0; i < 50; ++i) previous.push_back(model.sample_initial_state(rng));
  abt::sar::SearchObservation seen;
  seen.x = 4.0;
  seen.y = 3.1;
  seen.z = 16.0;
  seen.detected = true;
  seen.victim_x = 5.0;
  seen.victim_y = 4.0;
  seen.confidence = 0.15;
  const auto made = model.generate_particles(previous, Move::forward, seen, 40, rng);
  ASSERT_FALSE(made.empty());
  for (const SearchState& s : made) {
    EXPECT_TRUE(s.detected);
    EXPECT_TRUE(s.victim_present);
    EXPECT_NEAR(s.x, 4.0, 1e-9);  // no position noise in this problem
    EXPECT_GT(model.observation_likelihood(s, Move::forward, seen), 0.0);
  }
  abt::sar::SearchObservation nothing = seen;
  nothing.detected = false;
  nothing.confidence = 0.0;
  const auto elsewhere = model.generate_particles(previous, Move::forward, nothing, 40, rng);
  ASSERT_EQ(elsewhere.size(), 40U);
  const abt::sar::Footprint f = model.footprint_at({4.0, 3.1, 16.0});
  for (const SearchState& s : elsewhere) EXPECT_FALSE(f.contains({s.victim_x, s.victim_y}));
}

TEST(VictimSearch, NoDetectionKeepsTheBeliefsVictimsWhereTheCameraDidNotLook) {
  // An inspection's prior (the footprint about a detection): the victims
  // come from the belief. Half of it under the camera at (4, 3.1, 16), half
  // far off. Without a miss, a step without a detection leaves only the far
  // half; with a quarter of the steps over the victim missed, the near half
  // keeps its posterior share, 0.5 * 0.25 / (0.5 * 0.25 + 0.5) = 0.2.
  SearchProblem p = exact_problem();
  p.prior.kind = abt::sar::VictimPrior::Kind::footprint;
  p.prior.footprint_at = {4.0, 3.1, 16.0};
  abt::Rng rng(21);
  SearchState near = at(4, 3.1, 16, 5, 4);
  SearchState far = at(4, 3.1, 16, 20, 50);
  const std::vector<SearchState> previous{near, far};
  abt::sar::SearchObservation nothing;
  nothing.x = 4.0;
  nothing.y = 3.1;
  nothing.z = 16.0;
  const auto share_near = [&](const VictimSearchModel& model) {
    const auto made = model.generate_particles(previous, Move::hover, nothing, 4000, rng);
    EXPECT_EQ(made.size(), 4000U);
    double count = 0.0;
    for (const SearchState& s : made) {
      EXPECT_FALSE(s.detected);
      const bool at_near = s.victim_x == near.victim_x && s.victim_y == near.victim_y;
      EXPECT_TRUE(at_near || (s.victim_x == far.victim_x && s.victim_y == far.victim_y));
      count += at_near ? 1.0 : 0.0;
    }
    return count / static_cast<double>(made.size());
  };
  EXPECT_EQ(share_near(VictimSearchModel(p)), 0.0);
  p.settings.miss_probability = 0.25;
  // Standard error sqrt(0.2 * 0.8 / 4000) = 0.0063; allow four of them.
  EXPECT_NEAR(share_near(VictimSearchModel(p)), 0.2, 0.026);
}

TEST(VictimSearch, NoDetectionOverTheAreaDrawsTheVictimAfreshFromTheSeenMap) {
  // The search's prior (the area): the victim is static, so its belief is
  // what the seen map leaves of the prior, however few states the previous
  // belief held. Two previous states; ground seen at (12, 40) keeps a
  // victim with the miss probability, 0.25, against unseen ground of the
  // same shape at (12, 20); the camera's footprint now, at (4, 3.1), keeps
  // none without a miss.
  SearchProblem p = exact_problem();
  p.settings.miss_probability = 0.25;
  VictimSearchModel model(p);
  const abt::sar::Footprint looked = model.footprint_at({12.0, 40.0, 16.0});
  const abt::sar::Footprint unseen = model.footprint_at({12.0, 20.0, 16.0});
  model.apply_change(abt::sar::GroundSeen{looked});
  abt::Rng rng(24);
  const std::vector<SearchState> previous{at(4, 3.1, 16, 5, 4), at(4, 3.1, 16, 20, 50)};
  abt::sar::SearchObservation nothing;
  nothing.x = 4.0;
  nothing.y = 3.1;
  nothing.z = 16.0;
  constexpr std::size_t kCount = 20000;
  const auto made = model.generate_particles(previous, Move::hover, nothing, kCount, rng);
  ASSERT_EQ(made.size(), kCount);
  std::set<std::pair<double, double>> distinct;
  double in_looked = 0.0;
  double in_unseen = 0.0;
  double under_camera = 0.0;
  const abt::sar::Footprint camera = model.footprint_at({4.0, 3.1, 16.0});
  for (const SearchState& s : made) {
    EXPECT_FALSE(s.detected);
    distinct.insert({s.victim_x, s.victim_y});
    in_looked += looked.contains({s.victim_x, s.victim_y}) ? 1.0 : 0.0;
    in_unseen += unseen.contains({s.victim_x, s.victim_y}) ? 1.0 : 0.0;
    under_camera += camera.contains({s.victim_x, s.victim_y}) ? 1.0 : 0.0;
  }
  EXPECT_GT(distinct.size(), kCount - 10);
  // About 1.4 % of the draws in the unseen footprint (280); the ratio's
  // standard error is about 0.25 sqrt(1/70 + 1/280) = 0.033: allow three.
  ASSERT_GT(in_unseen, 150.0);
  EXPECT_NEAR(in_looked / in_unseen, 0.25, 0.1);
  // Under the camera: kept only with the miss probability.
  EXPECT_NEAR(under_camera / in_unseen, 0.25, 0.1);
}

TEST(VictimSearch, MissesTheVictimUnderTheCameraAtTheMissProbability) {
  SearchProblem p = exact_problem();
  p.settings.miss_probability = 0.25;
  const VictimSearchModel model(p);
  abt::Rng rng(22);
  double detected = 0.0;
  constexpr int kSteps = 4000;
  for (int i = 0; i < kSteps; ++i) {
    const auto step = model.step(at(5, 5, 16, 6, 5.5), Move::hover, rng);
    EXPECT_EQ(step.observation.detected, step.next_state.detected);
    if (!step.next_state.detected) {
      EXPECT_EQ(step.next_state.confidence, 0.0);
    }
    detected += step.next_state.detected ? 1.0 : 0.0;
  }
  // Standard error sqrt(0.75 * 0.25 / 4000) = 0.0068; allow four of them.
  EXPECT_NEAR(detected / kSteps, 0.75, 0.028);
  p.settings.miss_probability = 1.0;
  EXPECT_THROW(VictimSearchModel{p}, abt::InvalidArgument);
}

TEST(VictimSearch, LikelihoodIsZeroBeyondThreeStandardDeviations) {
  // No position noise here: the spread is half the 2 m bucket, 1 m.
  const VictimSearchModel model(exact_problem());
  const SearchState s = at(5, 5, 16, 20, 50);
  abt::sar::SearchObservation o;
  o.x = 7.9;
  o.y = 5.0;
  o.z = 16.0;
  EXPECT_GT(model.observation_likelihood(s, Move::hover, o), 0.0);
  o.x = 8.1;
  EXPECT_EQ(model.observation_likelihood(s, Move::hover, o), 0.0);
}

TEST(VictimSearch, LikelihoodIsZeroWhenTheDetectionDisagrees) {
  const VictimSearchModel model(exact_problem());
  abt::Rng rng(10);
  const auto step = model.step(at(5, 5, 16, 6, 8.1), Move::forward, rng);
  ASSERT_TRUE(step.observation.detected);
  EXPECT_GT(model.observation_likelihood(step.next_state, Move::forward, step.observation), 0.9);
  abt::sar::SearchObservation other = step.observation;
  other.detected = false;
  EXPECT_EQ(model.observation_likelihood(step.next_state, Move::forward, other), 0.0);
}

TEST(VictimSearch, RejectsABadProblem) {
  SearchProblem p = exact_problem();
  p.start = {-5, 0, 16};
  EXPECT_THROW((void)VictimSearchModel(p), abt::InvalidArgument);
  p = exact_problem();
  p.start = {5, 5, 3};
  EXPECT_THROW((void)VictimSearchModel(p), abt::InvalidArgument);
  p = exact_problem();
  p.settings.overlap = 1.0;
  try {
    (void)VictimSearchModel(p);
    FAIL() << "overlap 1 was accepted";
  } catch (const abt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("settings.overlap"), std::string::npos) << e.what();
  }
  p = exact_problem();
  p.prior.absent_probability = 1.0;
  EXPECT_THROW((void)VictimSearchModel(p), abt::InvalidArgument);
}

TEST(VictimSearch, SolverPlansAndFollowsAnObservation) {
  abt::SolverOptions options;
  options.seed = 11;
  options.initial_particles = 500;
  options.min_particles = 200;
  abt::Solver<VictimSearchModel> solver(VictimSearchModel(exact_problem()), options);
  const auto improved = solver.improve(abt::Budget::episodes(2000));
  EXPECT_EQ(improved.episodes, 2000U);
  const auto action = solver.best_action();
  ASSERT_TRUE(action.has_value());
  // Moving away from the area from the start corner only costs r_out.
  EXPECT_NE(*action, Move::backward);
  EXPECT_NE(*action, Move::left);
  // The world's answer to that action from the start, with no victim in view.
  abt::Rng world(12);
  SearchState truth = at(0, 0, 16, 20, 55);
  const auto step = solver.model().step(truth, *action, world);
  const auto update = solver.update(*action, step.observation);
  EXPECT_NE(update.status, abt::UpdateStatus::depleted);
  EXPECT_GE(solver.root_particles().size(), 200U);
}

}  // namespace
