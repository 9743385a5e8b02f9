#include "abt/support/markdown.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace abt::support;

TEST(SupportMarkdown, HeaderRuleAndRows) {
  Table t({{"mode (site)"}, {"runs", Align::right}, {"TP %", Align::right}});
  t.add_row({"hybrid (L1)", "100", "93.0"});
  t.add_row({"mission (L2)", "4", "-"});
  EXPECT_EQ(render_markdown(t),
            "| mode (site) | runs | TP % |\n"
            "| --- | ---: | ---: |\n"
            "| hybrid (L1) | 100 | 93.0 |\n"
            "| mission (L2) | 4 | - |\n");
}

TEST(SupportMarkdown, WithoutRowsTheHeaderRemains) {
  const Table t({{"a", Align::right}, {"b"}});
  EXPECT_EQ(render_markdown(t), "| a | b |\n| ---: | --- |\n");
}

TEST(SupportMarkdown, EmptyHeadersAndCellsKeepTheirPlace) {
  Table t({{""}, {"b"}});
  t.add_row({"", "x"});
  EXPECT_EQ(render_markdown(t), "|  | b |\n| --- | --- |\n|  | x |\n");
}

TEST(SupportMarkdown, APipeOrALineBreakCannotBreakTheTable) {
  EXPECT_EQ(markdown_cell("a|b"), "a\\|b");
  EXPECT_EQ(markdown_cell("two\nlines\r\n"), "two lines  ");
  EXPECT_EQ(markdown_cell("plain * _text_ ±"), "plain * _text_ ±");
  Table t({{"site|name"}, {"n", Align::right}});
  t.add_row({"L|1", "1"});
  EXPECT_EQ(render_markdown(t),
            "| site\\|name | n |\n"
            "| --- | ---: |\n"
            "| L\\|1 | 1 |\n");
  // The table itself keeps the text as given; only the Markdown escapes it.
  EXPECT_EQ(t.row(0).at(0), "L|1");
}

}  // namespace
