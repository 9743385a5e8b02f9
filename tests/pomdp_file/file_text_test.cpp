// Reading files: gzipped or plain (told by the magic number, not the name),
// POMDPX told by its first character, and the errors for files that cannot be
// read.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "abt/pomdp_file/read.hpp"
#include "pomdp_file/corpus.hpp"

namespace abt::pomdp_file {
namespace {

using ::testing::HasSubstr;

const auto data = test::data_path;

/// A file in the test's temporary folder with `bytes` in it.
std::string temporary_file(const std::string& name, const std::string& bytes) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("abt_pomdp_file_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

ParseError error_of(const std::string& path, const ReadOptions& options = {}) {
  try {
    read_model_file(path, options);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << path << " was read";
  return ParseError("", 0, 0, "");
}

TEST(PomdpFileText, GzippedFilesGiveTheSameModelAsPlainOnes) {
  // gz/*.gz are the corpus files gzipped by this project (gzip -n -9).
  EXPECT_TRUE(read_model_file(data("gz/tiger.95.POMDP.gz")).model ==
              read_model_file(data("pomdp/tiger.95.POMDP")).model);
  EXPECT_TRUE(read_model_file(data("gz/Tiger.pomdpx.gz")).model ==
              read_model_file(data("pomdpx/Tiger.pomdpx")).model);
  EXPECT_EQ(read_file_text(data("gz/tiger.95.POMDP.gz"), 1 << 20),
            read_file_text(data("pomdp/tiger.95.POMDP"), 1 << 20));
}

TEST(PomdpFileText, ATruncatedGzipStreamIsAnError) {
  const ParseError e = error_of(data("gz/truncated.POMDP.gz"));
  EXPECT_THAT(e.what(), HasSubstr("truncated.POMDP.gz: "));
  EXPECT_THAT(e.message(), HasSubstr("gzip"));
  EXPECT_EQ(e.line(), 0u);
}

TEST(PomdpFileText, TheSizeLimitHoldsAfterUnpacking) {
  ReadOptions options;
  options.limits.max_bytes = 100;  // tiger.95.POMDP is 603 bytes, 288 gzipped
  EXPECT_THAT(error_of(data("gz/tiger.95.POMDP.gz"), options).message(),
              HasSubstr("unpacks to more than the limit of 100 bytes"));
  EXPECT_THAT(error_of(data("pomdp/tiger.95.POMDP"), options).message(),
              HasSubstr("larger than the limit of 100 bytes"));
}

TEST(PomdpFileText, MissingFilesAndFoldersAreNamed) {
  const ParseError missing = error_of(data("pomdp/no-such-file.POMDP"));
  EXPECT_THAT(missing.what(), HasSubstr("no-such-file.POMDP: no such file"));
  const ParseError folder = error_of(data("pomdp"));
  EXPECT_THAT(folder.message(), HasSubstr("is a folder"));
}

TEST(PomdpFileText, XmlIsToldByItsFirstCharacterEvenAfterAByteOrderMark) {
  const std::string pomdpx = read_file_text(data("pomdpx/Tiger.pomdpx"), 1 << 20);
  const std::string path = temporary_file("bom.txt", "\xEF\xBB\xBF\n  " + pomdpx);
  EXPECT_TRUE(read_model_file(path).model == read_model_file(data("pomdpx/Tiger.pomdpx")).model);
  std::filesystem::remove(path);
}

TEST(PomdpFileText, AnEmptyFileIsAPomdpFileWithoutAPreamble) {
  const std::string path = temporary_file("empty.pomdp", "");
  const ParseError e = error_of(path);
  EXPECT_EQ(e.line(), 1u);
  EXPECT_THAT(e.message(), HasSubstr("no discount:"));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace abt::pomdp_file
