#pragma once
/// Summary statistics of a sample of run results.
///
/// The benchmark reports the mean of each figure over independent runs and,
/// for returns, the standard error of that mean (the sample standard deviation
/// with n - 1 in the denominator, divided by sqrt(n)). One run has no standard
/// error: it is NaN, printed as "n/a" and written to JSON as null.

#include <cstddef>
#include <span>

namespace abt::bench {

struct SampleSummary {
  std::size_t count = 0;
  double mean = 0.0;             ///< NaN for an empty sample
  double stddev = 0.0;           ///< sample standard deviation; NaN below two values
  double standard_error = 0.0;   ///< stddev / sqrt(count); NaN below two values
  double min = 0.0;              ///< NaN for an empty sample
  double max = 0.0;              ///< NaN for an empty sample
};

/// The arithmetic mean (NaN for an empty sample).
[[nodiscard]] double mean(std::span<const double> values);

/// The standard error of the mean (NaN for fewer than two values).
[[nodiscard]] double standard_error(std::span<const double> values);

/// Count, mean, standard deviation, standard error, min and max, in two passes
/// (the second around the mean, which stays accurate for large offsets).
[[nodiscard]] SampleSummary summarize(std::span<const double> values);

}  // namespace abt::bench
