#pragma once
/// The clocks of a budget: whether `Solver::improve` has used up the time a
/// `Budget` allows, checked before every episode.
///
/// Reading the clocks costs a system call for CPU time, so they are read
/// every `stride` checks, the stride adapting to keep reads about 20 to 100
/// microseconds apart: a limit is overshot by well under a millisecond, and
/// fast models do not pay for the clock.

#include <chrono>
#include <cstddef>
#include <ctime>
#include <optional>

#include "abt/budget.hpp"

namespace abt::detail {

class BudgetClock {
 public:
  /// Starts the clocks of `budget` now.
  explicit BudgetClock(const Budget& budget)
      : timed_(budget.wall_time.count() > 0 || budget.cpu_time.count() > 0 ||
               budget.deadline.has_value()),
        wall_limit_(std::chrono::duration<double>(budget.wall_time).count()),
        cpu_limit_(std::chrono::duration<double>(budget.cpu_time).count()),
        deadline_(budget.deadline),
        wall_start_(std::chrono::steady_clock::now()),
        cpu_start_(std::clock()) {}

  /// Whether a time limit of the budget has been reached (never, for a budget
  /// without one). The first call reads the clocks: a deadline already past
  /// has expired before any episode.
  bool expired() {
    if (!timed_ || until_check_-- != 0) return false;
    const auto wall_now = std::chrono::steady_clock::now();
    if (deadline_ && wall_now >= *deadline_) return true;
    const double wall = std::chrono::duration<double>(wall_now - wall_start_).count();
    if (wall_limit_ > 0.0 && wall >= wall_limit_) return true;
    double now = wall;
    if (cpu_limit_ > 0.0) {
      now = static_cast<double>(std::clock() - cpu_start_) / CLOCKS_PER_SEC;
      if (now >= cpu_limit_) return true;
    }
    const double gap = now - last_check_;
    if (gap < 20e-6 && stride_ < 1024) stride_ *= 2;
    if (gap > 100e-6 && stride_ > 1) stride_ /= 2;
    last_check_ = now;
    until_check_ = stride_ - 1;
    return false;
  }

 private:
  bool timed_;
  double wall_limit_;  ///< seconds; 0: none
  double cpu_limit_;   ///< seconds; 0: none
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::chrono::steady_clock::time_point wall_start_;
  std::clock_t cpu_start_;
  std::size_t stride_ = 1;
  std::size_t until_check_ = 0;
  double last_check_ = 0.0;
};

}  // namespace abt::detail
