#include "abt_bench/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace abt::bench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double mean(std::span<const double> values) { return summarize(values).mean; }

double standard_error(std::span<const double> values) {
  return summarize(values).standard_error;
}

SampleSummary summarize(std::span<const double> values) {
  SampleSummary s;
  s.count = values.size();
  if (values.empty()) {
    s.mean = s.stddev = s.standard_error = s.min = s.max = kNaN;
    return s;
  }
  double sum = 0.0;
  for (double v : values) sum += v;
  const auto n = static_cast<double>(values.size());
  s.mean = sum / n;
  const auto [lo, hi] = std::ranges::minmax_element(values);
  s.min = *lo;
  s.max = *hi;
  if (values.size() < 2) {
    s.stddev = s.standard_error = kNaN;
    return s;
  }
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(squares / (n - 1.0));
  s.standard_error = s.stddev / std::sqrt(n);
  return s;
}

}  // namespace abt::bench
