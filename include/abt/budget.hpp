#pragma once
/// How much planning one call of `Solver::improve` may do.
///
/// A budget combines any of: a number of episodes, a wall-clock duration
/// (`std::chrono::steady_clock`), a CPU-time duration (`std::clock`, the
/// process's CPU time, which is what TAPIR and DESPOT count), and a stop token.
/// Planning stops at the first limit reached. Episode budgets are the only
/// reproducible ones: tests and comparisons of quality use them.

#include <chrono>
#include <cstddef>
#include <stop_token>

namespace abt {

struct Budget {
  std::size_t max_episodes = 0;            ///< 0: no episode limit
  std::chrono::nanoseconds wall_time{0};   ///< 0: no wall-clock limit
  std::chrono::nanoseconds cpu_time{0};    ///< 0: no CPU-time limit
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
  Budget& with_stop(std::stop_token token) {
    stop = std::move(token);
    return *this;
  }

  /// True when the budget sets at least one limit (a budget with none would
  /// plan forever unless its stop token fires).
  [[nodiscard]] bool bounded() const {
    return max_episodes > 0 || wall_time.count() > 0 || cpu_time.count() > 0 ||
           stop.stop_possible();
  }
};

}  // namespace abt
