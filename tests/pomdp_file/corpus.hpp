#pragma once
/// Where the test corpus is: tests/data/pomdp, whose path CMake passes as
/// ABT_POMDP_DATA_DIR.

#include <string>
#include <string_view>

namespace abt::pomdp_file::test {

/// The path of a corpus file given relative to tests/data/pomdp.
inline std::string data_path(std::string_view relative) {
  return std::string(ABT_POMDP_DATA_DIR) + "/" + std::string(relative);
}

}  // namespace abt::pomdp_file::test
