#pragma once
/// Monte Carlo evaluation of the flight modes, as the paper's Tabs.
/// metrics_rgb and duration_rgb: per mode and victim site, the share of runs
/// with a true positive, a false positive and a false negative, the time to
/// locate the victim (mean, SD, SE over the runs that located it) and the
/// number of inspections. Runs are independent, seeded from (seed, site, run
/// index), and spread over threads; the result does not depend on the number
/// of threads.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "abt/sar/sim/mission.hpp"

namespace abt::sar {

/// One row of the tables: one mode at one site.
/// Sums of a set of measured confidences.
struct ConfidenceBin {
  std::size_t steps = 0;
  double sum = 0.0;
  double squares = 0.0;
  void add(double confidence) {
    ++steps;
    sum += confidence;
    squares += confidence * confidence;
  }
  void merge(const ConfidenceBin& other) {
    steps += other.steps;
    sum += other.sum;
    squares += other.squares;
  }
};

struct EvaluationCell {
  FlightMode mode = FlightMode::mission;
  std::string site;
  std::size_t runs = 0;
  double true_positive = 0.0;  ///< share of runs, in [0, 1]
  double false_positive = 0.0;
  double false_negative = 0.0;
  std::size_t located = 0;  ///< runs with a time to locate
  double mean_time = 0.0;   ///< s, over the located runs (NaN if none)
  double sd_time = 0.0;     ///< sample SD (NaN with fewer than 2)
  double se_time = 0.0;
  double mean_flight_time = 0.0;  ///< s, over all runs
  double mean_inspections = 0.0;
  double max_planning_ms = 0.0;  ///< the longest planning step of all runs
  std::size_t crashes = 0;
  /// Of the planner steps over the victim (RunRecord::steps_over_victim),
  /// the share that reported no detection; NaN without one.
  double silent_over_victim = 0.0;
  /// The measured confidence of the planner steps over the victim that
  /// reported a detection (RunRecord::confidence_over_victim), by the
  /// reported height rounded to the metre.
  std::map<int, ConfidenceBin> confidence_by_height;
};

/// The paper's figures for a row (Tabs. metrics_rgb and duration_rgb), when
/// it has one; times are nullopt where the paper gives none.
struct PaperRow {
  std::size_t runs = 0;
  double true_positive = 0.0;  ///< share, in [0, 1]
  double false_positive = 0.0;
  double false_negative = 0.0;
  std::optional<double> mean_time;
  std::optional<double> sd_time;
  std::optional<double> se_time;
};
[[nodiscard]] std::optional<PaperRow> paper_row(FlightMode mode, const std::string& site);

/// The summary of a set of runs of one mode at one site.
[[nodiscard]] EvaluationCell summarise(FlightMode mode, const std::string& site,
                                       std::span<const RunRecord> runs);

/// The site name that places the victim at random in the survey area, per run.
inline constexpr std::string_view kRandomSite = "random";

struct EvaluationPlan {
  std::vector<FlightMode> modes = {FlightMode::mission, FlightMode::offboard, FlightMode::hybrid};
  std::vector<std::string> sites = {"L1", "L2"};  ///< scenario site names, or "random"
  std::size_t runs = 100;
  std::uint64_t seed = 1;
  std::size_t threads = 0;  ///< 0: all cores
};

/// Called after every finished run with (done, total); from worker threads,
/// one call at a time.
using ProgressCallback = std::function<void(std::size_t, std::size_t)>;

struct Evaluation {
  std::vector<EvaluationCell> cells;  ///< mode-major, in the plan's order
  std::vector<RunRecord> runs;        ///< all runs, in the same order, run index within
};

/// Runs every (mode, site, run). `settings.mode` is replaced by each mode.
/// A "random" site draws a victim uniformly inside the survey polygon per run.
[[nodiscard]] Evaluation evaluate(const SimScenario& scenario, const MissionSettings& settings,
                                  const EvaluationPlan& plan,
                                  const ProgressCallback& progress = {});

/// A victim position drawn uniformly inside the survey polygon, clear of
/// obstacles, from `seed` (the "random" site).
[[nodiscard]] Eigen::Vector2d random_victim(const SimScenario& scenario, std::uint64_t seed);

/// The seed of run `run` at the plan's site `site`. Every mode gets the same
/// seed for the same site and run, so the modes meet the same wind, GNSS
/// error and (at a random site) victim: their differences are paired.
[[nodiscard]] std::uint64_t run_seed(std::uint64_t seed, std::size_t site, std::size_t run);

}  // namespace abt::sar
