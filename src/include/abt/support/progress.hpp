#pragma once
/// A progress bar on stderr, redrawn after each run, for long benchmarks and
/// evaluations (abt-bench, sar-mission evaluate).
///
/// The caller draws it only when stderr is a terminal (stderr_is_terminal), so
/// that redirected output and logs stay clean, and it is redrawn when the
/// caller says a run finished: no thread of its own runs beside the solver
/// while it plans (a drawing thread would add to the CPU time counted).

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace abt::support {

/// "[#########.....................]  3/10 runs  12.3 s elapsed  about 28.7 s left"
[[nodiscard]] std::string progress_line(std::size_t done, std::size_t total,
                                        double elapsed_seconds, std::size_t width = 30);

/// True when stderr is a terminal (isatty).
[[nodiscard]] bool stderr_is_terminal();

class ProgressBar {
 public:
  /// Draws nothing unless `enabled`.
  ProgressBar(std::ostream& out, std::size_t total, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Redraws the bar with `done` runs finished.
  void update(std::size_t done);
  /// Erases the bar (also done by the destructor).
  void finish();

 private:
  std::ostream& out_;
  std::size_t total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace abt::support
