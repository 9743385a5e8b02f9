#include "abt/support/format.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "abt/errors.hpp"

namespace {

using namespace abt::support;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SupportFormat, FixedDigits) {
  EXPECT_EQ(format_fixed(3.14159, 2), "3.14");
  EXPECT_EQ(format_fixed(-2.74, 1), "-2.7");
  EXPECT_EQ(format_fixed(-0.001, 2), "0.00");
  EXPECT_EQ(format_fixed(kNaN, 2), "n/a");
  EXPECT_EQ(format_fixed(kInf, 2), "inf");
  EXPECT_EQ(format_fixed(-kInf, 2), "-inf");
  // Correctly rounded (0.125 is exact in binary, 2.675 is a little below).
  EXPECT_EQ(format_fixed(0.125, 2), "0.12");
  EXPECT_EQ(format_fixed(2.675, 2), "2.67");
  EXPECT_EQ(format_fixed(-0.0, 1), "0.0");
  EXPECT_EQ(format_fixed(-0.04, 1), "0.0");
  EXPECT_EQ(format_fixed(-0.05, 1), "-0.1");
  EXPECT_EQ(format_fixed(1234.5678, 0), "1235");
  EXPECT_EQ(format_fixed(1e300, 1).size(), 303u);
}

TEST(SupportFormat, FiniteOrTheMissingMark) {
  EXPECT_EQ(format_finite(3.14159, 2), "3.14");
  EXPECT_EQ(format_finite(kNaN, 2), "-");
  EXPECT_EQ(format_finite(kInf, 2), "-");
  EXPECT_EQ(format_finite(-kInf, 3, ""), "");
  EXPECT_EQ(format_finite(-0.001, 2, "n/a"), "0.00");
}

TEST(SupportFormat, NumbersAsTyped) {
  EXPECT_EQ(format_number(10.0), "10");
  EXPECT_EQ(format_number(0.5), "0.5");
  EXPECT_EQ(format_number(2.25), "2.25");
  EXPECT_EQ(format_number(1e-06), "1e-06");
  EXPECT_EQ(format_number(1234567.0), "1.23457e+06");
  EXPECT_EQ(format_number(kNaN), "n/a");
  EXPECT_EQ(format_number(-kInf), "-inf");
}

TEST(SupportFormat, CountsHaveThousandsSeparators) {
  EXPECT_EQ(format_count(0), "0");
  EXPECT_EQ(format_count(999), "999");
  EXPECT_EQ(format_count(1000), "1,000");
  EXPECT_EQ(format_count(1234567), "1,234,567");
  EXPECT_EQ(format_count(18446744073709551615ULL), "18,446,744,073,709,551,615");
}

TEST(SupportFormat, RatesKeepThreeSignificantDigits) {
  EXPECT_EQ(format_rate(1234567.4), "1,234,567");
  EXPECT_EQ(format_rate(999.6), "1,000");
  EXPECT_EQ(format_rate(123.4), "123");
  EXPECT_EQ(format_rate(12.345), "12.3");
  EXPECT_EQ(format_rate(0.5), "0.50");
  EXPECT_EQ(format_rate(kNaN), "n/a");
}

TEST(SupportFormat, BytesInBinaryUnits) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1536), "1.50 KiB");
  EXPECT_EQ(format_bytes(300ULL << 20), "300 MiB");
  EXPECT_EQ(format_bytes(12ULL << 30), "12.0 GiB");
}

TEST(SupportFormat, MeanWithStandardError) {
  EXPECT_EQ(format_mean_se(-6.104, 0.521, 2), "-6.10 ± 0.52");
  EXPECT_EQ(format_mean_se(1.0, kNaN, 2), "1.00 ± n/a");
}

TEST(SupportFormat, DisplayWidthCountsCodePoints) {
  EXPECT_EQ(display_width("abc"), 3u);
  EXPECT_EQ(display_width("±"), 1u);
  EXPECT_EQ(display_width("1 ± 2"), 5u);
}

TEST(SupportTable, AlignsColumnsUnderARule) {
  Table t({{"name"}, {"value", Align::right}});
  t.add_row({"tag", "1.5"});
  t.add_row({"rocksample", "-10 ± 2"});
  EXPECT_EQ(t.render(),
            "name          value\n"
            "----------  -------\n"
            "tag             1.5\n"
            "rocksample  -10 ± 2\n");
  EXPECT_EQ(t.rows(), 2u);
}

TEST(SupportTable, WithoutHeadersHasNoRuleAndNoTrailingSpaces) {
  Table t({{""}, {""}});
  t.add_row({"runs", "3"});
  t.add_row({"discounted return", "1 ± 2"});
  EXPECT_EQ(t.render(),
            "runs               3\n"
            "discounted return  1 ± 2\n");
}

TEST(SupportTable, RejectsARowOfTheWrongWidth) {
  Table t({{"a"}, {"b"}});
  EXPECT_THROW(t.add_row({"only one"}), abt::InvalidArgument);
  EXPECT_THROW(Table({}), abt::InvalidArgument);
}

}  // namespace
