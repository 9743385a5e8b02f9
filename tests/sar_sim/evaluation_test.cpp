// Monte Carlo evaluation: the paper's outcome definitions, the statistics of
// the time to locate, the paper's figures, and runs that do not depend on the
// number of threads.
#include "abt/sar/sim/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "abt/sar/sim/mission.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::EvaluationCell;
using abt::sar::FlightMode;
using abt::sar::RunRecord;
using abt::sar::test::error_of;

RunRecord outcome(bool tp, bool fp, std::optional<double> time, std::size_t inspections = 0) {
  RunRecord r;
  r.true_positive = tp;
  r.false_positive = fp;
  r.false_negative = !tp;
  r.time_to_locate = time;
  r.flight_time = time.value_or(600.0);
  r.inspections.resize(inspections);
  return r;
}

TEST(Evaluation, SummaryCountsThePapersOutcomes) {
  // Five runs as the paper's mission (L1) row: all five found the victim, one
  // also reported the car (a run can be TP and FP at once).
  std::vector<RunRecord> runs = {outcome(true, false, 100.0), outcome(true, true, 110.0, 2),
                                 outcome(true, false, 120.0), outcome(true, false, 130.0),
                                 outcome(true, false, 140.0)};
  const EvaluationCell c = abt::sar::summarise(FlightMode::mission, "L1", runs);
  EXPECT_EQ(c.runs, 5u);
  EXPECT_DOUBLE_EQ(c.true_positive, 1.0);
  EXPECT_DOUBLE_EQ(c.false_positive, 0.2);
  EXPECT_DOUBLE_EQ(c.false_negative, 0.0);
  EXPECT_EQ(c.located, 5u);
  EXPECT_DOUBLE_EQ(c.mean_time, 120.0);
  // Sample SD of 100..140 step 10: sqrt(250) = 15.811; SE = SD / sqrt(5).
  EXPECT_NEAR(c.sd_time, 15.8114, 1e-4);
  EXPECT_NEAR(c.se_time, 15.8114 / std::sqrt(5.0), 1e-4);
  EXPECT_DOUBLE_EQ(c.mean_inspections, 0.4);
}

TEST(Evaluation, TimesOnlyOverLocatedRuns) {
  std::vector<RunRecord> runs = {outcome(false, false, std::nullopt), outcome(true, false, 50.0)};
  const EvaluationCell c = abt::sar::summarise(FlightMode::offboard, "L2", runs);
  EXPECT_DOUBLE_EQ(c.false_negative, 0.5);
  EXPECT_EQ(c.located, 1u);
  EXPECT_DOUBLE_EQ(c.mean_time, 50.0);
  EXPECT_TRUE(std::isnan(c.sd_time));  // one located run: no spread
  const EvaluationCell none = abt::sar::summarise(FlightMode::offboard, "L2", {});
  EXPECT_TRUE(std::isnan(none.true_positive));
  EXPECT_TRUE(std::isnan(none.mean_time));
}

TEST(Evaluation, CountsThePlannerStepsOverTheVictimThatStayedSilent) {
  // The victim at (10, 20). RGB at 16 m: 7.01 x 5.17 m. Steps ending over it
  // (one silent, one detected), one 5 m east of it (outside), one with no
  // pose (not counted).
  RunRecord run = outcome(true, false, 100.0);
  run.victim = Eigen::Vector2d(10.0, 20.0);
  const auto step = [](double x, double y, bool detected) {
    abt::sar::StepRecord s;
    s.observation.x = x;
    s.observation.y = y;
    s.observation.z = 16.0;
    s.observation.detected = detected;
    s.observation.confidence = detected ? 0.375 : 0.0;
    return s;
  };
  run.steps = {step(10.0, 20.0, false), step(11.0, 21.0, true), step(15.0, 20.0, false),
               step(std::nan(""), 20.0, false)};
  abt::sar::count_steps_over_victim(run, abt::sar::Camera::rgb(), 0.0);
  EXPECT_EQ(run.steps_over_victim, 2u);
  EXPECT_EQ(run.silent_over_victim, 1u);
  // The detected one's height and confidence; the one outside does not count.
  EXPECT_EQ(run.confidence_over_victim, (std::vector<std::pair<double, double>>{{16.0, 0.375}}));
  RunRecord none = outcome(true, false, 100.0);
  none.steps = run.steps;
  abt::sar::count_steps_over_victim(none, abt::sar::Camera::rgb(), 0.0);  // no victim
  EXPECT_EQ(none.steps_over_victim, 0u);
  const std::vector<RunRecord> runs = {run, run, none};
  const abt::sar::EvaluationCell cell = abt::sar::summarise(FlightMode::offboard, "L1", runs);
  EXPECT_DOUBLE_EQ(cell.silent_over_victim, 0.5);
  ASSERT_EQ(cell.confidence_by_height.size(), 1u);
  EXPECT_EQ(cell.confidence_by_height.at(16).steps, 2u);
  EXPECT_DOUBLE_EQ(cell.confidence_by_height.at(16).sum, 0.75);
  EXPECT_TRUE(std::isnan(
      abt::sar::summarise(FlightMode::offboard, "L1", std::vector<RunRecord>{none})
          .silent_over_victim));
}

TEST(Evaluation, PaperFigures) {
  // Tabs. metrics_rgb and duration_rgb.
  const auto hybrid_l2 = abt::sar::paper_row(FlightMode::hybrid, "L2");
  ASSERT_TRUE(hybrid_l2.has_value());
  EXPECT_EQ(hybrid_l2->runs, 7u);
  EXPECT_DOUBLE_EQ(hybrid_l2->true_positive, 0.714);
  EXPECT_DOUBLE_EQ(hybrid_l2->false_positive, 0.286);
  EXPECT_DOUBLE_EQ(*hybrid_l2->mean_time, 289.26);
  const auto offboard_l1 = abt::sar::paper_row(FlightMode::offboard, "L1");
  ASSERT_TRUE(offboard_l1.has_value());
  EXPECT_DOUBLE_EQ(*offboard_l1->sd_time, 128.70);
  const auto mission_l2 = abt::sar::paper_row(FlightMode::mission, "L2");
  ASSERT_TRUE(mission_l2.has_value());
  EXPECT_DOUBLE_EQ(*mission_l2->mean_time, 169.67);
  EXPECT_FALSE(mission_l2->sd_time.has_value());
  EXPECT_FALSE(abt::sar::paper_row(FlightMode::hybrid, "random").has_value());
}

abt::sar::MissionSettings quick() {
  abt::sar::MissionSettings s;
  s.planner.boot_episodes = 1000;
  s.planner.step_episodes = 200;
  s.planner.particles = 200;
  s.keep_trace = false;
  return s;
}

TEST(Evaluation, ResultsDoNotDependOnThreads) {
  const abt::sar::SimScenario scenario = abt::sar::default_sim_scenario();
  abt::sar::EvaluationPlan plan;
  plan.modes = {FlightMode::mission, FlightMode::hybrid};
  plan.sites = {"L1", "random"};
  plan.runs = 2;
  plan.seed = 4;
  plan.threads = 1;
  std::size_t calls = 0;
  const abt::sar::Evaluation one =
      abt::sar::evaluate(scenario, quick(), plan, [&](std::size_t done, std::size_t total) {
        ++calls;
        EXPECT_EQ(total, 8u);
        EXPECT_LE(done, total);
      });
  EXPECT_EQ(calls, 8u);
  plan.threads = 2;
  const abt::sar::Evaluation two = abt::sar::evaluate(scenario, quick(), plan);
  ASSERT_EQ(one.runs.size(), 8u);
  ASSERT_EQ(two.runs.size(), 8u);
  ASSERT_EQ(one.cells.size(), 4u);
  for (std::size_t i = 0; i < one.runs.size(); ++i) {
    EXPECT_EQ(one.runs[i].flight_time, two.runs[i].flight_time);
    EXPECT_EQ(one.runs[i].reports.size(), two.runs[i].reports.size());
    EXPECT_EQ(one.runs[i].victim, two.runs[i].victim);
  }
  // Mode-major order; the modes meet the same victim at the random site.
  EXPECT_EQ(one.cells[0].mode, FlightMode::mission);
  EXPECT_EQ(one.cells[1].site, "random");
  EXPECT_EQ(one.cells[2].mode, FlightMode::hybrid);
  EXPECT_EQ(one.runs[2].victim, one.runs[6].victim);
  EXPECT_NE(one.runs[2].victim, one.runs[3].victim);
  for (const RunRecord& r : one.runs) {
    ASSERT_TRUE(r.victim.has_value());
    EXPECT_TRUE(abt::sar::angle_sum_contains(scenario.area, *r.victim));
  }
}

TEST(Evaluation, BadPlansAreNamed) {
  const abt::sar::SimScenario scenario = abt::sar::default_sim_scenario();
  abt::sar::EvaluationPlan plan;
  plan.runs = 0;
  EXPECT_NE(error_of([&] { (void)abt::sar::evaluate(scenario, quick(), plan); }).find("runs"),
            std::string::npos);
  plan.runs = 1;
  plan.sites = {"L7"};
  const std::string message = error_of([&] { (void)abt::sar::evaluate(scenario, quick(), plan); });
  EXPECT_NE(message.find("L7"), std::string::npos);
  EXPECT_NE(message.find("L1"), std::string::npos);  // the known names
}

}  // namespace
