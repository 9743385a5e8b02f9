#include "abt/sar/sim/evaluation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>

#include "abt/errors.hpp"
#include "abt/random.hpp"

namespace abt::sar {

std::optional<PaperRow> paper_row(FlightMode mode, const std::string& site) {
  // Tab. metrics_rgb (runs, TP, FP, FN in %) and Tab. duration_rgb (time to
  // locate: mean, SD, SE in s; mission mode has one figure, for both sites).
  struct Entry {
    FlightMode mode;
    const char* site;
    PaperRow row;
  };
  static const Entry kTable[] = {
      {FlightMode::mission, "L1", {5, 1.000, 0.200, 0.000, 169.67, std::nullopt, std::nullopt}},
      {FlightMode::offboard, "L1", {7, 0.571, 0.000, 0.429, 146.24, 128.70, 64.35}},
      {FlightMode::hybrid, "L1", {5, 0.800, 0.000, 0.200, 392.39, 130.20, 65.10}},
      {FlightMode::mission, "L2", {5, 0.600, 0.000, 0.400, 169.67, std::nullopt, std::nullopt}},
      {FlightMode::offboard, "L2", {5, 0.800, 0.000, 0.200, 148.30, 25.58, 12.79}},
      {FlightMode::hybrid, "L2", {7, 0.714, 0.286, 0.286, 289.26, 76.84, 34.36}},
  };
  for (const Entry& e : kTable) {
    if (e.mode == mode && site == e.site) return e.row;
  }
  return std::nullopt;
}

std::uint64_t run_seed(std::uint64_t seed, std::size_t site, std::size_t run) {
  return derive_seed(derive_seed(seed, site), run);
}

EvaluationCell summarise(FlightMode mode, const std::string& site,
                         std::span<const RunRecord> runs) {
  EvaluationCell cell;
  cell.mode = mode;
  cell.site = site;
  cell.runs = runs.size();
  std::vector<double> times;
  double flight = 0.0;
  double inspections = 0.0;
  std::size_t over = 0;
  std::size_t silent = 0;
  for (const RunRecord& r : runs) {
    over += r.steps_over_victim;
    silent += r.silent_over_victim;
    for (const auto& [height, confidence] : r.confidence_over_victim) {
      cell.confidence_by_height[static_cast<int>(std::lround(height))].add(confidence);
    }
    cell.true_positive += r.true_positive ? 1.0 : 0.0;
    cell.false_positive += r.false_positive ? 1.0 : 0.0;
    cell.false_negative += r.false_negative ? 1.0 : 0.0;
    if (r.time_to_locate) times.push_back(*r.time_to_locate);
    flight += r.flight_time;
    inspections += static_cast<double>(r.inspections.size());
    cell.max_planning_ms = std::max(cell.max_planning_ms, r.max_planning_ms);
    cell.crashes += r.crashed ? 1 : 0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  cell.silent_over_victim =
      over == 0 ? nan : static_cast<double>(silent) / static_cast<double>(over);
  const double n = static_cast<double>(runs.size());
  if (runs.empty()) {
    cell.true_positive = cell.false_positive = cell.false_negative = nan;
    cell.mean_flight_time = cell.mean_inspections = nan;
  } else {
    cell.true_positive /= n;
    cell.false_positive /= n;
    cell.false_negative /= n;
    cell.mean_flight_time = flight / n;
    cell.mean_inspections = inspections / n;
  }
  cell.located = times.size();
  cell.mean_time = cell.sd_time = cell.se_time = nan;
  if (!times.empty()) {
    const double k = static_cast<double>(times.size());
    double sum = 0.0;
    for (double t : times) sum += t;
    cell.mean_time = sum / k;
    if (times.size() > 1) {
      double squares = 0.0;
      for (double t : times) squares += (t - cell.mean_time) * (t - cell.mean_time);
      cell.sd_time = std::sqrt(squares / (k - 1.0));
      cell.se_time = cell.sd_time / std::sqrt(k);
    }
  }
  return cell;
}

Eigen::Vector2d random_victim(const SimScenario& scenario, std::uint64_t seed) {
  // The model's own uniform draw over the survey polygon (its area prior,
  // with the victim always there), kept clear of the obstacles.
  SearchProblem problem = make_problem(scenario);
  problem.prior = VictimPrior{};
  const VictimSearchModel model(std::move(problem));
  Rng rng(derive_seed(seed, 99));
  constexpr int kTries = 1000;
  for (int i = 0; i < kTries; ++i) {
    const SearchState s = model.sample_initial_state(rng);
    if (!scenario.occupancy.collides({s.victim_x, s.victim_y, 0.1}, 0.3)) {
      return {s.victim_x, s.victim_y};
    }
  }
  detail::raise<InvalidArgument>("random_victim: no victim position clear of the obstacles in " +
                                 std::to_string(kTries) + " draws over the survey area");
}

Evaluation evaluate(const SimScenario& scenario, const MissionSettings& settings,
                    const EvaluationPlan& plan, const ProgressCallback& progress) {
  settings.validate();
  if (plan.runs == 0) detail::raise<InvalidArgument>("evaluate: runs must be at least 1");
  if (plan.modes.empty() || plan.sites.empty()) {
    detail::raise<InvalidArgument>("evaluate: no mode or no site to evaluate");
  }
  for (const std::string& site : plan.sites) {
    if (site != kRandomSite) (void)scenario.world.site(site);
  }
  struct Job {
    FlightMode mode;
    std::size_t site;
    std::size_t run;
  };
  std::vector<Job> jobs;
  for (FlightMode mode : plan.modes) {
    for (std::size_t s = 0; s < plan.sites.size(); ++s) {
      for (std::size_t r = 0; r < plan.runs; ++r) jobs.push_back({mode, s, r});
    }
  }
  Evaluation out;
  out.runs.resize(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      const Job& job = jobs[i];
      try {
        const std::string& site = plan.sites[job.site];
        const std::uint64_t seed = run_seed(plan.seed, job.site, job.run);
        const std::optional<Eigen::Vector2d> victim =
            site == kRandomSite
                ? std::optional<Eigen::Vector2d>(random_victim(scenario, seed))
                : std::optional<Eigen::Vector2d>(scenario.world.site(site).position);
        MissionSettings s = settings;
        s.mode = job.mode;
        out.runs[i] = run_mission(scenario, s, victim, site, seed);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next.store(jobs.size());
        return;
      }
      const std::size_t finished = done.fetch_add(1) + 1;
      if (progress) {
        const std::lock_guard lock(progress_mutex);
        progress(finished, jobs.size());
      }
    }
  };
  std::size_t threads = plan.threads;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, jobs.size());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  std::size_t first = 0;
  for (FlightMode mode : plan.modes) {
    for (const std::string& site : plan.sites) {
      out.cells.push_back(
          summarise(mode, site, std::span<const RunRecord>(out.runs).subspan(first, plan.runs)));
      first += plan.runs;
    }
  }
  return out;
}

}  // namespace abt::sar
