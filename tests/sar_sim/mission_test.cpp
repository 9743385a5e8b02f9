// The mission simulator: the observation server, and whole missions in the
// three flight modes on the paper's field trial (Sandino et al. 2022), with
// the paper's mission-mode flight time as the calibration figure.
#include "abt/sar/sim/mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "abt/sar/flight/lawnmower.hpp"
#include "abt/sar/flight/preset.hpp"
#include "abt/sar/image.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::CameraPose;
using abt::sar::Detection;
using abt::sar::FlightMode;
using abt::sar::Frame;
using abt::sar::MissionSettings;
using abt::sar::ObservationServer;
using abt::sar::RunRecord;
using abt::sar::SimScenario;
using abt::sar::test::error_of;

const SimScenario& trial() {
  static const SimScenario scenario = abt::sar::default_sim_scenario();
  return scenario;
}

/// A small planner budget: missions in tests take a fraction of a second.
MissionSettings quick(FlightMode mode) {
  MissionSettings s;
  s.mode = mode;
  s.planner.boot_episodes = 2000;
  s.planner.step_episodes = 300;
  s.planner.particles = 300;
  return s;
}

Frame frame_with(std::vector<Eigen::Vector2d> pixels, double score = 0.8) {
  Frame f;
  for (const Eigen::Vector2d& p : pixels) {
    Detection d;
    d.pixel = p;
    d.score = score;
    f.detections.push_back(d);
  }
  return f;
}

TEST(ObservationServer, ShareOfPositiveFramesIsTheMeasuredConfidence) {
  const abt::sar::Camera camera = abt::sar::Camera::rgb();
  ObservationServer server(camera, 0.0, 0.10);
  const Eigen::Vector3d at{10.0, 20.0, 16.0};
  const Eigen::Vector2d centre{camera.width_px / 2.0, camera.height_px / 2.0};
  // 8 positive frames of 41: the paper's 19.51 % (Fig. rgb_confidence).
  for (int i = 0; i < 41; ++i) server.add(i < 8 ? frame_with({centre}) : Frame{}, at);
  const abt::sar::SearchObservation o = server.observe(at, true);
  EXPECT_EQ(server.frames(), 41u);
  EXPECT_EQ(server.positive_frames(), 8u);
  EXPECT_TRUE(o.detected);
  EXPECT_NEAR(o.confidence, 0.1951, 1e-4);
  // The image centre of a nadir camera is the point below the UAV.
  EXPECT_NEAR(o.victim_x, 10.0, 1e-9);
  EXPECT_NEAR(o.victim_y, 20.0, 1e-9);
  EXPECT_EQ(o.x, 10.0);
  EXPECT_EQ(o.z, 16.0);
  EXPECT_TRUE(o.obstacle_ahead);
  server.clear();
  EXPECT_EQ(server.frames(), 0u);
  EXPECT_FALSE(server.observe(at, false).detected);
}

TEST(ObservationServer, BelowZetaMinIsNoDetection) {
  const abt::sar::Camera camera = abt::sar::Camera::rgb();
  ObservationServer server(camera, 0.0, 0.10);
  const Eigen::Vector3d at{5.0, 5.0, 16.0};
  // 4 of 41 frames (9.8 %) is under zeta_min = 10 %: a stray detection.
  for (int i = 0; i < 41; ++i) server.add(i < 4 ? frame_with({{100.0, 100.0}}) : Frame{}, at);
  const abt::sar::SearchObservation o = server.observe(at, false);
  EXPECT_FALSE(o.detected);
  EXPECT_EQ(o.confidence, 0.0);
  EXPECT_EQ(server.detections().size(), 4u);  // still recorded
}

TEST(ObservationServer, InViewTheShareIsOfTheFramesThatLookedAtTheVictim) {
  // A step flown 8 m north at 16 m: the victim at (10, 27.5) comes into the
  // footprint (5.17 m along the track) late, and the last 4 frames hold it.
  // Of all 41 frames that is under zeta_min; of the frames that had it in
  // view, a detection.
  const abt::sar::Camera camera = abt::sar::Camera::rgb();
  const Eigen::Vector2d victim{10.0, 27.5};
  std::size_t looking = 0;
  const auto fly = [&](ObservationServer& server) {
    looking = 0;
    for (int i = 0; i < 41; ++i) {
      abt::sar::CameraPose pose;
      pose.position = {10.0, 20.0 + 8.0 * i / 40.0, 16.0};
      looking += abt::sar::project_footprint(camera, pose.position).contains(victim) ? 1 : 0;
      Frame f;
      if (i >= 37) f = frame_with({*abt::sar::project_to_image(camera, pose, victim)});
      server.add(f, pose.position);
    }
  };
  const Eigen::Vector3d end{10.0, 28.0, 16.0};
  ObservationServer all(camera, 0.0, 0.10);
  fly(all);
  EXPECT_FALSE(all.observe(end, false).detected);
  ObservationServer in_view(camera, 0.0, 0.10, true);
  fly(in_view);
  ASSERT_GT(looking, 4u);
  ASSERT_LT(looking, 41u);
  const abt::sar::SearchObservation o = in_view.observe(end, false);
  EXPECT_TRUE(o.detected);
  EXPECT_NEAR(o.victim_x, victim.x(), 1e-6);
  EXPECT_NEAR(o.victim_y, victim.y(), 1e-6);
  EXPECT_NEAR(o.confidence, 4.0 / static_cast<double>(looking), 1e-12);
}

TEST(ObservationServer, AnInViewShareIsOfAtLeastAQuarterOfTheStepsFrames) {
  // The same flight; a look-alike at (10, 30) enters the footprint's leading
  // edge in the last 3 frames, each of which reports it. Of the 3 frames that
  // saw it, that would be a share of 1; it is 3 of a quarter of the 41.
  const abt::sar::Camera camera = abt::sar::Camera::rgb();
  const Eigen::Vector2d spot{10.0, 30.0};
  ObservationServer server(camera, 0.0, 0.10, true);
  std::size_t looking = 0;
  for (int i = 0; i < 41; ++i) {
    abt::sar::CameraPose pose;
    pose.position = {10.0, 20.0 + 8.0 * i / 40.0, 16.0};
    Frame f;
    if (abt::sar::project_footprint(camera, pose.position).contains(spot)) {
      ++looking;
      f = frame_with({*abt::sar::project_to_image(camera, pose, spot)});
    }
    server.add(f, pose.position);
  }
  ASSERT_EQ(looking, 3u);
  const abt::sar::SearchObservation o = server.observe({10.0, 28.0, 16.0}, false);
  EXPECT_TRUE(o.detected);
  EXPECT_NEAR(o.confidence, 3.0 / (ObservationServer::kLeastInView * 41.0), 1e-12);
  EXPECT_LT(o.confidence, 0.6);
}

TEST(ObservationServer, TheBestDetectionOfAFrameGivesThePosition) {
  const abt::sar::Camera camera = abt::sar::Camera::rgb();
  ObservationServer server(camera, 0.0, 0.10);
  const Eigen::Vector3d at{5.0, 5.0, 10.0};
  const Eigen::Vector2d centre{camera.width_px / 2.0, camera.height_px / 2.0};
  Frame f = frame_with({{10.0, 10.0}, centre});
  f.detections[0].score = 0.55;
  f.detections[1].score = 0.9;
  server.add(f, at);
  const abt::sar::SearchObservation o = server.observe(at, false);
  EXPECT_EQ(server.detections().size(), 2u);
  EXPECT_NEAR(o.victim_x, 5.0, 1e-9);
  EXPECT_NEAR(o.victim_y, 5.0, 1e-9);
  EXPECT_EQ(o.confidence, 1.0);
}

TEST(Mission, FlightTimeIsThePapers) {
  // Tab. duration_rgb: mission mode took 169.67 s over the lawnmower at 16 m,
  // 2 m/s, 30 % overlap. The simulation must come within 5 %.
  const RunRecord run = abt::sar::run_mission(trial(), quick(FlightMode::mission),
                                              trial().world.site("L1").position, "L1", 7);
  EXPECT_EQ(run.end_reason, "survey complete");
  EXPECT_NEAR(run.flight_time, 169.67, 0.05 * 169.67);
  EXPECT_NEAR(run.distance, 333.0, 15.0);
  EXPECT_TRUE(run.steps.empty());
  EXPECT_GT(run.frames, 1500u);  // about 10 frames a second
  // Mission mode reads its detections when the survey ends.
  for (const abt::sar::VictimReport& r : run.reports) EXPECT_EQ(r.time, run.flight_time);
}

TEST(Mission, SameSeedSameMission) {
  for (FlightMode mode : {FlightMode::mission, FlightMode::offboard, FlightMode::hybrid}) {
    SCOPED_TRACE(std::string(abt::sar::to_string(mode)));
    const MissionSettings s = quick(mode);
    const Eigen::Vector2d victim = trial().world.site("L2").position;
    const RunRecord a = abt::sar::run_mission(trial(), s, victim, "L2", 11);
    const RunRecord b = abt::sar::run_mission(trial(), s, victim, "L2", 11);
    ASSERT_EQ(a.path.size(), b.path.size());
    for (std::size_t i = 0; i < a.path.size(); ++i)
      EXPECT_EQ(a.path[i].position, b.path[i].position);
    ASSERT_EQ(a.steps.size(), b.steps.size());
    for (std::size_t i = 0; i < a.steps.size(); ++i)
      EXPECT_EQ(a.steps[i].action, b.steps[i].action);
    EXPECT_EQ(a.reports.size(), b.reports.size());
    EXPECT_EQ(a.true_positive, b.true_positive);
    EXPECT_EQ(a.flight_time, b.flight_time);
  }
}

TEST(Mission, PlannerModesStayInsideTheAreaAndAltitudeLimits) {
  const SimScenario& s = trial();
  for (FlightMode mode : {FlightMode::offboard, FlightMode::hybrid}) {
    for (std::uint64_t seed : {1u, 2u}) {
      const RunRecord run =
          abt::sar::run_mission(s, quick(mode), s.world.site("L1").position, "L1", seed);
      EXPECT_FALSE(run.crashed);
      EXPECT_LE(run.flight_time, s.settings.max_time + 400.0);
      for (const abt::sar::PathSample& p : run.path) {
        if (!p.planning) continue;
        // The geofence refuses setpoints outside; wind and GNSS error move
        // the true position by a metre or two.
        Eigen::Vector2d low = s.area.front();
        Eigen::Vector2d high = low;
        for (const Eigen::Vector2d& c : s.area) {
          low = low.cwiseMin(c);
          high = high.cwiseMax(c);
        }
        EXPECT_GE(p.position.x(), low.x() - 3.0);
        EXPECT_LE(p.position.x(), high.x() + 3.0);
        EXPECT_GE(p.position.y(), low.y() - 3.0);
        EXPECT_LE(p.position.y(), high.y() + 3.0);
        EXPECT_GE(p.position.z(), s.settings.z_min - 1.5);
        EXPECT_LE(p.position.z(), s.settings.z_max + 1.5);
      }
      for (const abt::sar::StepRecord& st : run.steps) EXPECT_GT(st.frames, 30u);
    }
  }
}

TEST(Mission, OffboardEndsOnTheMeasuredConfidence) {
  // Over several seeds, every offboard run that reports a victim did so on a
  // step whose measured confidence reached zeta, and then stopped.
  int reported = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RunRecord run = abt::sar::run_mission(trial(), quick(FlightMode::offboard),
                                                trial().world.site("L2").position, "L2", seed);
    if (run.reports.empty()) {
      EXPECT_NE(run.end_reason, "confirmed");
      continue;
    }
    ++reported;
    ASSERT_EQ(run.reports.size(), 1u);
    EXPECT_EQ(run.end_reason, "confirmed");
    EXPECT_GE(run.steps.back().observation.confidence, trial().settings.threshold);
    EXPECT_EQ(run.reports.front().time, run.flight_time);
  }
  EXPECT_GT(reported, 0);
}

TEST(Mission, OffboardHandsEachDetectionToAnInspectionUnderTheRevisedPreset) {
  // Under the revised preset (SearchSettings::offboard_inspections) the step
  // that first detects the victim ends the search's planner and starts an
  // inspection at the detection, as hybrid mode does; a confirmed
  // inspection ends the run.
  SimScenario revised = trial();
  revised.settings = abt::sar::preset_settings(revised, abt::sar::DetectorProfile::builtin("rgb"),
                                               abt::sar::PlannerPreset::revised);
  ASSERT_TRUE(revised.settings.offboard_inspections);
  int inspected = 0;
  int confirmed = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RunRecord run = abt::sar::run_mission(revised, quick(FlightMode::offboard),
                                                revised.world.site("L2").position, "L2", seed);
    std::size_t handed = 0;
    for (const auto& step : run.steps) {
      if (step.update != "inspection") continue;
      EXPECT_TRUE(step.observation.detected) << "seed " << seed << " step " << step.step;
      ASSERT_LT(handed, run.inspections.size()) << "seed " << seed;
      const abt::sar::InspectionRecord& i = run.inspections[handed++];
      EXPECT_EQ(i.at, Eigen::Vector2d(step.observation.victim_x, step.observation.victim_y));
      EXPECT_GE(i.start, step.time);
    }
    EXPECT_EQ(handed, run.inspections.size()) << "seed " << seed;
    inspected += run.inspections.empty() ? 0 : 1;
    if (run.end_reason == "confirmed") {
      ++confirmed;
      ASSERT_FALSE(run.inspections.empty());
      EXPECT_TRUE(run.inspections.back().confirmed);
    }
  }
  EXPECT_GT(inspected, 0);
  EXPECT_GT(confirmed, 0);
}

TEST(Mission, ThePlannersTreeIsRepairedForTheGroundTheCameraSees) {
  // Each step's footprints reach the planner's model as GroundSeen changes:
  // over a few offboard missions some steps repair episodes, and a step's
  // repair time is part of its planning time.
  std::size_t repaired = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RunRecord run = abt::sar::run_mission(trial(), quick(FlightMode::offboard),
                                                trial().world.site("L1").position, "L1", seed);
    for (const auto& step : run.steps) {
      repaired += step.episodes_repaired;
      EXPECT_GE(step.repair_ms, 0.0);
      EXPECT_LE(step.repair_ms + step.update_ms, step.planning_ms + 1e-9) << "step " << step.step;
    }
  }
  EXPECT_GT(repaired, 0U);
}

TEST(Mission, HybridInspectsTheVictimItSees) {
  // At L1 in the open, the survey passes over the victim; the inspection that
  // follows starts near it, and most runs confirm it there.
  const Eigen::Vector2d victim = trial().world.site("L1").position;
  int confirmed_at_victim = 0;
  const int runs = 6;
  for (int seed = 1; seed <= runs; ++seed) {
    const RunRecord run = abt::sar::run_mission(trial(), quick(FlightMode::hybrid), victim, "L1",
                                                static_cast<std::uint64_t>(seed));
    EXPECT_FALSE(run.inspections.empty()) << "seed " << seed;
    for (const abt::sar::InspectionRecord& i : run.inspections) {
      EXPECT_GE(i.end, i.start);
      EXPECT_LE(i.steps, quick(FlightMode::hybrid).max_inspection_steps);
      if (i.confirmed && (i.at - victim).norm() < 6.0) ++confirmed_at_victim;
    }
    if (run.true_positive) {
      ASSERT_TRUE(run.time_to_locate.has_value());
      EXPECT_LT(*run.time_to_locate, run.flight_time + 1e-9);
    }
    EXPECT_EQ(run.end_reason, "survey complete");
  }
  EXPECT_GE(confirmed_at_victim, runs - 2);
}

/// Hybrid at L1 under `preset`: the horizontal distance from each
/// inspection's detection to the true UAV when the inspection's first
/// action starts, over four seeds.
std::vector<double> offsets_at_first_action(abt::sar::PlannerPreset preset) {
  SimScenario scenario = trial();
  scenario.settings = abt::sar::preset_settings(
      scenario, abt::sar::DetectorProfile::builtin("rgb"), preset);
  std::vector<double> offsets;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RunRecord run = abt::sar::run_mission(scenario, quick(FlightMode::hybrid),
                                                trial().world.site("L1").position, "L1", seed);
    for (const abt::sar::InspectionRecord& i : run.inspections) {
      const auto first = std::find_if(run.steps.begin(), run.steps.end(),
                                      [&](const auto& step) { return step.time >= i.start; });
      if (first == run.steps.end() || first->time > i.end) continue;
      const auto at = std::find_if(run.path.begin(), run.path.end(),
                                   [&](const auto& p) { return p.time >= first->time - 1e-9; });
      if (at != run.path.end()) offsets.push_back((at->position.head<2>() - i.at).norm());
    }
  }
  return offsets;
}

TEST(Mission, UnderTheRevisedPresetAnInspectionStartsAboveItsDetection) {
  // The first frame to see the victim sees it at the footprint's leading
  // edge, 2.6 m ahead at 16 m. The paper's inspection plans from where the
  // UAV stopped (3.3 to 3.6 m away here); the revised one flies over the
  // detection during the boot (SearchSettings::inspect_from_above).
  const std::vector<double> paper = offsets_at_first_action(abt::sar::PlannerPreset::paper);
  const std::vector<double> revised = offsets_at_first_action(abt::sar::PlannerPreset::revised);
  ASSERT_FALSE(paper.empty());
  ASSERT_FALSE(revised.empty());
  // The true UAV: the reported position carries the GNSS error (0.6 m sd).
  for (const double d : revised) EXPECT_LT(d, 1.5);
  for (const double d : paper) EXPECT_GT(d, 2.5);
}

TEST(Mission, NoVictimNoFalseNegative) {
  const RunRecord run =
      abt::sar::run_mission(trial(), quick(FlightMode::hybrid), std::nullopt, "none", 3);
  EXPECT_FALSE(run.true_positive);
  EXPECT_FALSE(run.false_negative);
  EXPECT_EQ(run.false_positive, !run.reports.empty());
}

TEST(Mission, FliesASurveyFromAPlan) {
  // A survey of two legs given as waypoints (as read from a .plan) is flown
  // instead of the generated lawnmower.
  MissionSettings s = quick(FlightMode::mission);
  s.survey_waypoints = {{2.0, 2.0, 16.0}, {2.0, 40.0, 16.0}, {8.0, 40.0, 16.0}};
  const RunRecord run = abt::sar::run_mission(trial(), s, std::nullopt, "none", 5);
  EXPECT_EQ(run.end_reason, "survey complete");
  EXPECT_NEAR(run.distance, 2.0 * std::sqrt(2.0) + 38.0 + 6.0, 3.0);
  EXPECT_NEAR(run.path.back().position.x(), 8.0, 1.5);
  EXPECT_NEAR(run.path.back().position.y(), 40.0, 1.5);
}

TEST(Mission, ACrashEndsTheMission) {
  // A 20 m mast on the first leg of the survey: the UAV hits it and the
  // mission ends there, reported as a crash.
  SimScenario s = trial();
  abt::sar::Box mast;
  mast.name = "mast";
  mast.min = {1.5, 20.0, 0.0};
  mast.max = {3.0, 21.5, 20.0};
  s.scene.boxes.push_back(mast);
  s.occupancy = abt::sar::OccupancyMap::from_scene(s.scene);
  const RunRecord run =
      abt::sar::run_mission(s, quick(FlightMode::mission), std::nullopt, "none", 1);
  EXPECT_TRUE(run.crashed);
  EXPECT_EQ(run.end_reason, "crashed");
  EXPECT_LT(run.flight_time, 20.0);
  EXPECT_NEAR(run.path.back().position.y(), 20.0, 1.5);
}

TEST(Mission, BadSettingsAreNamed) {
  MissionSettings s = quick(FlightMode::hybrid);
  s.cluster_radius = -1.0;
  EXPECT_NE(error_of([&] {
              (void)abt::sar::run_mission(trial(), s, std::nullopt, "x", 1);
            }).find("mission.cluster_radius"),
            std::string::npos);
  s = quick(FlightMode::hybrid);
  s.inspection_absent_probability = 1.0;
  EXPECT_NE(error_of([&] {
              (void)abt::sar::run_mission(trial(), s, std::nullopt, "x", 1);
            }).find("inspection_absent_probability"),
            std::string::npos);
  s = quick(FlightMode::hybrid);
  s.planner.step_episodes = 0;
  EXPECT_NE(error_of([&] {
              (void)abt::sar::run_mission(trial(), s, std::nullopt, "x", 1);
            }).find("step_episodes"),
            std::string::npos);
  s = quick(FlightMode::offboard);
  s.planner.default_margin = std::nan("");
  EXPECT_EQ(error_of([&] { (void)abt::sar::run_mission(trial(), s, std::nullopt, "x", 1); }),
            "mission.planner.default_margin: must be >= 0, got nan");
  EXPECT_NE(error_of([&] {
              (void)abt::sar::run_mission(trial(), quick(FlightMode::mission),
                                          Eigen::Vector2d{std::nan(""), 1.0}, "x", 1);
            }).find("not finite"),
            std::string::npos);
  EXPECT_NE(error_of([] { (void)abt::sar::parse_flight_mode("survey"); }).find("survey"),
            std::string::npos);
}

TEST(Mission, ModeNamesRoundTrip) {
  for (FlightMode m : {FlightMode::mission, FlightMode::offboard, FlightMode::hybrid}) {
    EXPECT_EQ(abt::sar::parse_flight_mode(abt::sar::to_string(m)), m);
  }
}

}  // namespace
