#include "abt/support/json_lines.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

using namespace abt::support;

TEST(SupportJsonLines, ARecordIsOneCompactLine) {
  std::ostringstream out;
  JsonLines lines(out);
  lines.write(nlohmann::json{{"run", 0}, {"name", "a|b \"c\"\nd"}});
  lines.write(nlohmann::json::array({1, 2.5, nullptr}));
  EXPECT_EQ(out.str(),
            "{\"name\":\"a|b \\\"c\\\"\\nd\",\"run\":0}\n"
            "[1,2.5,null]\n");
  EXPECT_EQ(lines.lines(), 2u);
}

TEST(SupportJsonLines, AnOrderedRecordKeepsItsOrder) {
  std::ostringstream out;
  JsonLines(out).write(nlohmann::ordered_json{{"z", 1}, {"a", 2}});
  EXPECT_EQ(out.str(), "{\"z\":1,\"a\":2}\n");
}

TEST(SupportJsonLines, APrettyTextBecomesOneLineOfTheSameJson) {
  nlohmann::ordered_json record = {{"mode", "hybrid"}};
  record["path"] = nlohmann::ordered_json::array({nlohmann::ordered_json{{"t", 0.5}}});
  std::ostringstream out;
  JsonLines lines(out);
  lines.write_text(record.dump(2));
  lines.write_text("{\r\n  \"crlf\": true\r\n}");
  const std::string text = out.str();
  EXPECT_EQ(text,
            "{  \"mode\": \"hybrid\",  \"path\": [    {      \"t\": 0.5    }  ]}\n"
            "{  \"crlf\": true}\n");
  std::istringstream in(text);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(nlohmann::ordered_json::parse(first), record);
}

TEST(SupportJsonLines, AnyValueWithDumpIsARecord) {
  struct Record {
    [[nodiscard]] std::string dump() const { return "{\"kind\":\"own\"}"; }
  };
  std::ostringstream out;
  JsonLines(out).write(Record{});
  EXPECT_EQ(out.str(), "{\"kind\":\"own\"}\n");
}

TEST(SupportJsonLines, AFailedStreamIsAnOutputError) {
  std::ostringstream out;
  out.setstate(std::ios::badbit);
  JsonLines lines(out);
  EXPECT_THROW(lines.write_text("{}"), OutputError);
  EXPECT_EQ(lines.lines(), 0u);
}

TEST(SupportJsonLines, AFileIsAppendedTo) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "abt_support_json_lines_test.jsonl";
  std::filesystem::remove(path);
  {
    std::ofstream file = open_for_append(path);
    JsonLines lines(file);
    lines.write(nlohmann::json{{"n", 1}});
    lines.write(nlohmann::json{{"n", 2}});
  }
  {
    std::ofstream file = open_for_append(path);
    JsonLines(file).write(nlohmann::json{{"n", 3}});
  }
  std::ifstream in(path);
  std::vector<std::string> read;
  for (std::string line; std::getline(in, line);) read.push_back(line);
  EXPECT_EQ(read, (std::vector<std::string>{"{\"n\":1}", "{\"n\":2}", "{\"n\":3}"}));
  std::filesystem::remove(path);
}

TEST(SupportJsonLines, AFileThatCannotBeOpenedIsNamedWithTheReason) {
  try {
    (void)open_for_append("/nonexistent-abt-dir/out.jsonl");
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_STREQ(e.what(),
                 "'/nonexistent-abt-dir/out.jsonl' cannot be opened for appending: No such file "
                 "or directory");
  }
}

}  // namespace
