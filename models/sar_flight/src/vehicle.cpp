#include "abt/sar/flight/vehicle.hpp"

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace abt::sar {

double SteadyClock::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void SteadyClock::sleep_until(double time, std::stop_token stop) {
  using WallClock = std::chrono::steady_clock;
  const auto until = WallClock::time_point(
      std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(time)));
  std::mutex mutex;
  std::condition_variable_any woken;
  std::unique_lock lock(mutex);
  (void)woken.wait_until(lock, stop, until, [] { return false; });
}

}  // namespace abt::sar
