#include "abt_bench/version.hpp"

// Set by benchmarks/CMakeLists.txt from the project's version and build type.
#ifndef ABT_BENCH_VERSION
#error "ABT_BENCH_VERSION must be defined by the build"
#endif
#ifndef ABT_BENCH_BUILD_TYPE
#define ABT_BENCH_BUILD_TYPE ""
#endif

namespace abt::bench {

std::string_view abt_version() { return ABT_BENCH_VERSION; }

std::string_view build_type() {
  constexpr std::string_view type = ABT_BENCH_BUILD_TYPE;
  return type.empty() ? std::string_view("unspecified") : type;
}

std::string_view compiler() {
#if defined(__clang__)
  return "Clang " __clang_version__;
#elif defined(__GNUC__)
  return "GCC " __VERSION__;
#elif defined(_MSC_VER)
  return "MSVC";
#else
  return "unknown";
#endif
}

}  // namespace abt::bench
