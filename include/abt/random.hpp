#pragma once
/// Randomness for models and the solver.
///
/// The library uses one engine type, `abt::Rng` (`std::mt19937_64`, whose output
/// sequence the standard fixes), and its own distributions: the standard's
/// distributions are implementation-defined, so a program using them gives
/// different results with another standard library. Everything here is bit-exact
/// on every platform, which is what makes "same seed, same result" hold.

#include <cmath>
#include <cstdint>
#include <random>

namespace abt {

/// The one random engine type. Every model call that needs randomness receives
/// a reference to one; there is no global generator anywhere in the library.
using Rng = std::mt19937_64;

/// A uniform double in [0, 1) built from the top 53 bits of one engine draw.
inline double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// A uniform double in [lo, hi).
inline double uniform_real(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

/// A uniform integer in [0, n), n > 0, without modulo bias (Lemire's
/// multiply-and-reject method).
inline std::uint64_t uniform_index(Rng& rng, std::uint64_t n) {
  __extension__ using Wide = unsigned __int128;  // GCC and Clang; -Wpedantic-clean
  Wide product = static_cast<Wide>(rng()) * n;
  auto low = static_cast<std::uint64_t>(product);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<Wide>(rng()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

/// True with probability p (p <= 0 never, p >= 1 always).
inline bool bernoulli(Rng& rng, double p) { return uniform01(rng) < p; }

/// A standard normal variate (Marsaglia's polar method; uses only the
/// bit-exact uniform01, so it is reproducible too).
inline double standard_normal(Rng& rng) {
  for (;;) {
    const double u = 2.0 * uniform01(rng) - 1.0;
    const double v = 2.0 * uniform01(rng) - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) {
      // sqrt and log are correctly rounded enough on IEEE platforms for our use.
      return u * std::sqrt(-2.0 * std::log(s) / s);
    }
  }
}

/// SplitMix64 finaliser: a strong 64-bit mixing function.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// The seed of stream `index` under a base seed. Episode k of a benchmark uses
/// `derive_seed(seed, k)`, so its result does not depend on which other
/// episodes ran before it or in which order.
constexpr std::uint64_t derive_seed(std::uint64_t base, std::uint64_t index) {
  return mix64(base ^ mix64(index + 0x632be59bd9b4e019ULL));
}

}  // namespace abt
