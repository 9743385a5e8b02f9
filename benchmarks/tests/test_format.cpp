#include "abt_bench/format.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "abt/errors.hpp"
#include "abt_bench/progress.hpp"

namespace {

using namespace abt::bench;

TEST(BenchFormat, FixedDigits) {
  EXPECT_EQ(format_fixed(3.14159, 2), "3.14");
  EXPECT_EQ(format_fixed(-2.74, 1), "-2.7");
  EXPECT_EQ(format_fixed(-0.001, 2), "0.00");
  EXPECT_EQ(format_fixed(std::numeric_limits<double>::quiet_NaN(), 2), "n/a");
  EXPECT_EQ(format_fixed(std::numeric_limits<double>::infinity(), 2), "inf");
}

TEST(BenchFormat, NumbersAsTyped) {
  EXPECT_EQ(format_number(10.0), "10");
  EXPECT_EQ(format_number(0.5), "0.5");
  EXPECT_EQ(format_number(2.25), "2.25");
}

TEST(BenchFormat, CountsHaveThousandsSeparators) {
  EXPECT_EQ(format_count(0), "0");
  EXPECT_EQ(format_count(999), "999");
  EXPECT_EQ(format_count(1000), "1,000");
  EXPECT_EQ(format_count(1234567), "1,234,567");
  EXPECT_EQ(format_count(18446744073709551615ULL), "18,446,744,073,709,551,615");
}

TEST(BenchFormat, RatesKeepThreeSignificantDigits) {
  EXPECT_EQ(format_rate(1234567.4), "1,234,567");
  EXPECT_EQ(format_rate(999.6), "1,000");
  EXPECT_EQ(format_rate(123.4), "123");
  EXPECT_EQ(format_rate(12.345), "12.3");
  EXPECT_EQ(format_rate(0.5), "0.50");
  EXPECT_EQ(format_rate(std::numeric_limits<double>::quiet_NaN()), "n/a");
}

TEST(BenchFormat, BytesInBinaryUnits) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1536), "1.50 KiB");
  EXPECT_EQ(format_bytes(300ULL << 20), "300 MiB");
  EXPECT_EQ(format_bytes(12ULL << 30), "12.0 GiB");
}

TEST(BenchFormat, MeanWithStandardError) {
  EXPECT_EQ(format_mean_se(-6.104, 0.521, 2), "-6.10 ± 0.52");
  EXPECT_EQ(format_mean_se(1.0, std::numeric_limits<double>::quiet_NaN(), 2), "1.00 ± n/a");
}

TEST(BenchFormat, DisplayWidthCountsCodePoints) {
  EXPECT_EQ(display_width("abc"), 3u);
  EXPECT_EQ(display_width("±"), 1u);
  EXPECT_EQ(display_width("1 ± 2"), 5u);
}

TEST(BenchTable, AlignsColumnsUnderARule) {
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

TEST(BenchTable, WithoutHeadersHasNoRuleAndNoTrailingSpaces) {
  Table t({{""}, {""}});
  t.add_row({"runs", "3"});
  t.add_row({"discounted return", "1 ± 2"});
  EXPECT_EQ(t.render(),
            "runs               3\n"
            "discounted return  1 ± 2\n");
}

TEST(BenchTable, RejectsARowOfTheWrongWidth) {
  Table t({{"a"}, {"b"}});
  EXPECT_THROW(t.add_row({"only one"}), abt::InvalidArgument);
  EXPECT_THROW(Table({}), abt::InvalidArgument);
}

TEST(BenchProgress, LineShowsRunsAndTimeLeft) {
  EXPECT_EQ(progress_line(0, 4, 0.0, 8), "[........]  0/4 runs  0.0 s elapsed");
  EXPECT_EQ(progress_line(1, 4, 2.0, 8), "[##......]  1/4 runs  2.0 s elapsed  about 6.0 s left");
  EXPECT_EQ(progress_line(4, 4, 8.0, 8), "[########]  4/4 runs  8.0 s elapsed");
}

}  // namespace
