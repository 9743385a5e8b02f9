#pragma once
/// What the abt::sar test files share, written once so that a fix to one
/// helper reaches every test that leans on it:
/// - `error_of`: the message of the abt::InvalidArgument a call throws, for
///   the tests that check what an error says, not only that there is one;
/// - `ScratchDirectory`: a fixture base giving each test a fresh directory of
///   its own for the files it writes, never the source tree;
/// - `BoostPolygon` and `boost_polygon`: Boost.Geometry as the independent
///   point-in-polygon oracle the footprint tests compare against, and `kDeg`;
/// - `with_line`: a file's text with one line replaced, for the tests of a
///   reader's messages on the shipped scenario.

#include <gtest/gtest.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Core>
// Boost 1.74's geometry headers include one that Boost itself deprecated;
// this keeps its #pragma message out of the build log.
#ifndef BOOST_ALLOW_DEPRECATED_HEADERS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <boost/geometry/algorithms/append.hpp>
#include <boost/geometry/algorithms/correct.hpp>
#include <boost/geometry/algorithms/covered_by.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "abt/errors.hpp"
#include "abt/sar/camera.hpp"

namespace abt::sar::test {

/// The message of the abt::InvalidArgument that `call` throws, so a test can
/// check that an error names the field, value or file at fault. Anything else
/// (no exception, or one of another type) is a failure of the calling test,
/// and gives an empty message.
template <class F>
std::string error_of(F&& call) {
  try {
    call();
  } catch (const abt::InvalidArgument& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected abt::InvalidArgument, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected abt::InvalidArgument, nothing was thrown";
  return {};
}

/// A fixture base: each test writes its files into a fresh directory of its
/// own under the system's temporary directory, never into the source tree,
/// and the directory goes when the test ends, whatever the outcome. The name
/// carries the suite and test names (to tell leftovers apart) and a random
/// number (so parallel runs of the same test do not meet). Derive a named
/// fixture from it, so the test names stay those of the suite:
///
///     class OccupancyFiles : public abt::sar::test::ScratchDirectory {};
class ScratchDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device seed;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "abt_sar_" + std::string(info->test_suite_name()) + "_" +
                       std::string(info->name()) + "_" + std::to_string(seed());
    // Typed and parameterised tests have a '/' in their names.
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(dir_);
  }

  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  /// Writes `bytes` as the file `name` in the directory and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    const std::filesystem::path path = dir_ / name;
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    out.close();
    EXPECT_TRUE(out) << "could not write " << path;
    return path;
  }

  /// The bytes of the file at `path` (empty if it cannot be read).
  static std::string read(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  std::filesystem::path dir_;
};

/// Degrees to radians.
constexpr double kDeg = std::numbers::pi / 180.0;

/// Boost.Geometry as the tests that use these types write it (`bg::covered_by`).
namespace bg = boost::geometry;
using BoostPoint = bg::model::d2::point_xy<double>;
using BoostPolygon = bg::model::polygon<BoostPoint, /*ClockWise=*/false>;

/// The polygon through `corners` in Boost.Geometry's terms: closed, and
/// corrected to the counter-clockwise order BoostPolygon declares, whichever
/// way the corners run.
inline BoostPolygon boost_polygon(const std::vector<Eigen::Vector2d>& corners) {
  BoostPolygon polygon;
  for (const Eigen::Vector2d& c : corners) bg::append(polygon.outer(), BoostPoint(c.x(), c.y()));
  bg::append(polygon.outer(), BoostPoint(corners.front().x(), corners.front().y()));
  bg::correct(polygon);
  return polygon;
}

/// A camera footprint's four corners as a Boost.Geometry polygon.
inline BoostPolygon boost_polygon(const Footprint& f) {
  return boost_polygon(std::vector<Eigen::Vector2d>(f.corners.begin(), f.corners.end()));
}

/// `text` with its line `old_line` replaced by `new_line`; the line must be
/// there, once.
inline std::string with_line(std::string text, const std::string& old_line,
                             const std::string& new_line) {
  const std::size_t at = text.find(old_line);
  EXPECT_NE(at, std::string::npos) << old_line;
  EXPECT_EQ(text.find(old_line, at + 1), std::string::npos) << old_line << " is not unique";
  if (at == std::string::npos) return text;
  return text.replace(at, old_line.size(), new_line);
}

}  // namespace abt::sar::test
