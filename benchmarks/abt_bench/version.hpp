#pragma once
/// The version and build of the benchmark, for its output and JSON records.

#include <string_view>

namespace abt::bench {

/// The abt project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
[[nodiscard]] std::string_view abt_version();

/// CMAKE_BUILD_TYPE at configure time ("Release", ...; "unspecified" when empty).
[[nodiscard]] std::string_view build_type();

/// The compiler and its version, e.g. "GCC 12.2.0".
[[nodiscard]] std::string_view compiler();

}  // namespace abt::bench
