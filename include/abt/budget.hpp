#pragma once
/// How much planning one call of `Solver::improve` may do.
///
/// A budget combines any of: a number of episodes, a wall-clock duration
/// (`std::chrono::steady_clock`), a deadline on that clock, a CPU-time
/// duration (`std::clock`, the process's CPU time, which is what TAPIR and
/// DESPOT count), and a stop token. Planning stops at the first limit reached.
/// Episode budgets are the only reproducible ones: tests and comparisons of
/// quality use them.

#include <chrono>
#include <cstddef>
#include <optional>
#include <stop_token>
#include <utility>

namespace abt {

struct Budget {
  std::size_t max_episodes = 0;            ///< 0: no episode limit
  std::chrono::nanoseconds wall_time{0};   ///< 0: no wall-clock limit
  std::chrono::nanoseconds cpu_time{0};    ///< 0: no CPU-time limit
  /// Planning ends once steady_clock reaches this point; none: no deadline.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  std::stop_token stop;                    ///< stop requested: planning ends

  static Budget episodes(std::size_t n) {
    Budget b;
    b.max_episodes = n;
    return b;
  }
  static Budget wall(std::chrono::nanoseconds d) {
    Budget b;
    b.wall_time = d;
    return b;
  }
  static Budget cpu(std::chrono::nanoseconds d) {
    Budget b;
    b.cpu_time = d;
    return b;
  }
  /// Planning until `t`, for a host with deadlines of its own (the end of a
  /// control cycle): no arithmetic on what is left, and a deadline already
  /// past is a budget spent at once (improve() runs no episode and returns
  /// `budget_spent`), where a wall budget of zero would mean no limit.
  static Budget until(std::chrono::steady_clock::time_point t) {
    Budget b;
    b.deadline = t;
    return b;
  }
  Budget& with_stop(std::stop_token token) {
    stop = std::move(token);
    return *this;
  }

  /// True when the budget sets at least one limit (a budget with none would
  /// plan forever unless its stop token fires).
  [[nodiscard]] bool bounded() const {
    return max_episodes > 0 || wall_time.count() > 0 || cpu_time.count() > 0 ||
           deadline.has_value() || stop.stop_possible();
  }
};

}  // namespace abt
