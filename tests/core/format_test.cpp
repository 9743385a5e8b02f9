// The core's number formatter (abt/detail/format.hpp): the numbers in the
// library's messages read back as the values the caller passed.

#include "abt/detail/format.hpp"

#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace {

using abt::detail::format_number;
using abt::detail::format_point;

TEST(FormatNumber, WritesTheShortestTextOfTheValue) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(-1.0), "-1");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(1e-9), "1e-09");
  EXPECT_EQ(format_number(std::nan("")), "nan");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(FormatNumber, ReadsBackAsTheSameDouble) {
  for (const double value : {1.0 / 3.0, 0.95, -123456.789, 6.02214076e23, 5e-324,
                             std::numeric_limits<double>::max()}) {
    const std::string text = format_number(value);
    double back = 0.0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(result.ptr, text.data() + text.size()) << text;
    EXPECT_EQ(back, value) << text;
  }
}

TEST(FormatPoint, ListsTheCoordinates) {
  EXPECT_EQ(format_point(std::array{1.5, -2.0}), "(1.5, -2)");
  EXPECT_EQ(format_point(std::array{0.1f, 2.0f, 3.0f}), "(0.10000000149011612, 2, 3)");
}

}  // namespace
